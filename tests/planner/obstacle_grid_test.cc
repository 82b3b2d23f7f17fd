// ObstacleGrid: a lower bound on the exact clearance everywhere, and a grid
// distance to the goal that goes around the obstacles.
#include "pathwarp/planner/obstacle_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/polygon.h"

namespace pathwarp {
namespace {

const std::vector<Polygon> kObstacles = {{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {0, 4}},  // an L
                                         {{6, 2}, {8, 2}, {7, 5}}};  // a triangle

double ExactClearance(const Eigen::Vector2d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const Polygon& o : kObstacles) d = std::min(d, SignedDistance(o, p));
  return d;
}

TEST(ObstacleGrid, ClearanceIsALowerBoundOfTheExactDistance) {
  const Eigen::AlignedBox2d region(Eigen::Vector2d(-3, -3), Eigen::Vector2d(11, 8));
  ObstacleGridOptions o;
  o.resolution = 0.25;
  const ObstacleGrid grid(kObstacles, region, o);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-3, 11), uy(-3, 8);
  double worst_gap = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const double bound = grid.ClearanceLowerBound(p), exact = ExactClearance(p);
    ASSERT_LE(bound, exact + 1e-12) << p.transpose();
    worst_gap = std::max(worst_gap, exact - bound);
  }
  // and it is not uselessly loose: within twice the resolution
  EXPECT_LT(worst_gap, 2 * o.resolution);
  EXPECT_EQ(grid.ClearanceLowerBound(Eigen::Vector2d(50, 0)),
            -std::numeric_limits<double>::infinity())
      << "outside the region";
}

TEST(ObstacleGrid, GoalDistanceGoesAroundTheObstacles) {
  const Eigen::AlignedBox2d region(Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, 10));
  const std::vector<Polygon> wall = {{{-0.5, -6}, {0.5, -6}, {0.5, 6}, {-0.5, 6}}};
  ObstacleGridOptions o;
  o.resolution = 0.2;
  ObstacleGrid grid(wall, region, o);
  EXPECT_EQ(grid.GoalDistance(Eigen::Vector2d(-5, 0)), 0) << "before ComputeGoalDistance";
  grid.ComputeGoalDistance(Eigen::Vector2d(5, 0), 0.5);
  // straight across is 10; around the wall's end (inflated) at least
  // 2 * hypot(5, 6.5) = 16.4
  const double around = grid.GoalDistance(Eigen::Vector2d(-5, 0));
  EXPECT_GT(around, 16.0);
  EXPECT_LT(around, 1.09 * 2 * std::hypot(5.5, 6.5));  // 8-connected paths are <= 8.3 % longer
  // open space: close to the straight-line distance
  const double open = grid.GoalDistance(Eigen::Vector2d(5, 8));
  EXPECT_GT(open, 8 - 2 * o.resolution);
  EXPECT_LT(open, 8 * 1.09 + 2 * o.resolution);
  EXPECT_NEAR(grid.GoalDistance(Eigen::Vector2d(5, 0)), 0, 2 * o.resolution);
}

TEST(ObstacleGrid, EnclosedGoalIsUnreachable) {
  const Eigen::AlignedBox2d region(Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, 10));
  const std::vector<Polygon> ring = {{{-3, -3}, {3, -3}, {3, -2}, {-3, -2}},
                                     {{-3, 2}, {3, 2}, {3, 3}, {-3, 3}},
                                     {{-3, -2}, {-2, -2}, {-2, 2}, {-3, 2}},
                                     {{2, -2}, {3, -2}, {3, 2}, {2, 2}}};
  ObstacleGridOptions o;
  o.resolution = 0.25;
  ObstacleGrid grid(ring, region, o);
  grid.ComputeGoalDistance(Eigen::Vector2d(0, 0), 0.3);
  EXPECT_EQ(grid.GoalDistance(Eigen::Vector2d(-8, 0)), std::numeric_limits<double>::infinity());
  EXPECT_LT(grid.GoalDistance(Eigen::Vector2d(0.5, 0.5)), 1.0) << "inside the ring";
}

TEST(ObstacleGrid, BadOptionsAreRejected) {
  const Eigen::AlignedBox2d region(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  ObstacleGridOptions o;
  o.resolution = 0;
  EXPECT_NE(ValidationError(o).find("resolution"), std::string::npos);
  EXPECT_THROW(ObstacleGrid({}, region, o), std::invalid_argument);
  o.resolution = 1e-6;
  EXPECT_THROW(ObstacleGrid({}, region, o), std::invalid_argument) << "too many corners";
}

}  // namespace
}  // namespace pathwarp
