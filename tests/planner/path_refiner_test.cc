// The seed and refine stages of the pipeline: the exchange method of the
// continuous-time constraints (path_refiner.h), the seed fit (seed_fit.h)
// and the portfolio's determinism (seed_portfolio.h).
#include "pathwarp/planner/path_refiner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/hybrid_astar.h"
#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/seed_fit.h"
#include "pathwarp/planner/seed_portfolio.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

// A time limit no run reaches: these tests check the method, never the clock
// (the sanitizer build runs them 20 times slower; timing is in benchmarks).
constexpr double kTestTimeLimitS = 600;

using testing::Deg;

Scenario Car() { return testing::ParkingCar(); }

// A car driving 20 m straight with only 3 path points (t = 0, 0.5, 1; the
// axle at x = 0, 10, 20): a post at x = 5 lies between the path points, so
// the straight seed is feasible at every path point and collides between
// them.
Scenario PostBetweenPathPoints() {
  Scenario s = Car();
  s.goal << 20, 0, 0, 0;
  s.planner.path_points = 3;
  s.planner.rest_to_rest = false;
  s.planner.initial_guess.segments = {{1.0, 20, 0, {}}};
  s.obstacles = {{{5, 0.3}, {5.6, 0.3}, {5.6, 0.9}, {5, 0.9}}};
  return s;
}

Eigen::VectorXd StraightSeed(const PathRefiner& refiner) {
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(refiner.integrator().num_parameters());
  lambda[0] = 20;  // constant speed 20 over normalized time: 20 m
  return lambda;
}

TEST(PathRefiner, TheSeedCollidesOnlyBetweenThePathPoints) {
  const Scenario s = PostBetweenPathPoints();
  const PathRefiner refiner(s);
  const Eigen::VectorXd lambda = StraightSeed(refiner);
  PathData d = refiner.integrator().CreateData(false);
  refiner.integrator().Integrate(s.start, lambda, &d);
  for (int j = 0; j < 3; ++j)
    EXPECT_LE(CheckState(s, refiner.model(), d.states.col(j)).max_penetration, 0);
  EXPECT_GT(DenseCheck(s, refiner.model(), lambda, 10).max_penetration, 0.1);
}

// Without added samples the solve converges at the path points and the
// dense check downgrades it; with them it goes around the post.
TEST(PathRefiner, DenseViolationDowngradesWithoutExchange) {
  const Scenario s = PostBetweenPathPoints();
  RefineOptions o;
  o.exchange_rounds = 0;
  const PathRefiner refiner(s, o);
  Eigen::VectorXd lambda = StraightSeed(refiner);
  const RefineSummary r = refiner.Refine(&lambda, kTestTimeLimitS);
  EXPECT_EQ(r.solver.status, SolverStatus::kStalled);
  EXPECT_NE(r.solver.message.find("the dense check found"), std::string::npos) << r.solver.message;
  EXPECT_GT(r.dense.max_penetration, 0);
}

TEST(PathRefiner, ExchangeMethodRemovesTheViolationBetweenPathPoints) {
  const Scenario s = PostBetweenPathPoints();
  const PathRefiner refiner(s);
  Eigen::VectorXd lambda = StraightSeed(refiner);
  const RefineSummary r = refiner.Refine(&lambda, kTestTimeLimitS);
  ASSERT_EQ(r.solver.status, SolverStatus::kConverged) << r.solver.message;
  EXPECT_GE(r.exchange_rounds, 1);
  EXPECT_GT(r.extra_samples, 0);
  const DenseCheckResult dense = DenseCheck(s, refiner.model(), lambda, 10);
  EXPECT_EQ(dense.max_penetration, 0) << dense.worst;
  EXPECT_LE(dense.max_violation, s.planner.tolerance);
  EXPECT_LE(r.solver.end_point_error, s.planner.tolerance);
}

// Refine's own iteration cap (the optimization's trials use it) bounds each
// Newton run below the scenario's planner.max_iterations.
TEST(PathRefiner, IterationCapBoundsEachNewtonRun) {
  const Scenario s = PostBetweenPathPoints();
  const PathRefiner refiner(s);
  Eigen::VectorXd free_lambda = StraightSeed(refiner), capped_lambda = free_lambda;
  const RefineSummary free = refiner.Refine(&free_lambda, kTestTimeLimitS);
  ASSERT_EQ(free.solver.status, SolverStatus::kConverged) << free.solver.message;
  ASSERT_GE(free.solver.iterations, 2);
  ASSERT_LT(free.solver.iterations, s.planner.max_iterations);
  const RefineSummary capped = refiner.Refine(&capped_lambda, kTestTimeLimitS, 1);
  EXPECT_EQ(capped.solver.status, SolverStatus::kMaxIterations) << capped.solver.message;
  // one Newton run of at most one iteration per round of samples
  EXPECT_LE(capped.solver.iterations, 1 + capped.exchange_rounds);
  // a cap above the scenario's own limit does not raise it
  Scenario tight = PostBetweenPathPoints();
  tight.planner.max_iterations = 1;
  const PathRefiner tight_refiner(tight);
  Eigen::VectorXd tight_lambda = StraightSeed(tight_refiner);
  const RefineSummary above = tight_refiner.Refine(&tight_lambda, kTestTimeLimitS, 25);
  EXPECT_EQ(above.solver.status, SolverStatus::kMaxIterations) << above.solver.message;
  EXPECT_LE(above.solver.iterations, 1 + above.exchange_rounds);
}

// The fitted seed drives the car close to where the search ended.
TEST(SeedFit, FittedInputsFollowTheSearchedPath) {
  Scenario s = Car();
  s.start << 0, 0, 0, 0;
  s.goal << 6, 4, 0, M_PI / 2;
  s.planner.harmonics = 15;
  const TractorTrailerModel model(s.vehicle);
  HybridAStar search(s, model);
  const HybridAStarResult found = search.Search();
  ASSERT_TRUE(found.found) << found.message;
  const PathRefiner refiner(s);
  const Eigen::VectorXd lambda =
      FitSearchSeed(found.segments, model, s.start, s.goal, refiner.integrator());
  PathData d = refiner.integrator().CreateData(false);
  refiner.integrator().Integrate(s.start, lambda, &d);
  const Eigen::VectorXd end = d.states.col(d.states.cols() - 1);
  EXPECT_LT((end.head<2>() - s.goal.head<2>()).norm(), 0.1 * found.length) << end.transpose();
  EXPECT_LT(std::abs(WrapAngle(end[TractorTrailerModel::kHeading] -
                               s.goal[TractorTrailerModel::kHeading])),
            0.2);
  EXPECT_THROW(FitSearchSeed({}, model, s.start, s.goal, refiner.integrator()),
               std::invalid_argument);
}

// A parallel-parking manoeuvre with several cusps and full-lock segments
// right at the start: the path fit keeps the integrated path on the
// searched one (the input fit alone drifts: its heading error grows along
// the path) and holds the rest-to-rest equality the refinement imposes.
TEST(SeedFit, PathFitTracksTheSearchAcrossCusps) {
  Scenario s = Car();
  s.start << 0, 0, 0, 0;
  s.goal << -1.0, -2.2, 0, 0;  // one lane to the right, behind: back in
  s.planner.harmonics = 10;
  const TractorTrailerModel model(s.vehicle);
  HybridAStar search(s, model);
  const HybridAStarResult found = search.Search();
  ASSERT_TRUE(found.found) << found.message;
  ASSERT_GE(found.segments.size(), 2u);
  const PathRefiner refiner(s);
  const PathIntegrator& in = refiner.integrator();
  auto end_miss = [&](const Eigen::VectorXd& lambda) {
    PathData d = in.CreateData(false);
    in.Integrate(s.start, lambda, &d);
    const Eigen::VectorXd x = d.states.col(d.states.cols() - 1);
    return (x.head<2>() - found.states.col(found.states.cols() - 1).head<2>()).norm();
  };
  SeedFitOptions input_only;
  input_only.tracking_iterations = 0;
  SeedFitOptions tracked;
  tracked.linear_equalities = refiner.problem().linear_equalities();
  const Eigen::VectorXd a = FitSearchSeed(found.segments, model, s.start, s.goal, in, input_only);
  const Eigen::VectorXd b = FitSearchSeed(found.segments, model, s.start, s.goal, in, tracked);
  EXPECT_LT(end_miss(b), 0.5 * s.vehicle.tractor.width);
  EXPECT_LE(end_miss(b), end_miss(a) + 1e-9);
  // rest to rest: the speed starts (and ends) at zero
  ASSERT_EQ(refiner.problem().num_linear_rows(), 1);
  EXPECT_LT(std::abs((refiner.problem().linear_equalities() * b)[0]), 1e-6 * b.norm());
  SeedFitOptions bad;
  bad.tracking_iterations = -1;
  EXPECT_THROW(FitSearchSeed(found.segments, model, s.start, s.goal, in, bad),
               std::invalid_argument);
  bad = SeedFitOptions{};
  bad.linear_equalities = Eigen::MatrixXd::Zero(1, 3);
  EXPECT_THROW(FitSearchSeed(found.segments, model, s.start, s.goal, in, bad),
               std::invalid_argument);
}

// A converged refinement keeps the clearance the dense check requires at
// every sample, so the exchange method's added samples can be met.
TEST(PathRefiner, ConvergedPlansKeepTheRequiredClearanceAtTheSamples) {
  const Scenario s = PostBetweenPathPoints();
  const PathRefiner refiner(s);
  Eigen::VectorXd lambda = StraightSeed(refiner);
  const RefineSummary r = refiner.Refine(&lambda, kTestTimeLimitS);
  ASSERT_EQ(r.solver.status, SolverStatus::kConverged) << r.solver.message;
  EXPECT_LE(r.dense.max_clearance_shortfall, 0);
  ASSERT_FALSE(r.solver.history.empty());
  EXPECT_LT(r.solver.history.back().max_hard_value, 0);
}

TEST(RefineOptions, CollisionScaleMustBePositive) {
  RefineOptions o;
  EXPECT_EQ(ValidationError(o), "");
  o.collision_scale_per_width = 0;
  EXPECT_NE(ValidationError(o).find("collision_scale_per_width"), std::string::npos);
  o.collision_scale_per_width = NAN;
  EXPECT_NE(ValidationError(o).find("collision_scale_per_width"), std::string::npos);
}

// The search seeds go to the search refiner: with one that cannot refine
// (no iterations), the search seeds fail and the others still converge;
// a search refiner of another basis is refused.
TEST(SeedPortfolio, SearchSeedsUseTheSearchRefiner) {
  Scenario s = Car();
  s.goal << 8, 0, 0, 0;
  const PathRefiner refiner(s);
  Scenario stopped = s;
  stopped.planner.max_iterations = 0;
  stopped.planner.tolerance = 1e-12;  // not converged at iteration 0 either
  const PathRefiner search_refiner(stopped);
  PortfolioOptions o;
  o.threads = 1;
  const std::vector<SeedKind> ranks = {SeedKind::kSearchGreedy, SeedKind::kForwardBack,
                                       SeedKind::kZero};
  const PortfolioResult with = RunPortfolio(refiner, ranks, nullptr, o, &search_refiner);
  const PortfolioResult without = RunPortfolio(refiner, ranks, nullptr, o);
  EXPECT_EQ(without.seed, "search-greedy");
  ASSERT_FALSE(with.attempts.empty());
  EXPECT_NE(with.attempts[0].status, SolverStatus::kConverged);
  EXPECT_EQ(with.attempts[0].iterations, 0);
  Scenario other = s;
  other.planner.harmonics = s.planner.harmonics + 1;
  const PathRefiner wrong(other);
  EXPECT_THROW(RunPortfolio(refiner, ranks, nullptr, o, &wrong), std::invalid_argument);
}

TEST(SeedPortfolio, RanksPutTheGivenGuessFirst) {
  Scenario s = Car();
  std::vector<SeedKind> r = SeedRanks(s, false);
  ASSERT_EQ(r.size(), 6u);
  EXPECT_EQ(r[0], SeedKind::kSearchGreedy);
  EXPECT_EQ(r[1], SeedKind::kSearch);
  EXPECT_EQ(r[4], SeedKind::kZero);
  // the cautious search last: it decides only where every other seed fails
  EXPECT_EQ(r.back(), SeedKind::kSearchCautious);
  s.planner.initial_guess.segments = {{1.0, 8, 0, {}}};
  EXPECT_EQ(SeedRanks(s, false)[0], SeedKind::kSegments);
  EXPECT_EQ(SeedRanks(s, true)[0], SeedKind::kGiven);
  EXPECT_STREQ(SeedKindName(SeedKind::kBackForward), "back-forward");
  EXPECT_STREQ(SeedKindName(SeedKind::kSearchCautious), "search-cautious");
}

// The answer does not depend on the number of threads: the lowest-ranked
// seed that converges wins.
TEST(SeedPortfolio, ResultIsTheSameOnOneAndTwoThreads) {
  // rank 0 (a useless given guess: no motion) cannot converge in 3 iterations
  Scenario s = Car();
  s.goal << 0, 2.2, 0, 0;  // parallel parking one width to the left
  s.planner.max_iterations = 30;
  const PathRefiner refiner(s);
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(refiner.integrator().num_parameters());
  const std::vector<SeedKind> ranks = {SeedKind::kGiven, SeedKind::kForwardBack,
                                       SeedKind::kBackForward, SeedKind::kSearch};
  PortfolioOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.time_limit_s = two.time_limit_s = 60;
  const PortfolioResult a = RunPortfolio(refiner, ranks, &none, one);
  const PortfolioResult b = RunPortfolio(refiner, ranks, &none, two);
  ASSERT_EQ(a.refine.solver.status, SolverStatus::kConverged) << a.refine.solver.message;
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.attempts.size(), b.attempts.size());
  EXPECT_EQ(a.refine.solver.iterations, b.refine.solver.iterations);
  EXPECT_EQ((a.lambda - b.lambda).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NE(a.seed, "given");
}

TEST(SeedPortfolio, NoSeedConvergedSaysWhatEachDid) {
  Scenario s = Car();
  s.goal << 0, 2.2, 0, 0;
  s.planner.max_iterations = 0;
  const PathRefiner refiner(s);
  PortfolioOptions o;
  o.threads = 2;
  const PortfolioResult r = RunPortfolio(refiner, SeedRanks(s, false), nullptr, o);
  EXPECT_NE(r.refine.solver.status, SolverStatus::kConverged);
  EXPECT_EQ(r.attempts.size(), 6u);
  EXPECT_EQ(r.refine.solver.message.rfind("no seed converged: search-greedy: ", 0), 0u)
      << r.refine.solver.message;
  EXPECT_EQ(r.refine.solver.message.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace pathwarp
