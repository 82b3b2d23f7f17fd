// A fixed sample of the randomized benchmark (problem_generator.h) through
// plan and replay (CTest label benchmark-sample; no timing). Asserted today:
//   - the generator is deterministic, and every problem of the full
//     benchmark set (seed 1, 34 per family) is valid: ValidateScenario
//     accepts it, start and goal pass CheckState;
//   - on the sample (the first 3 problems of each family) the planner accepts
//     every scenario, a converged plan is within tolerance in the dense check,
//     and every converged plan replays in MuJoCo with the tracking controller
//     with zero collisions.
// Every sample problem must also be solved (converged, dense check within
// tolerance, zero penetration) and its replay feasible: every check of the
// report passes (tracking, slip, collisions, limits). The sample size is
// PATHWARP_BENCHMARK_SAMPLE problems per family (default 3; 34 is the whole
// benchmark, a measurement of minutes rather than a test).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/path_refiner.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/seed_portfolio.h"
#include "pathwarp/planner/vehicle_model.h"
#include "problem_generator.h"
#include "problem_solve.h"
#ifdef PATHWARP_HAVE_SIM
#include <mujoco/mujoco.h>

#include "pathwarp/sim/replay.h"
#endif

namespace pathwarp::bench {
namespace {

constexpr uint64_t kSeed = 1;
constexpr int kBenchmarkPerFamily = 34;  // as tools/bench.sh runs it
int SamplePerFamily() {
  const char* v = std::getenv("PATHWARP_BENCHMARK_SAMPLE");
  const int n = v ? std::atoi(v) : 3;
  return n >= 1 && n <= kBenchmarkPerFamily ? n : 3;
}

bool SameScenario(const Scenario& a, const Scenario& b) {
  if (a.name != b.name || a.start != b.start || a.goal != b.goal ||
      a.obstacles.size() != b.obstacles.size()) {
    return false;
  }
  for (size_t i = 0; i < a.obstacles.size(); ++i) {
    if (a.obstacles[i] != b.obstacles[i]) return false;
  }
  return true;
}

TEST(ProblemGenerator, IsDeterministicAndDependsOnTheSeed) {
  const std::vector<GeneratedProblem> a = GenerateProblems(kSeed, 2);
  const std::vector<GeneratedProblem> b = GenerateProblems(kSeed, 2);
  const std::vector<GeneratedProblem> c = GenerateProblems(kSeed + 1, 2);
  ASSERT_EQ(a.size(), 2 * ProblemFamilies().size());
  ASSERT_EQ(b.size(), a.size());
  ASSERT_EQ(c.size(), a.size());
  int differ = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(SameScenario(a[i].scenario, b[i].scenario)) << a[i].scenario.name;
    if (!SameScenario(a[i].scenario, c[i].scenario)) ++differ;
    // a problem depends on (seed, family, index) alone
    EXPECT_TRUE(
        SameScenario(a[i].scenario, GenerateProblem(kSeed, a[i].family, a[i].index).scenario));
  }
  EXPECT_EQ(differ, static_cast<int>(a.size()));
}

TEST(ProblemGenerator, UnknownFamilyThrows) {
  EXPECT_THROW(GenerateProblem(kSeed, "boat", 0), std::invalid_argument);
}

// the whole benchmark set: valid scenarios, start and goal feasible, the
// goal different from the start, the documented settings
TEST(ProblemGenerator, EveryBenchmarkProblemIsValid) {
  const std::vector<GeneratedProblem> problems = GenerateProblems(kSeed, kBenchmarkPerFamily);
  EXPECT_EQ(problems.size(), kBenchmarkPerFamily * ProblemFamilies().size());
  std::set<std::string> names;
  for (const GeneratedProblem& p : problems) {
    const Scenario& s = p.scenario;
    SCOPED_TRACE(s.name);
    EXPECT_TRUE(names.insert(s.name).second);
    EXPECT_EQ(ValidateScenario(s), "");
    const TractorTrailerModel model(s.vehicle);
    EXPECT_EQ(CheckState(s, model, s.start).max_violation, 0);
    EXPECT_EQ(CheckState(s, model, s.goal).max_violation, 0);
    EXPECT_GE((s.start.head<2>() - s.goal.head<2>()).norm(), s.vehicle.tractor.length);
    EXPECT_TRUE(s.planner.initial_guess.segments.empty());
    EXPECT_TRUE(s.planner.initial_guess.from_scenario.empty());
    EXPECT_EQ(s.planner.max_iterations, 100);
    if (p.family != "tt2-open") {
      EXPECT_FALSE(s.obstacles.empty());
      EXPECT_GT(s.collision_points, 0);
    }
  }
}

class BenchmarkSample : public ::testing::TestWithParam<std::string> {};

// the first SamplePerFamily() problems of the family
TEST_P(BenchmarkSample, PlansAndConvergedPlansReplayWithoutCollision) {
  int solved = 0;
  for (int index = 0; index < SamplePerFamily(); ++index) {
    const GeneratedProblem p = GenerateProblem(kSeed, GetParam(), index);
    const Scenario& s = p.scenario;
    SCOPED_TRACE(s.name);
    const SolveOutcome o = SolveProblem(s);
    ASSERT_EQ(o.invalid, "") << "the planner rejected a generated scenario";
    EXPECT_TRUE(o.solved) << o.verdict << ": " << o.plan.summary.message;
    // the benchmark's verdict agrees with the planner's own summary
    if (o.plan.summary.status == SolverStatus::kConverged) {
      EXPECT_LE(o.plan.summary.end_point_error, s.planner.tolerance);
      EXPECT_LE(o.plan.summary.max_violation, s.planner.tolerance);
      EXPECT_LE(o.dense.max_violation, s.planner.tolerance);
    } else {
      EXPECT_FALSE(o.solved);
    }
    std::cout << s.name << ": " << o.verdict << ", " << o.plan.summary.iterations
              << " iterations\n";
    if (o.solved) ++solved;
    if (o.plan.summary.status != SolverStatus::kConverged) continue;
#ifdef PATHWARP_HAVE_SIM
    std::vector<std::string> warnings;
    static std::vector<std::string>* sink = nullptr;
    sink = &warnings;
    mju_user_warning = [](const char* msg) { sink->push_back(msg); };
    const ReplayReport r = Replay(s, o.plan);
    mju_user_warning = nullptr;
    EXPECT_TRUE(warnings.empty()) << "MuJoCo warning: " << warnings.front();
    EXPECT_TRUE(r.completed) << r.warnings;
    EXPECT_EQ(r.collisions.count, 0) << r.Verdict();
    EXPECT_TRUE(r.feasible) << r.Verdict();
    std::cout << s.name << ": replay " << r.Verdict() << ", " << r.collisions.count
              << " collisions\n";
#endif
  }
  RecordProperty("solved", solved);
}

// a held-out problem's plan: the goal and every dense sample within the
// tolerance, no overlap possible, and (with MuJoCo) a feasible replay
// without a collision
void ExpectWithinTheToleranceEverywhereAndReplayed(const Scenario& s, const SolveOutcome& o) {
  EXPECT_LE(o.plan.summary.end_point_error, s.planner.tolerance);
  EXPECT_LE(o.dense.max_violation, s.planner.tolerance);
  EXPECT_TRUE(o.dense.CollisionFree());
#ifdef PATHWARP_HAVE_SIM
  const ReplayReport r = Replay(s, o.plan);
  EXPECT_TRUE(r.feasible) << r.Verdict();
  EXPECT_EQ(r.collisions.count, 0) << r.Verdict();
#endif
}

// car-parallel-019 of seed 6: the greedy search's seed ends its Newton run
// at the iteration limit with the path points above the half of the
// tolerance they aim for, but the goal within the tolerance and every dense
// sample within it too. That plan is converged (path_refiner.cc). The rule
// came from car-parallel-021 of seed 10 (docs/performance.md, "Seeds never
// used for tuning"), where every seed of the portfolio had failed; since the
// refiner asks half the clearance between the dense samples as well, that
// problem converges without it, and this one is where the rule decides.
TEST(HeldOutProblem, AnIterateWithinTheToleranceEverywhereAtTheIterationLimitIsConverged) {
  const GeneratedProblem p = GenerateProblem(6, "car-parallel", 19);
  const Scenario& s = p.scenario;
  const SolveOutcome o = SolveProblem(s);
  ASSERT_EQ(o.invalid, "");
  EXPECT_TRUE(o.solved) << o.verdict << ": " << o.plan.summary.message;
  EXPECT_EQ(o.plan.seed, "search-greedy");
  EXPECT_NE(o.plan.summary.message.find("iteration limit reached before the path points came "
                                        "within 0.5 of it"),
            std::string::npos)
      << o.plan.summary.message;
  // the last iterate's path points above half the tolerance: the case the
  // rule is for
  ASSERT_FALSE(o.plan.summary.history.empty());
  EXPECT_GT(o.plan.summary.history.back().max_violation, 0.5 * s.planner.tolerance);
  ExpectWithinTheToleranceEverywhereAndReplayed(s, o);
}

// wall-015 of seed 17 (docs/performance.md, "Seeds 11 to 20, and a last seed"):
// every seed but the last ends at the iteration limit with the steering
// past its limit (the damped steps lowering it by under a tenth of a percent
// each); the search with the angle limits backed off further converges.
TEST(HeldOutProblem, TheCautiousSearchSolvesWhatEveryOtherSeedLeavesAtTheSteeringLimit) {
  const GeneratedProblem p = GenerateProblem(17, "wall", 15);
  const Scenario& s = p.scenario;
  const SolveOutcome o = SolveProblem(s);
  ASSERT_EQ(o.invalid, "");
  EXPECT_TRUE(o.solved) << o.verdict << ": " << o.plan.summary.message;
  EXPECT_EQ(o.plan.seed, "search-cautious");
  // every seed ran, and each one before it failed
  ASSERT_EQ(o.plan.attempts.size(), SeedRanks(s, false).size());
  for (size_t i = 0; i + 1 < o.plan.attempts.size(); ++i) {
    EXPECT_NE(o.plan.attempts[i].status, SolverStatus::kConverged)
        << o.plan.attempts[i].seed << ": " << o.plan.attempts[i].message;
  }
  EXPECT_EQ(o.plan.attempts.back().seed, "search-cautious");
  ExpectWithinTheToleranceEverywhereAndReplayed(s, o);
}

// car-parallel-001 (docs/performance.md, "The clearance between the dense
// samples"): the feasibility-only plan kept the required clearance at every
// dense sample, but passed a parked car's corner between two of them at
// 4.7 to 4.8 mm (the certificate on 2560 samples per path interval), under
// half the 10.2 mm required. The refiner now asks half of it
// between the samples too (kClearanceBetweenSamplesShare), and adds samples
// where the certificate does not show it. Checked here on a grid 64 times as
// fine as the path points, 6.4 times the refiner's finest.
TEST(FeasibilityOnlyBenchmarkPlan, KeepsHalfTheClearanceBetweenTheDenseSamples) {
  const Scenario s = GenerateProblem(kSeed, "car-parallel", 1).scenario;
  const SolveOutcome o = SolveProblem(s);
  ASSERT_EQ(o.invalid, "");
  ASSERT_TRUE(o.solved) << o.verdict << ": " << o.plan.summary.message;
  const double clearance = PathRefiner(s).RequiredClearance();
  ASSERT_GT(clearance, 0);
  const DenseCheckResult fine =
      DenseCheck(s, TractorTrailerModel(s.vehicle), StackedCoefficients(o.plan.coefficients), 640);
  EXPECT_GE(fine.min_clearance_bound, kClearanceBetweenSamplesShare * clearance)
      << fine.bound_body << " at t = " << fine.bound_time;
  ExpectWithinTheToleranceEverywhereAndReplayed(s, o);
}

// The optimization stage on two problems of the benchmark whose optimized
// plans, before the stage kept the clearance in continuous time and the
// trailer wheels within their stops, failed their MuJoCo replay
// (docs/performance.md, "The whole randomized benchmark in MuJoCo"). The
// descent of the feasibility-only plan alone (restarts 0), with a budget it
// does not reach, so that where it stops does not depend on the machine.
Scenario Optimized(const char* family, int index) {
  Scenario s = GenerateProblem(kSeed, family, index).scenario;
  s.planner.objective = DefaultObjectiveWeights();
  s.planner.objective.restarts = 0;
  s.planner.objective.time_budget = 120;
  s.planner.time_limit = 600;
  return s;
}

// car-parallel-028: pressed against a parked car's corner, the plan's dense
// samples kept the required clearance on either side of a corner that came
// within a millimetre between them, and the replay's chassis hit it.
TEST(OptimizedBenchmarkPlan, KeepsTheClearanceBetweenTheDenseSamples) {
  const Scenario s = Optimized("car-parallel", 28);
  const Plan plan = PlanScenario(s);
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  ASSERT_TRUE(plan.optimization.ran);
  EXPECT_GT(plan.optimization.accepted, 0);
  EXPECT_LT(plan.optimization.after.length, plan.optimization.before.length);
  const TractorTrailerModel model(s.vehicle);
  const double required = PathRefiner(s).RequiredClearance();
  ASSERT_GT(required, 0);
  // the certificate on 40 samples per interval: a lower bound in continuous time
  const double before =
      DenseCheck(s, model, StackedCoefficients(plan.feasible_coefficients), 40).min_clearance_bound;
  const double after =
      DenseCheck(s, model, StackedCoefficients(plan.coefficients), 40).min_clearance_bound;
  EXPECT_GE(after, std::min(required, before));
#ifdef PATHWARP_HAVE_SIM
  const ReplayReport r = Replay(s, plan);
  EXPECT_TRUE(r.feasible) << r.Verdict();
  EXPECT_EQ(r.collisions.count, 0) << r.Verdict();
#endif
}

// stt-dock-011: along the trailer's wheel-angle limit the descent had the
// wheels need 35.8 deg where their joints stop at 35.7 (the tractor's motion
// turns the trailer beyond the Ackermann angle of its wheel angle).
TEST(OptimizedBenchmarkPlan, KeepsTheTrailerWheelsWithinTheirJointsStops) {
  const Scenario s = Optimized("stt-dock", 11);
  const Plan plan = PlanScenario(s);
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  ASSERT_TRUE(plan.optimization.ran);
  EXPECT_GT(plan.optimization.accepted, 0);
  const TractorTrailerModel model(s.vehicle);
  BodyMotionWork work(model);
  const TrailerGeometry& g = s.vehicle.trailers[0];
  ASSERT_TRUE(g.steerable);
  const auto [left, right] = AckermannWheelAngles(g.length, g.track, g.max_steering);
  double before = 0, after = 0;
  for (int j = 0; j < plan.states.rows(); ++j) {
    before = std::max(before, TrailerWheelAngle(model, plan.feasible_states.row(j).transpose(), 1,
                                                g.track, &work));
    after = std::max(after,
                     TrailerWheelAngle(model, plan.states.row(j).transpose(), 1, g.track, &work));
  }
  // the Ackermann angle of the stop, within the tolerance, or what the
  // feasibility-only plan needed
  EXPECT_LE(
      after,
      std::max(std::max(std::abs(left), std::abs(right)) + s.planner.tolerance, before) + 1e-9);
#ifdef PATHWARP_HAVE_SIM
  const ReplayReport r = Replay(s, plan);
  EXPECT_TRUE(r.feasible) << r.Verdict();
#endif
}

INSTANTIATE_TEST_SUITE_P(Families, BenchmarkSample, ::testing::ValuesIn(ProblemFamilies()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n) {
                             if (c == '-') c = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace pathwarp::bench
