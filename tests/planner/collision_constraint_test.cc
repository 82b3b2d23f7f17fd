#include "pathwarp/planner/collision_constraint.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/jacobian_checker.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

class CollisionConstraintTest : public ::testing::Test {
 protected:
  CollisionConstraintTest()
      : scenario_(testing::PaperDockFree()),
        model_(scenario_.vehicle),
        rects_(BodyRectangles(scenario_.vehicle)) {}

  CollisionConstraint Make(const std::vector<Polygon>& obstacles, double margin, int points = 28) {
    ContourMapOptions o;
    o.resolution = 1.0;
    o.margin = margin;
    map_ = ContourMap(obstacles, o);
    std::vector<Eigen::Vector2d> vertices;
    for (const Polygon& p : obstacles) vertices.insert(vertices.end(), p.begin(), p.end());
    return CollisionConstraint(model_, map_, OutlinePoints(rects_, points), rects_, vertices, 1.0,
                               margin, 11.0);
  }

  Scenario scenario_;
  TractorTrailerModel model_;
  std::vector<BodyRectangle> rects_;
  ContourMap map_;
};

TEST_F(CollisionConstraintTest, JacobianMatchesCentralDifferences) {
  // a block overlapping the tractor's front and the trailer's side
  const std::vector<Polygon> obstacles = {
      {{20.3, -30.7}, {60.1, -30.2}, {60.4, 4.6}, {20.6, 5.1}},
      {{-40.2, 6.3}, {-20.7, 6.1}, {-20.4, 30.2}, {-40.5, 30.5}}};
  const CollisionConstraint c = Make(obstacles, 0.5);
  Eigen::VectorXd x(5);
  x << 0.37, 0.21, 0.1, 0.05, -0.08;
  Eigen::VectorXd v(c.num_rows());
  Eigen::MatrixXd J(c.num_rows(), 5);
  c.Evaluate(x, v, J, true);
  ASSERT_GT(v.maxCoeff(), 1.0) << "the test state must collide";
  auto fn = [&](const Eigen::VectorXd& xx) {
    Eigen::VectorXd out(c.num_rows());
    Eigen::MatrixXd unused(c.num_rows(), 5);
    c.Evaluate(xx, out, unused, false);
    return out;
  };
  JacobianCheckOptions opt;
  opt.step = 1e-7;
  opt.tolerance = 1e-4;
  const JacobianCheckResult r = CheckJacobian(fn, x, J, opt);
  EXPECT_TRUE(r.ok) << r.message << " (row " << c.RowName(r.worst_row) << ")";
}

TEST_F(CollisionConstraintTest, FreeSpaceIsFeasible) {
  const CollisionConstraint c = Make({{{100, 100}, {120, 100}, {120, 120}, {100, 120}}}, 0.5);
  Eigen::VectorXd v(c.num_rows());
  Eigen::MatrixXd J(c.num_rows(), 5);
  c.Evaluate(Eigen::VectorXd::Zero(5), v, J, true);
  EXPECT_LE(v.maxCoeff(), 0.0);
}

// An obstacle corner poking 1 in into the tractor's side halfway between two
// sampled points is invisible to the points but seen by the corner row.
TEST_F(CollisionConstraintTest, CornerBetweenSampledPointsIsCaught) {
  // tractor side y = -11 between the points at x = 8.2 and x = 17.8
  const Polygon wedge = {{12.0, -10.0}, {9.0, -25.0}, {15.0, -25.0}};
  const CollisionConstraint c = Make({wedge}, 0.0);
  Eigen::VectorXd v(c.num_rows());
  Eigen::MatrixXd J(c.num_rows(), 5);
  c.Evaluate(Eigen::VectorXd::Zero(5), v, J, true);
  const int np = static_cast<int>(c.points().size());
  EXPECT_LE(v.head(np).maxCoeff(), 0.0) << "no sampled point is inside";
  EXPECT_NEAR(v[np], 1.0, 1e-9) << c.RowName(np);  // the tip is 1 in deep in the tractor
  EXPECT_GT(J.row(np).norm(), 0.0);
}

TEST(OutlinePoints, SpreadsPointsOverAllBodiesWithCorners) {
  const Scenario s = testing::PaperDockFree();
  const std::vector<BodyRectangle> rects = BodyRectangles(s.vehicle);
  ASSERT_EQ(rects.size(), 2u);
  EXPECT_DOUBLE_EQ(rects[0].rear, -11);
  EXPECT_DOUBLE_EQ(rects[0].front, 37);
  EXPECT_DOUBLE_EQ(rects[1].front, 39);
  const std::vector<BodyPoint> pts = OutlinePoints(rects, 28);
  ASSERT_EQ(pts.size(), 28u);
  int per_body[2] = {0, 0};
  for (const BodyPoint& p : pts) {
    ++per_body[p.body];
    const BodyRectangle& r = rects[p.body];
    // on the outline
    const bool on_x = std::abs(p.p_B.x() - r.rear) < 1e-9 || std::abs(p.p_B.x() - r.front) < 1e-9;
    const bool on_y = std::abs(std::abs(p.p_B.y()) - r.half_width) < 1e-9;
    EXPECT_TRUE(on_x || on_y);
  }
  EXPECT_GE(per_body[0], 4);
  EXPECT_GE(per_body[1], 4);
}

}  // namespace
}  // namespace pathwarp
