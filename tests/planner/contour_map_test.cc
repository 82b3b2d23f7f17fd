#include "pathwarp/planner/contour_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/polygon.h"
#include "planner/allocation_counter.h"  // counts allocations in this program

namespace pathwarp {
namespace {

using Eigen::Vector2d;

Polygon Rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// a U-shaped loading dock (bay open toward +y), a clockwise box and a
// triangle; they do not overlap
std::vector<Polygon> Scene() {
  Polygon box = Rectangle(40, -5, 48, 3);
  std::reverse(box.begin(), box.end());
  return {{{0, 0}, {30, 0}, {30, 20}, {20, 20}, {20, 5}, {10, 5}, {10, 20}, {0, 20}},
          box,
          {{38, 10}, {50, 12}, {41, 19}}};
}

// the exact cost field the map samples: max(0, margin - min_k d_k(p))
double TrueCost(const std::vector<Polygon>& obstacles, double margin, const Vector2d& p,
                int* nearest = nullptr) {
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < static_cast<int>(obstacles.size()); ++k) {
    const double dk = SignedDistance(obstacles[k], p);
    if (dk < d) {
      d = dk;
      if (nearest != nullptr) *nearest = k;
    }
  }
  return std::max(0.0, margin - d);
}

// random point strictly inside a grid cell, at least `border` (fraction of a
// cell) away from the cell's edges; fx, fy receive its cell coordinates
Vector2d RandomCellPoint(const ContourMap& map, std::mt19937& rng, double border, double* fx,
                         double* fy) {
  std::uniform_int_distribution<int> ui(0, map.nx() - 2), uj(0, map.ny() - 2);
  std::uniform_real_distribution<double> uf(border, 1 - border);
  *fx = uf(rng);
  *fy = uf(rng);
  return map.CornerPosition(ui(rng), uj(rng)) + map.resolution() * Vector2d(*fx, *fy);
}

// Central-difference check of a scalar field f(p, gradient*) at `points`:
// the worst absolute gradient error and where it occurs.
struct GradientCheck {
  double worst_error = 0;
  Vector2d worst_point = Vector2d::Zero();
  Vector2d analytic = Vector2d::Zero();
  Vector2d numeric = Vector2d::Zero();
};

GradientCheck CheckGradient(const std::function<double(const Vector2d&, Vector2d*)>& f,
                            const std::vector<Vector2d>& points, double h) {
  GradientCheck result;
  for (const Vector2d& p : points) {
    Vector2d analytic = Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    f(p, &analytic);
    Vector2d numeric;
    for (int a = 0; a < 2; ++a) {
      const Vector2d dp = h * Vector2d::Unit(a);
      numeric[a] = (f(p + dp, nullptr) - f(p - dp, nullptr)) / (2 * h);
    }
    const double error = (analytic - numeric).cwiseAbs().maxCoeff();
    if (!(error <= result.worst_error)) {  // also catches NaN
      result = {error, p, analytic, numeric};
    }
  }
  return result;
}

ContourMapOptions Options(double resolution, double margin) {
  ContourMapOptions options;
  options.resolution = resolution;
  options.margin = margin;
  return options;
}

TEST(ContourMapOptionsTest, Validate) {
  EXPECT_EQ(ValidationError(ContourMapOptions()), "");
  EXPECT_EQ(ValidationError(Options(0, 1)), "resolution: expected a positive finite number, got 0");
  EXPECT_EQ(ValidationError(Options(1, -2)),
            "margin: expected a non-negative finite number, got -2");
  EXPECT_EQ(ValidationError(Options(1, std::numeric_limits<double>::quiet_NaN())),
            "margin: expected a non-negative finite number, got nan");
  ContourMapOptions options;
  options.padding = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ValidationError(options), "padding: expected a non-negative finite number, got inf");
}

TEST(ContourMapTest, ThrowsOnBadInput) {
  std::vector<Polygon> obstacles = Scene();
  obstacles[1] = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  try {
    ContourMap map(obstacles);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "ContourMap: obstacle 1: edges 0 and 2 intersect");
  }
  EXPECT_THROW(ContourMap(Scene(), Options(-1, 0)), std::invalid_argument);
  try {
    ContourMap map(Scene(), Options(1e-4, 0));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_corners"), std::string::npos) << e.what();
  }
}

TEST(ContourMapTest, EmptyMapIsFree) {
  for (const ContourMap& map : {ContourMap(), ContourMap({}, Options(0.5, 2))}) {
    Vector2d g = Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    EXPECT_EQ(map.Cost({1, 2}, &g), 0);
    EXPECT_EQ(g, Vector2d::Zero());
    EXPECT_EQ(map.InterpolatedGradient({1, 2}), Vector2d::Zero());
    EXPECT_EQ(map.nx(), 0);
    EXPECT_TRUE(map.grid_box().isEmpty());
  }
}

TEST(ContourMapTest, GridCoversObstaclesWithPadding) {
  ContourMapOptions options = Options(0.5, 1.5);
  options.padding = 0.2;  // less than margin + resolution: that is used instead
  const ContourMap map(Scene(), options);
  EXPECT_TRUE(map.obstacle_box().isApprox(Eigen::AlignedBox2d(Vector2d(0, -5), Vector2d(50, 20))));
  EXPECT_TRUE(map.grid_box().contains(map.obstacle_box().min() - Vector2d::Constant(2.0)));
  EXPECT_TRUE(map.grid_box().contains(map.obstacle_box().max() + Vector2d::Constant(2.0)));
  EXPECT_TRUE(map.origin().isApprox(Vector2d(-2, -7)));
  EXPECT_EQ(map.nx(), 109);  // (50 + 4) / 0.5 + 1
  EXPECT_EQ(map.ny(), 59);   // (25 + 4) / 0.5 + 1
  EXPECT_EQ(map.resolution(), 0.5);
  EXPECT_EQ(map.margin(), 1.5);
  // the outer two rings of corners are free, so Cost() is continuous at the border
  for (int i = 0; i < map.nx(); ++i) {
    for (int j : {0, 1, map.ny() - 2, map.ny() - 1}) EXPECT_EQ(map.CornerCost(i, j), 0);
  }
  for (int j = 0; j < map.ny(); ++j) {
    for (int i : {0, 1, map.nx() - 2, map.nx() - 1}) EXPECT_EQ(map.CornerCost(i, j), 0);
  }
}

TEST(ContourMapTest, CornersSampleTheExactCost) {
  // overlapping obstacles: the cost follows the deepest one
  std::vector<Polygon> obstacles = Scene();
  obstacles.push_back(Rectangle(25, 15, 35, 25));
  for (double margin : {0.0, 1.5}) {
    const ContourMap map(obstacles, Options(0.5, margin));
    int positive = 0;
    for (int j = 0; j < map.ny(); ++j) {
      for (int i = 0; i < map.nx(); ++i) {
        const Vector2d q = map.CornerPosition(i, j);
        const double truth = TrueCost(obstacles, margin, q);
        ASSERT_NEAR(map.CornerCost(i, j), truth, 1e-12) << "corner " << i << ", " << j;
        ASSERT_NEAR(map.Cost(q), truth, 1e-12) << "corner " << i << ", " << j;
        const Vector2d g = map.CornerGradient(i, j);
        if (truth > 0) {
          ++positive;
          ASSERT_NEAR(g.norm(), 1, 1e-12);
        } else {
          ASSERT_EQ(g, Vector2d::Zero());
        }
      }
    }
    EXPECT_GT(positive, 1000);
  }
}

// Between corners the interpolant is a convex combination of corner values of
// the 1-Lipschitz cost c, so |Cost(p) - c(p)| <= sum_k w_k |p - corner_k| <=
// resolution * sqrt(fx (1 - fx) + fy (1 - fy)) <= resolution / sqrt(2).
TEST(ContourMapTest, InterpolationErrorWithinLipschitzBound) {
  const std::vector<Polygon> obstacles = Scene();
  std::mt19937 rng(3);
  for (double resolution : {2.0, 0.5, 0.125}) {
    const double margin = 1.0;
    const ContourMap map(obstacles, Options(resolution, margin));
    double worst = 0;
    for (int k = 0; k < 5000; ++k) {
      double fx, fy;
      const Vector2d p = RandomCellPoint(map, rng, 0.0, &fx, &fy);
      const double error = std::abs(map.Cost(p) - TrueCost(obstacles, margin, p));
      const double bound = resolution * std::sqrt(fx * (1 - fx) + fy * (1 - fy));
      ASSERT_LE(error, bound + 1e-12) << "at " << p.transpose();
      ASSERT_LE(bound, resolution / std::sqrt(2.0) + 1e-15);
      worst = std::max(worst, error);
    }
    EXPECT_GT(worst, 0) << "the test points should include some interpolation error";
  }
}

TEST(ContourMapTest, CostGradientMatchesCentralDifferences) {
  const ContourMap map(Scene(), Options(0.5, 1.5));
  std::mt19937 rng(4);
  std::vector<Vector2d> points;
  for (int k = 0; k < 3000; ++k) {
    double fx, fy;
    points.push_back(RandomCellPoint(map, rng, 0.01, &fx, &fy));
  }
  const auto cost = [&map](const Vector2d& p, Vector2d* g) { return map.Cost(p, g); };
  // the interpolant is linear along each axis inside a cell: only rounding remains
  const double h = 1e-3 * map.resolution();
  const GradientCheck check = CheckGradient(cost, points, h);
  EXPECT_LT(check.worst_error, 1e-9)
      << "at " << check.worst_point.transpose() << ": analytic " << check.analytic.transpose()
      << ", numeric " << check.numeric.transpose();
}

TEST(ContourMapTest, GradientCheckerCatchesAWrongGradient) {
  const ContourMap map(Scene(), Options(0.5, 1.5));
  std::vector<Vector2d> points;
  for (int k = 0; k < 200; ++k) points.push_back({0.1 + 0.25 * k, 2.3 + 0.05 * k});
  // the paper's interpolated gradient is not the derivative of the interpolant
  const auto wrong = [&map](const Vector2d& p, Vector2d* g) {
    if (g != nullptr) *g = map.InterpolatedGradient(p) * 1.1;
    return map.Cost(p);
  };
  EXPECT_GT(CheckGradient(wrong, points, 1e-4).worst_error, 1e-2);
}

TEST(ContourMapTest, GradientLeadsOutOfTheObstacles) {
  const std::vector<Polygon> obstacles = Scene();
  const double margin = 0.5;
  const ContourMap map(obstacles, Options(0.5, margin));
  // at corners inside: stepping `depth` along -gradient reaches the boundary
  int inside = 0;
  for (int j = 0; j < map.ny(); ++j) {
    for (int i = 0; i < map.nx(); ++i) {
      const Vector2d q = map.CornerPosition(i, j);
      int k = -1;
      const double depth = TrueCost(obstacles, margin, q, &k) - margin;
      if (depth <= 0) continue;
      ++inside;
      const Vector2d g = map.CornerGradient(i, j);
      ASSERT_NEAR(SignedDistance(obstacles[k], q - depth * g), 0, 1e-9);
      // a little farther is not inside (it may run along an edge from a reflex corner)
      ASSERT_GE(SignedDistance(obstacles[k], q - (depth + 1e-6) * g), -1e-12)
          << "corner " << q.transpose() << " depth " << depth << " gradient " << g.transpose();
    }
  }
  EXPECT_GT(inside, 500);
  // from random points inside, steps along -Cost() gradient leave every obstacle
  std::mt19937 rng(5);
  int started = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    double fx, fy;
    Vector2d p = RandomCellPoint(map, rng, 0.0, &fx, &fy);
    if (TrueCost(obstacles, margin, p) <= margin) continue;
    ++started;
    const double step = 0.25 * map.resolution();
    for (int s = 0; s < 400 && TrueCost(obstacles, margin, p) > margin; ++s) {
      Vector2d g;
      map.Cost(p, &g);
      ASSERT_GT(g.norm(), 0) << "stuck at " << p.transpose();
      p -= step * g.normalized();
    }
    EXPECT_LE(TrueCost(obstacles, margin, p), margin) << "still inside at " << p.transpose();
  }
  EXPECT_GT(started, 200);
}

TEST(ContourMapTest, OutsideTheGridAndNonFinite) {
  const ContourMap map(Scene(), Options(0.5, 1.5));
  Vector2d g;
  for (const Vector2d& p : {Vector2d(-100, 0), Vector2d(0, 100), Vector2d(1e300, -1e300)}) {
    EXPECT_EQ(map.Cost(p, &g), 0);
    EXPECT_EQ(g, Vector2d::Zero());
    EXPECT_EQ(map.InterpolatedGradient(p), Vector2d::Zero());
  }
  // the far grid corner is inside the grid
  const Vector2d far = map.CornerPosition(map.nx() - 1, map.ny() - 1);
  EXPECT_EQ(map.Cost(far, &g), 0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(map.Cost({nan, 0}, &g)));
  EXPECT_TRUE(g.hasNaN());
  EXPECT_TRUE(map.InterpolatedGradient({0, nan}).hasNaN());
}

TEST(ContourMapTest, InterpolatedGradientAtCorners) {
  const ContourMap map(Scene(), Options(0.5, 1.5));
  for (int j = 0; j < map.ny(); j += 7) {
    for (int i = 0; i < map.nx(); i += 5) {
      EXPECT_TRUE(
          (map.InterpolatedGradient(map.CornerPosition(i, j)) - map.CornerGradient(i, j)).norm() <
          1e-9);
    }
  }
}

TEST(ContourMapTest, CostDoesNotAllocate) {
  const ContourMap map(Scene(), Options(0.5, 1.5));
  std::mt19937 rng(6);
  std::vector<Vector2d> points(1000);
  std::uniform_real_distribution<double> ux(-5, 55), uy(-10, 25);
  for (Vector2d& p : points) p = {ux(rng), uy(rng)};
  double sink = 0;
  Vector2d g;
  const long before = testing::AllocationCount();
  for (const Vector2d& p : points) {
    sink += map.Cost(p);
    sink += map.Cost(p, &g) + g.sum();
    sink += map.InterpolatedGradient(p).sum();
  }
  EXPECT_EQ(testing::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
  // the counter itself works
  const long counted = testing::AllocationCount();
  const std::vector<Vector2d> copy = points;
  EXPECT_EQ(testing::AllocationCount() - counted, 1);
}

// A yard of about 300 x 200 units: a U-shaped dock against the back wall and
// two buildings; resolution 1 (about 67k corners). Build time is recorded
// (XML property build_time_ms), not asserted: timing belongs in benchmarks.
TEST(ContourMapTest, DockYardSizedMap) {
  const std::vector<Polygon> yard = {
      {{100, 150},
       {200, 150},
       {200, 195},
       {165, 195},
       {165, 160},
       {135, 160},
       {135, 195},
       {100, 195}},
      Rectangle(0, 195, 300, 200),
      Rectangle(0, 0, 60, 80),
      {{240, 0}, {300, 0}, {300, 120}, {270, 120}, {240, 60}},
  };
  const ContourMap map(yard, Options(1.0, 5.0));
  EXPECT_EQ(map.nx(), 313);
  EXPECT_EQ(map.ny(), 213);
  RecordProperty("build_time_ms", std::to_string(map.build_time_ms()));
  RecordProperty("corners", std::to_string(map.nx() * map.ny()));
  std::printf("contour map %d x %d corners built in %.3f ms\n", map.nx(), map.ny(),
              map.build_time_ms());
  // the bay stays free; the walls cost margin + depth
  EXPECT_EQ(map.Cost({150, 175}), 0);
  EXPECT_NEAR(map.Cost({117, 175}), 5 + 17, 1e-9);
}

}  // namespace
}  // namespace pathwarp
