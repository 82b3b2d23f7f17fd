#include "pathwarp/planner/dense_check.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace pathwarp
