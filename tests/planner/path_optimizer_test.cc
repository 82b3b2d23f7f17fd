#include "pathwarp/planner/path_optimizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/path_refiner.h"
#include "pathwarp/planner/plan_scenario.h"
#include "planner/optimizer_fixtures.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

// A time limit no run reaches: these tests check the method, never the clock
// (the sanitizer build runs them 20 times slower; timing is in benchmarks).
constexpr double kTestTimeLimitS = 600;

using testing::AllTerms;
using testing::Deg;
using testing::PaperDockFree;

// the optimizer's result passes the refiner's own verdict (Newton needs no
// iteration, the dense check with the clearance rule passes) and is shorter;
// the trial steps go to *trials when not null
void ExpectOptimizedAndFeasible(const Scenario& s, std::vector<OptimizeTrial>* trials = nullptr) {
  const PathRefiner refiner(s);
  const Plan feasible = [&] {
    Scenario plain = s;
    plain.planner.objective = ObjectiveSettings();
    plain.planner.time_limit = kTestTimeLimitS;
    return PlanScenario(plain);
  }();
  ASSERT_EQ(feasible.summary.status, SolverStatus::kConverged) << feasible.summary.message;
  Eigen::VectorXd lambda = StackedCoefficients(feasible.coefficients);

  ObjectiveSettings w;
  w.length = 1;
  w.cusps = 0.2;
  w.steering_effort = 0.05;
  OptimizeOptions o;
  // a test: the iteration limit or the cost ends it, never the clock (the
  // sanitizer build runs about 50x slower; a 20 s budget once cut the
  // descent to its first, longest trial steps there)
  o.time_budget_s = kTestTimeLimitS;
  o.max_iterations = 40;
  // long first steps, so that many trial steps leave the feasible set
  o.initial_step = 4;
  if (trials) o.trial_callback = [trials](const OptimizeTrial& t) { trials->push_back(t); };
  const OptimizeSummary r = OptimizePath(refiner, w, &lambda, o);
  EXPECT_TRUE(r.ran);
  EXPECT_NE(r.message, "time budget reached");
  EXPECT_GT(r.accepted, 0) << r.message;
  EXPECT_LT(r.accepted, r.iterations);  // some steps were rejected
  EXPECT_LT(r.after.cost, r.before.cost);
  EXPECT_LT(r.after.length, r.before.length);

  Eigen::VectorXd check = lambda;
  const RefineSummary verdict = refiner.Refine(&check, kTestTimeLimitS);
  EXPECT_EQ(verdict.solver.status, SolverStatus::kConverged) << verdict.solver.message;
  EXPECT_EQ(verdict.solver.iterations, 0);
  EXPECT_LE((check - lambda).norm(), 1e-12 * lambda.norm());  // at most the projection onto E
  EXPECT_LE(verdict.dense.max_limit_excursion, s.planner.tolerance);
  EXPECT_EQ(verdict.dense.max_penetration, 0);
  EXPECT_LE(r.end_point_error, s.planner.tolerance);
}

TEST(PathOptimizerTest, NeverLeavesThePlanInfeasibleWithLimits) {
  Scenario s = PaperDockFree();
  s.limits.steering = Deg(30);
  s.limits.jackknife = Deg(60);
  std::vector<OptimizeTrial> trials;
  ExpectOptimizedAndFeasible(s, &trials);
  // The descent runs along the null space of the end-point Jacobian, so a
  // trial step moves the end point only to second order: the median of
  // end-point error / step length is measured at 0.05 (inch per unit of the
  // scaled coefficients) on this problem, 3.2 when the direction is left
  // unprojected (the Newton projection after the step then restores the goal,
  // so only this shows it).
  ASSERT_GE(trials.size(), 10u);
  std::vector<double> ratio;
  for (const OptimizeTrial& t : trials) {
    ASSERT_GT(t.length, 0);
    ratio.push_back(t.end_point_error / t.length);
  }
  std::nth_element(ratio.begin(), ratio.begin() + ratio.size() / 2, ratio.end());
  std::printf("median end-point error per unit step: %.3g over %zu trial steps\n",
              ratio[ratio.size() / 2], ratio.size());
  EXPECT_LT(ratio[ratio.size() / 2], 0.3);
  for (size_t i = 0; i < trials.size(); ++i) EXPECT_EQ(trials[i].iteration, int(i) + 1);
}

TEST(PathOptimizerTest, NeverLeavesThePlanInfeasibleWithObstacles) {
  Scenario s = PaperDockFree();
  s.limits.steering = Deg(30);
  s.limits.jackknife = Deg(60);
  // the loading bay's walls either side of the trailer's goal (the trailer's
  // axle ends at y = -31, between them)
  s.obstacles = {{{40, -70}, {66, -70}, {66, -10}, {40, -10}},
                 {{94, -70}, {130, -70}, {130, -10}, {94, -10}}};
  ExpectOptimizedAndFeasible(s);
}

TEST(PathOptimizerTest, PlanScenarioRecordsBothPlans) {
  Scenario s = PaperDockFree();
  s.planner.objective.length = 1;
  s.planner.objective.time_budget = 0.5;
  const Plan plan = PlanScenario(s);
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged);
  ASSERT_TRUE(plan.optimization.ran);
  EXPECT_EQ(plan.feasible_coefficients.rows(), plan.coefficients.rows());
  EXPECT_EQ(plan.feasible_coefficients.cols(), plan.coefficients.cols());
  EXPECT_EQ(plan.feasible_states.rows(), plan.states.rows());
  EXPECT_LE(plan.optimization.after.cost, plan.optimization.before.cost);
  EXPECT_LE(plan.summary.end_point_error, s.planner.tolerance);
  if (plan.optimization.accepted > 0) {
    EXPECT_NE(plan.feasible_coefficients, plan.coefficients);
  }
  // off by default: nothing runs, nothing recorded
  const Plan plain = PlanScenario(PaperDockFree());
  EXPECT_FALSE(plain.optimization.ran);
  EXPECT_EQ(plain.feasible_states.size(), 0);
}

// the largest |steering| at the path points of a plan
double PeakSteering(const Plan& plan) {
  return plan.states.col(TractorTrailerModel::kSteering).cwiseAbs().maxCoeff();
}

TEST(PathOptimizerTest, KeepsTheSteeringEnvelope) {
  // car-parallel-park: no steering limit, so the envelope is the
  // feasibility-only plan's own peak steering
  Scenario s = testing::ParkingCar();
  s.limits.steering.reset();
  s.goal << 0, 2.2, 0, 0;
  s.planner.initial_guess.segments = {{0.5, 8, 0, {}}, {1.0, -8, 0, {}}};
  s.planner.objective.length = 1;
  s.planner.objective.time_budget = 2;
  s.planner.objective.restarts = 0;  // the descent from the feasibility-only plan alone
  const Plan plan = PlanScenario(s);
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged);
  ASSERT_TRUE(plan.optimization.ran);
  EXPECT_GT(plan.optimization.accepted, 0) << plan.optimization.message;
  EXPECT_LT(plan.optimization.after.length, plan.optimization.before.length);
  Plan before = plan;
  before.states = plan.feasible_states;
  EXPECT_LE(PeakSteering(plan), PeakSteering(before) + 1e-9);
  // the other starts keep the feasibility-only plan's envelope too, whichever wins
  s.planner.objective.restarts = 2;
  const Plan restarted = PlanScenario(s);
  ASSERT_EQ(restarted.summary.status, SolverStatus::kConverged);
  ASSERT_EQ(restarted.optimization.starts.size(), 3u);
  Plan restarted_before = restarted;
  restarted_before.states = restarted.feasible_states;
  EXPECT_LE(PeakSteering(restarted), PeakSteering(restarted_before) + 1e-9)
      << "won by " << restarted.optimization.start;
  s.planner.objective.restarts = 0;
  // a physical range wider than the plan's peak widens the envelope to it
  s.vehicle.tractor.max_steering = Deg(40);
  const Plan ranged = PlanScenario(s);
  ASSERT_EQ(ranged.summary.status, SolverStatus::kConverged);
  Plan ranged_before = ranged;
  ranged_before.states = ranged.feasible_states;
  EXPECT_LE(PeakSteering(ranged), std::max(Deg(40), PeakSteering(ranged_before)) + 1e-9);
}

// A parking problem of the randomized benchmark (problem_generator.h, seed
// 1, car-parallel-003, rounded): between parked cars along a kerb, from a
// pose ahead of the gap. The feasibility-only plan follows the seed stage's
// search and its descent ends at a local optimum; a length-first search
// (planner.objective.restarts) starts the descent elsewhere.
Scenario KerbParking() {
  Scenario s = testing::ParkingCar();
  s.collision_points = 28;
  s.start.resize(4);
  s.start << 3.15208, 5.24349, 0, 0.0847523;
  s.goal << -1.68244, 1.177, 0, 0;
  s.obstacles = {{{-30, -1}, {30, -1}, {30, 0}, {-30, 0}}};
  for (const double x : {-14.24878, -8.24719, 3.74719, 9.49464, 15.36311})
    s.obstacles.push_back({{x, 0.2}, {x + 4.5, 0.2}, {x + 4.5, 2}, {x, 2}});
  s.planner.objective.length = 1;
  s.planner.objective.cusps = 0.2;
  // the descents end on their own stop rules, never on the clock
  s.planner.objective.time_budget = kTestTimeLimitS;
  s.planner.time_limit = kTestTimeLimitS;
  return s;
}

// Every start is recorded; the plan is the cheapest start's, so never
// costlier than the feasibility-only plan's own descent (which runs the same
// with or without the others: no clock ends it), and it stays feasible in the
// exact dense check. On this problem a length-first search wins.
TEST(PathOptimizerTest, OtherStartsCompeteAndTheCheapestWins) {
  Scenario single = KerbParking();
  single.planner.objective.restarts = 0;
  const Plan one = PlanScenario(single);
  ASSERT_EQ(one.summary.status, SolverStatus::kConverged) << one.summary.message;
  ASSERT_EQ(one.optimization.starts.size(), 1u);
  EXPECT_EQ(one.optimization.start, "feasible");

  const Scenario s = KerbParking();
  ASSERT_EQ(s.planner.objective.restarts, 2);  // the default
  const Plan plan = PlanScenario(s);
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  const OptimizeSummary& o = plan.optimization;
  ASSERT_EQ(o.starts.size(), 3u);
  EXPECT_EQ(o.starts[0].start, "feasible");
  EXPECT_EQ(o.starts[1].start, "length-search-1");
  EXPECT_EQ(o.starts[2].start, "length-search-2");
  // the same first descent as without the other starts
  EXPECT_EQ(o.starts[0].cost, one.optimization.after.cost);
  EXPECT_EQ(o.before.cost, one.optimization.before.cost);
  double cheapest = o.starts[0].cost;
  std::string winner = "feasible";
  for (const OptimizeStart& st : o.starts) {
    EXPECT_FALSE(st.message.empty()) << st.start;
    if (st.descended && st.cost < cheapest) {
      cheapest = st.cost;
      winner = st.start;
    }
  }
  EXPECT_EQ(o.after.cost, cheapest);
  EXPECT_EQ(o.start, winner);
  EXPECT_NE(o.start, "feasible") << "a length-first start was expected to win here";
  EXPECT_LT(o.after.cost, one.optimization.after.cost);
  EXPECT_LT(o.after.length, one.optimization.after.length);
  // the winner is feasible, within the tolerance at the goal
  EXPECT_LE(plan.summary.end_point_error, s.planner.tolerance);
  const DenseCheckResult d =
      DenseCheck(s, TractorTrailerModel(s.vehicle), StackedCoefficients(plan.coefficients));
  EXPECT_TRUE(d.CollisionFree()) << d.worst;
  EXPECT_LE(d.max_limit_excursion, s.planner.tolerance);
}

TEST(PathOptimizerTest, ObjectiveSettingsAreValidated) {
  Scenario s = KerbParking();
  s.planner.objective.restarts = kMaxObjectiveRestarts + 1;
  EXPECT_EQ(ValidateScenario(s),
            "planner.objective.restarts: expected an integer from 0 to 2, got 3");
  s.planner.objective.restarts = -1;
  EXPECT_EQ(ValidateScenario(s),
            "planner.objective.restarts: expected an integer from 0 to 2, got -1");
  s.planner.objective.restarts = 0;
  s.planner.objective.cusps = std::nan("");
  EXPECT_EQ(ValidateScenario(s),
            "planner.objective.cusps: expected a number from 0 to 1e+06, got nan");
  // the weights only count by their ratios; beyond the maximum the weighted
  // terms could overflow
  s.planner.objective.cusps = 1e308;
  EXPECT_EQ(ValidateScenario(s),
            "planner.objective.cusps: expected a number from 0 to 1e+06, got 1e+308");
  s.planner.objective.cusps = kMaxObjectiveWeight;
  EXPECT_EQ(ValidateScenario(s), "");
  s.planner.objective.cusps = 0;
  // the steering-rate terms alone are lowest on ever longer paths
  const ObjectiveSettings valid = s.planner.objective;
  s.planner.objective.length = 0;
  s.planner.objective.steering_effort = 1;
  EXPECT_EQ(ValidateScenario(s).rfind("planner.objective: expected a length or trailer_length", 0),
            0u)
      << ValidateScenario(s);
  s.planner.objective.trailer_length = 0.5;
  EXPECT_EQ(ValidateScenario(s), "");
  s.planner.objective = valid;
  s.planner.objective.time_budget = 0;
  EXPECT_EQ(ValidateScenario(s),
            "planner.objective.time_budget: expected a positive number, got 0");
  s.planner.objective.time_budget = 1;
  EXPECT_EQ(ValidateScenario(s), "");
}

TEST(PathOptimizerTest, RejectsBadOptions) {
  const Scenario s = PaperDockFree();
  const PathRefiner refiner(s);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(refiner.integrator().num_parameters());
  OptimizeOptions o;
  o.time_budget_s = 0;
  EXPECT_THROW(OptimizePath(refiner, AllTerms(), &lambda, o), std::invalid_argument);
  o = OptimizeOptions{};
  o.trial_newton_iterations = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("trial_newton_iterations"), std::string::npos) << error;
  EXPECT_THROW(OptimizePath(refiner, AllTerms(), &lambda, o), std::invalid_argument);
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(OptimizePath(refiner, AllTerms(), &wrong, {}), std::invalid_argument);
}

}  // namespace
}  // namespace pathwarp
