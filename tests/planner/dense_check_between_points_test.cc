// What only the dense check sees: a limit or an obstacle between two path
// points, where the solver's rows (one per path point) never look.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/path_refiner.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/solver.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

// the paper's tractor alone, few path points, no limits or obstacles
Scenario Car(int harmonics, int path_points) {
  Scenario s;
  s.name = "car-between-points";
  s.units = LengthUnit::kInch;
  s.vehicle.tractor = testing::PaperTractor();
  s.start = Eigen::VectorXd::Zero(4);
  s.goal = Eigen::VectorXd::Zero(4);
  s.planner.harmonics = harmonics;
  s.planner.path_points = path_points;
  return s;
}

// The tractor drives a rest-to-rest straight line (speed a (1 - cos 2 pi t))
// while its steering swings phi(t) = b sin(2 pi K t) with K = path_points - 1:
// zero at every path point t = j / K, +-b halfway between them.
Eigen::MatrixXd SwingingSteering(const Scenario& s, double a, double b) {
  const int K = s.planner.harmonics, M = 2 * K + 1;
  Eigen::MatrixXd lambda = Eigen::MatrixXd::Zero(s.vehicle.num_inputs(), M);
  lambda(0, 0) = a;
  lambda(0, 1) = -a;
  lambda(1, 2 * K - 1) = b * 2 * kPi * K;  // steering rate b 2 pi K cos(2 pi K t)
  return lambda;
}

// A straight run fast enough that the tractor (48 in long) moves 100 in
// between path points: rear axle at x = 1000 t, path point j at x = 100 j,
// the body spanning [x - 11, x + 37] and y in [-11, 11]; `obstacle` is
// checked with 16 collision points. Into *lambda: the run's coefficients.
Scenario FastRun(const Polygon& obstacle, Eigen::VectorXd* lambda) {
  Scenario s = Car(4, 11);
  s.collision_points = 16;
  s.planner.rest_to_rest = false;
  s.obstacles = {obstacle};
  const int M = 2 * s.planner.harmonics + 1;
  *lambda = Eigen::VectorXd::Zero(M * s.vehicle.num_inputs());
  (*lambda)[0] = 1000;
  return s;
}

// every sample in `violating` (on the grid of `finest_factor` samples per
// path interval of the 11 path points) at a time in [t0, t1]
void ExpectViolatingWithin(const std::vector<int>& violating, int finest_factor, double t0,
                           double t1) {
  ASSERT_FALSE(violating.empty());
  for (int j : violating) {
    const double t = static_cast<double>(j) / (finest_factor * 10);
    EXPECT_GE(t, t0) << j;
    EXPECT_LE(t, t1) << j;
  }
}

// A plan whose steering is within its limit at every path point (and whose
// end point is the goal) but not in between: the solver converges at the
// path points at once, and the dense check turns that into `stalled`, naming
// what it found. (Issue 10's exchange method adds rows at such times and
// iterates; max_iterations = 0 keeps this case about the downgrade.)
TEST(DenseCheckBetweenPoints, SteeringPeakBetweenPathPointsEndsStalled) {
  Scenario s = Car(10, 11);
  s.limits.steering = testing::Deg(20);
  s.planner.max_iterations = 0;
  const Eigen::MatrixXd guess = SwingingSteering(s, 100, testing::Deg(35));

  // the goal is where the planner's own integration of the guess ends
  s.goal = Eigen::VectorXd::Zero(4);
  Eigen::VectorXd lambda = StackedCoefficients(guess);
  {
    const PathRefiner probe(s);
    PathData d = probe.integrator().CreateData(/*sensitivity=*/false);
    probe.integrator().Integrate(s.start, lambda, &d);
    ASSERT_EQ(d.states.cols(), 11);  // states x path points
    s.goal = d.states.col(10);
    // the steering at the path points is zero (within the limit)
    EXPECT_LT(d.states.row(2).cwiseAbs().maxCoeff(), 1e-9) << d.states.row(2);
  }

  // the refinement alone, without added samples: converged at the path
  // points, downgraded by the dense check
  RefineOptions no_exchange;
  no_exchange.exchange_rounds = 0;
  const PathRefiner refiner(s, no_exchange);
  const RefineSummary r = refiner.Refine(&lambda, 10);
  EXPECT_EQ(r.solver.status, SolverStatus::kStalled) << r.solver.message;
  EXPECT_EQ(r.solver.iterations, 0);
  EXPECT_NE(r.solver.message.find("converged at the path points, but the dense check found "
                                  "steering violated by"),
            std::string::npos)
      << r.solver.message;
  // the excursion is the dense check's: the peak beyond the limit (35 - 20
  // deg) as sampled 10 times per path interval, 35 sin(72 deg) - 20 deg
  EXPECT_NEAR(r.solver.max_violation, testing::Deg(35 * std::sin(testing::Deg(72)) - 20),
              1e-4);  // integrated
  EXPECT_LE(r.solver.max_violation, testing::Deg(15));

  // the whole planner never reports the given guess converged: its attempt
  // names the dense check's finding
  const Plan plan = PlanScenario(s, &guess);
  ASSERT_FALSE(plan.attempts.empty());
  EXPECT_EQ(plan.attempts[0].seed, "given");
  EXPECT_NE(plan.attempts[0].status, SolverStatus::kConverged);
  EXPECT_NE(plan.attempts[0].message.find("dense check found steering violated by"),
            std::string::npos)
      << plan.attempts[0].message;

  // with the peak below the limit the same plan converges
  s.limits.steering = testing::Deg(40);
  const Plan within = PlanScenario(s, &guess);
  EXPECT_EQ(within.summary.status, SolverStatus::kConverged) << within.summary.message;
  EXPECT_EQ(within.summary.max_violation, 0.0);
}

// A straight run fast enough that the tractor (48 in long) moves 100 in
// between path points, past a 2 in thick wall across its lane placed where
// no path point puts the body. Checking the body at the path points only
// (CheckState at each) finds nothing; the dense check finds the overlap.
TEST(DenseCheckBetweenPoints, ThinObstacleBetweenPathPointsIsFoundOnlyByTheDenseCheck) {
  // the wall at x in [560, 562] lies between path points 5 and 6
  Eigen::VectorXd lambda;
  Scenario s = FastRun({{560, -30}, {562, -30}, {562, 30}, {560, 30}}, &lambda);
  s.goal << 1000, 0, 0, 0;
  const TractorTrailerModel model(s.vehicle);
  const int M = 2 * s.planner.harmonics + 1;

  // path points only
  const PathIntegrator integrator(model, s.planner.harmonics, s.planner.path_points, 2);
  PathData data = integrator.CreateData(/*sensitivity=*/false);
  integrator.Integrate(s.start, lambda, &data);
  ASSERT_EQ(data.states.cols(), 11);  // states x path points
  double at_path_points = 0;
  for (int j = 0; j < 11; ++j) {
    const Eigen::VectorXd x = data.states.col(j);
    EXPECT_NEAR(x[0], 100.0 * j, 1e-9);
    at_path_points = std::max(at_path_points, CheckState(s, model, x).max_penetration);
  }
  EXPECT_EQ(at_path_points, 0.0);

  // dense
  const DenseCheckResult dense = DenseCheck(s, model, lambda);
  EXPECT_GT(dense.max_penetration, 1.0);  // the whole 2 in wall inside the body
  EXPECT_EQ(dense.worst.rfind("tractor x obstacles[0]", 0), 0u) << dense.worst;
  EXPECT_GT(dense.worst_time, 0.5);
  EXPECT_LT(dense.worst_time, 0.6);

  // the planner: the guess satisfies every path point, but it is never
  // reported converged: with no Newton iteration allowed, the dense check's
  // violation cannot be removed (path_refiner_test covers the downgrade and
  // the exchange rounds that fix it when iterations are allowed)
  s.planner.max_iterations = 0;
  const Eigen::MatrixXd guess = Eigen::Map<const Eigen::MatrixXd>(lambda.data(), M, 2).transpose();
  const Plan plan = PlanScenario(s, &guess);
  EXPECT_NE(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  EXPECT_EQ(plan.summary.message.rfind("no seed converged: given: ", 0), 0u)
      << plan.summary.message;
  ASSERT_FALSE(plan.attempts.empty());
  EXPECT_EQ(plan.attempts[0].seed, "given");
  EXPECT_NE(plan.attempts[0].status, SolverStatus::kConverged);
}

// The same thin wall with the dense check on the path points alone (factor
// 1): the samples miss it, but the certificate cannot clear the 100 in
// intervals and samples them again, finer, until the overlap is found.
TEST(DenseCheckBetweenPoints, TheCertificateFindsTheWallTheSamplesMiss) {
  Eigen::VectorXd lambda;
  Scenario s = FastRun({{560, -30}, {562, -30}, {562, 30}, {560, 30}}, &lambda);
  const TractorTrailerModel model(s.vehicle);
  std::vector<int> violating;
  const DenseCheckResult r = DenseCheck(s, model, lambda, 1, &violating);
  EXPECT_GT(r.max_penetration, 1.0);
  EXPECT_FALSE(r.CollisionFree());
  EXPECT_GT(r.finest_factor, 1);
  EXPECT_LT(r.min_clearance_bound, 0);
  // reported on the finest grid, around the times the body spans the wall
  // (axle from x = 523 to 573: t from 0.523 to 0.573)
  ExpectViolatingWithin(violating, r.finest_factor, 0.5, 0.6);

  // moved 5 in beside the lane the same samples certify a clearance
  s.obstacles = {{{560, 16}, {562, 16}, {562, 40}, {560, 40}}};
  const DenseCheckResult beside = DenseCheck(s, model, lambda, 1, &violating);
  EXPECT_TRUE(beside.CollisionFree()) << beside.min_clearance_bound;
  EXPECT_TRUE(violating.empty());
  EXPECT_GT(beside.min_clearance_bound, 0);
  EXPECT_LE(beside.min_clearance_bound, 5.0 + 1e-9);
}

// With a required clearance c the certificate must reach c / 2 between the
// samples (kClearanceBetweenSamplesShare). The same fast run with a thin wall
// 5 in beside the lane: on the path points alone (factor 1) no sample puts
// the body beside the wall (the nearest are 23 in and 27 in from it), so
// every sample keeps a c of 8 or 12; between them the body passes 5 in from
// it. Half of 8 is certified on a finer grid; half of 12 cannot be, and the
// samples around the wall go to the exchange method.
TEST(DenseCheckBetweenPoints, WithAClearanceTheCertificateMustReachHalfOfIt) {
  Eigen::VectorXd lambda;
  const Scenario s = FastRun({{560, 16}, {562, 16}, {562, 40}, {560, 40}}, &lambda);
  const TractorTrailerModel model(s.vehicle);
  ASSERT_EQ(kClearanceBetweenSamplesShare, 0.5);
  std::vector<int> violating;

  const DenseCheckResult half_of_8 = DenseCheck(s, model, lambda, 1, &violating, 0, 8.0);
  EXPECT_EQ(half_of_8.max_clearance_shortfall, 0);  // every sample keeps 8
  EXPECT_TRUE(violating.empty());
  EXPECT_GE(half_of_8.min_clearance_bound, 4.0);
  EXPECT_LE(half_of_8.min_clearance_bound, 5.0 + 1e-9);
  EXPECT_GT(half_of_8.finest_factor, 1);  // not certified on the path points alone

  const DenseCheckResult half_of_12 = DenseCheck(s, model, lambda, 1, &violating, 0, 12.0);
  EXPECT_EQ(half_of_12.max_clearance_shortfall, 0);  // every sample keeps 12
  EXPECT_TRUE(half_of_12.CollisionFree());
  EXPECT_LT(half_of_12.min_clearance_bound, 6.0);
  // what the exchange method is given: the finest grid's samples around the
  // times the body passes the wall (axle from x = 523 to 573)
  ExpectViolatingWithin(violating, half_of_12.finest_factor, 0.5, 0.6);
}

}  // namespace
}  // namespace pathwarp
