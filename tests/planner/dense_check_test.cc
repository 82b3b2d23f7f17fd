#include "pathwarp/planner/dense_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/polygon.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

// straight ahead at constant speed: lambda holds only the mean speed
Eigen::VectorXd Straight(const Scenario& s, double speed) {
  const int M = 2 * s.planner.harmonics + 1;
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(M * s.vehicle.num_inputs());
  lambda[0] = speed;
  return lambda;
}

TEST(DenseCheck, FindsTheBodyAndObstacleOfAnOverlap) {
  Scenario s = testing::PaperDockFree();
  s.collision_points = 28;
  s.obstacles = {{{80, -30}, {90, -30}, {90, 30}, {80, 30}}};  // a wall across the road
  const TractorTrailerModel model(s.vehicle);
  const DenseCheckResult r = DenseCheck(s, model, Straight(s, 100));
  EXPECT_EQ(r.samples, 1001);
  EXPECT_GT(r.max_penetration, 5.0);
  EXPECT_EQ(r.worst.find("tractor x obstacles[0]"), 0u) << r.worst;
  // ignored when the scenario does not check collisions
  s.collision_points = 0;
  EXPECT_EQ(DenseCheck(s, model, Straight(s, 100)).max_violation, 0.0);
}

TEST(DenseCheck, MeasuresLimitsBetweenPathPoints) {
  Scenario s = testing::PaperDockFree();
  s.limits.steering = testing::Deg(10);
  const TractorTrailerModel model(s.vehicle);
  Eigen::VectorXd lambda = Straight(s, 50);
  const int M = 2 * s.planner.harmonics + 1;
  // steering rate sin(2 pi 20 t): steering peaks between the path points
  lambda[M + 2 * 20] = 0.5 * 2 * M_PI * 20;
  const DenseCheckResult r = DenseCheck(s, model, lambda);
  // phi(t) = 0.5 (1 - cos(40 pi t)), max 1 rad
  EXPECT_NEAR(r.max_limit_excursion, 1.0 - testing::Deg(10), 1e-3);
  EXPECT_EQ(r.worst, "steering");
}

TEST(CheckState, StartInsideAnObstacle) {
  Scenario s = testing::PaperDockFree();
  s.collision_points = 28;
  s.obstacles = {{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}};
  const TractorTrailerModel model(s.vehicle);
  const DenseCheckResult r = CheckState(s, model, s.start);
  EXPECT_GT(r.max_penetration, 0);
}

TEST(ConvexSeparation, DistanceWhenApartDepthWhenOverlapping) {
  const Polygon unit = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  // corner to corner: (2, 2) - (1, 1)
  const Polygon diagonal = {{2, 2}, {3, 2}, {3, 3}, {2, 3}};
  EXPECT_NEAR(ConvexSeparation(unit, diagonal), std::sqrt(2.0), 1e-12);
  // vertex to edge (a triangle's tip 0.25 above the square's top)
  const Polygon tip = {{0.5, 1.25}, {1.5, 2}, {-0.5, 2}};
  EXPECT_NEAR(ConvexSeparation(unit, tip), 0.25, 1e-12);
  EXPECT_NEAR(ConvexSeparation(tip, unit), 0.25, 1e-12);
  // overlapping by 0.25 along x
  const Polygon shifted = {{0.75, 0}, {1.75, 0}, {1.75, 1}, {0.75, 1}};
  EXPECT_NEAR(ConvexSeparation(unit, shifted), -0.25, 1e-12);
  EXPECT_EQ(ConvexSeparation(unit, {{1, 0}, {2, 0}, {2, 1}, {1, 1}}), 0.0);  // touching
}

// A straight run beside a wall 2 in from the bodies' sides: every sample is
// 2 in clear, and the certificate bounds the clearance between the samples
// by 2 in less half the motion of a sample interval.
TEST(DenseCheck, CertifiesTheClearanceBetweenSamples) {
  Scenario s = testing::PaperDockFree();
  s.collision_points = 28;
  const double half_width = s.vehicle.tractor.width / 2;
  ASSERT_LE(s.vehicle.trailers[0].width / 2, half_width);
  s.obstacles = {{{-200, half_width + 2}, {300, half_width + 2}, {300, 60}, {-200, 60}}};
  const TractorTrailerModel model(s.vehicle);
  std::vector<int> violating;
  const DenseCheckResult r = DenseCheck(s, model, Straight(s, 100), 10, &violating);
  EXPECT_TRUE(r.CollisionFree());
  EXPECT_TRUE(violating.empty());
  EXPECT_EQ(r.finest_factor, 10);  // certified on the first grid
  EXPECT_NEAR(r.max_step_motion, 1.05 * 100.0 / 1000, 1e-9);
  EXPECT_LE(r.min_clearance_bound, 2.0 + 1e-9);
  EXPECT_GE(r.min_clearance_bound, 2.0 - r.max_step_motion / 2 - 1e-9);
  // without obstacles there is nothing to bound
  s.collision_points = 0;
  EXPECT_EQ(DenseCheck(s, model, Straight(s, 100)).min_clearance_bound,
            std::numeric_limits<double>::infinity());
}

// On a swerving path past a corner, the certificate is a lower bound on the
// exact clearance (measured at 20 000 samples), and not far below it.
TEST(DenseCheck, TheBoundIsBelowTheExactClearanceOfASwervingPath) {
  Scenario s = testing::PaperDockFree();
  s.collision_points = 28;
  s.obstacles = {{{82.8, -4.6}, {99, -15}, {79, -20}}};  // outside the left turn
  const TractorTrailerModel model(s.vehicle);
  Eigen::VectorXd lambda = Straight(s, 150);
  const int M = 2 * s.planner.harmonics + 1;
  lambda[M + 2] = 1.5;  // steering rate 1.5 sin(2 pi t)
  const DenseCheckResult r = DenseCheck(s, model, lambda, 1);
  // the exact clearance, densely
  const int points = 20000;
  const PathIntegrator integrator(model, s.planner.harmonics, points, 1);
  PathData data = integrator.CreateData(false);
  integrator.Integrate(s.start, lambda, &data);
  const std::vector<BodyRectangle> rects = BodyRectangles(s.vehicle);
  double exact = std::numeric_limits<double>::infinity();
  for (int j = 0; j < points; ++j) {
    for (int b = 0; b < model.num_bodies(); ++b) {
      const Polygon body = BodyOutline(model, rects[b], data.states.col(j), b);
      exact = std::min(exact, ConvexSeparation(body, s.obstacles[0]));
    }
  }
  ASSERT_GT(exact, 0.5) << "the test's path should pass the obstacle";
  ASSERT_LT(exact, 10.0) << "the test's path should come near the obstacle";
  EXPECT_TRUE(r.CollisionFree()) << r.min_clearance_bound;
  EXPECT_LE(r.min_clearance_bound, exact + 1e-6);
  EXPECT_GE(r.min_clearance_bound, exact - r.max_step_motion);
}

}  // namespace
}  // namespace pathwarp
