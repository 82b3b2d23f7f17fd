#include "pathwarp/planner/polygon.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner/allocation_counter.h"  // counts allocations in this program

namespace pathwarp {
namespace {

using Eigen::Vector2d;

constexpr double kTol = 1e-12;

Polygon Rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Polygon Reversed(Polygon p) {
  std::reverse(p.begin(), p.end());
  return p;
}

// a loading dock: base 0 <= y <= 5 over 0 <= x <= 30, arms 0..10 and
// 20..30 up to y = 20, an open bay 10 < x < 20, 5 < y <= 20 (counter-clockwise)
Polygon Dock() {
  return {{0, 0}, {30, 0}, {30, 20}, {20, 20}, {20, 5}, {10, 5}, {10, 20}, {0, 20}};
}

// a star with `points` tips around c: alternate radii r_out and r_in
Polygon Star(const Vector2d& c, int points, double r_out, double r_in) {
  Polygon p;
  for (int k = 0; k < 2 * points; ++k) {
    const double a = M_PI * k / points;
    const double r = k % 2 == 0 ? r_out : r_in;
    p.push_back(c + r * Vector2d(std::cos(a), std::sin(a)));
  }
  return p;
}

// a comb: teeth pointing up from a bar, many reflex vertices
Polygon Comb(int teeth) {
  Polygon p = {{0, 0}, {4.0 * teeth - 2, 0}};
  for (int k = teeth - 1; k >= 0; --k) {
    const double x = 4.0 * k;
    p.push_back({x + 2, 10});
    p.push_back({x, 10});
    if (k > 0) {
      p.push_back({x, 2});
      p.push_back({x - 2, 2});
    }
  }
  return p;
}

int CountReflex(const Polygon& ccw) {
  const int n = static_cast<int>(ccw.size());
  int r = 0;
  for (int i = 0; i < n; ++i) {
    const Vector2d a = ccw[(i + 1) % n] - ccw[i];
    const Vector2d b = ccw[(i + 2) % n] - ccw[(i + 1) % n];
    r += a.x() * b.y() - a.y() * b.x() < 0;
  }
  return r;
}

// distance from q to the boundary of p by dense sampling (an upper bound,
// within spacing / 2 of the exact distance)
double SampledBoundaryDistance(const Polygon& p, const Vector2d& q, double spacing) {
  double best = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i) {
    const Vector2d a = p[i], b = p[(i + 1) % n];
    const int steps = static_cast<int>(std::ceil((b - a).norm() / spacing));
    for (int s = 0; s <= steps; ++s) {
      best = std::min(best, (a + (b - a) * s / steps - q).norm());
    }
  }
  return best;
}

TEST(SignedAreaTest, OrientationSign) {
  EXPECT_NEAR(SignedArea(Rectangle(0, 0, 2, 3)), 6, kTol);
  EXPECT_NEAR(SignedArea(Reversed(Rectangle(0, 0, 2, 3))), -6, kTol);
  EXPECT_NEAR(SignedArea(Dock()), 30 * 20 - 10 * 15, kTol);
  EXPECT_EQ(SignedArea({{0, 0}, {1, 0}}), 0);
}

TEST(ValidatePolygonTest, AcceptsSimplePolygons) {
  EXPECT_EQ(ValidatePolygon(Rectangle(0, 0, 2, 3)), "");
  EXPECT_EQ(ValidatePolygon(Dock()), "");
  EXPECT_EQ(ValidatePolygon(Reversed(Dock())), "");
  EXPECT_EQ(ValidatePolygon(Star({1, 2}, 7, 5, 2)), "");
  EXPECT_EQ(ValidatePolygon(Comb(5)), "");
  // a straight vertex in the middle of an edge is allowed
  EXPECT_EQ(ValidatePolygon({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}), "");
}

TEST(ValidatePolygonTest, ReportsProblems) {
  EXPECT_EQ(ValidatePolygon({}), "fewer than 3 vertices (got 0)");
  EXPECT_EQ(ValidatePolygon({{0, 0}, {1, 0}}), "fewer than 3 vertices (got 2)");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ValidatePolygon({{0, 0}, {1, nan}, {1, 1}}), "non-finite coordinate at vertex 1");
  EXPECT_EQ(ValidatePolygon({{0, 0}, {1, 0}, {inf, 1}}), "non-finite coordinate at vertex 2");
  EXPECT_EQ(ValidatePolygon({{0, 0}, {1, 0}, {1, 1}, {1, 0}, {0, 1}}),
            "repeated vertex 3 (same as vertex 1)");
  // a closed ring that repeats its first vertex
  EXPECT_EQ(ValidatePolygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}}),
            "repeated vertex 4 (same as vertex 0)");
  EXPECT_EQ(ValidatePolygon({{0, 0}, {1, 0}, {2, 0}}), "zero area");
  EXPECT_EQ(ValidatePolygon({{0, 0}, {1, 1}, {3, 3}, {2, 2}}), "zero area");
  // bow-tie
  EXPECT_EQ(ValidatePolygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), "edges 0 and 2 intersect");
  // vertex 3 touches edge 0
  EXPECT_EQ(ValidatePolygon({{0, 0}, {6, 0}, {6, 4}, {3, 0}, {0, 4}}), "edges 0 and 2 intersect");
  // a spike that folds back along edge 0
  EXPECT_EQ(ValidatePolygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}, {2, 0}}), "edges 0 and 4 overlap");
  EXPECT_EQ(ValidatePolygon({{0, 0}, {4, 0}, {2, 0}, {2, 3}}), "edges 0 and 1 overlap");
}

TEST(PointInPolygonTest, DockInteriorAndBay) {
  for (const Polygon& p : {Dock(), Reversed(Dock())}) {
    EXPECT_TRUE(PointInPolygon(p, {5, 10}));
    EXPECT_TRUE(PointInPolygon(p, {15, 2}));
    EXPECT_TRUE(PointInPolygon(p, {25, 19}));
    EXPECT_FALSE(PointInPolygon(p, {15, 15}));  // the bay
    EXPECT_FALSE(PointInPolygon(p, {15, 5.5}));
    EXPECT_FALSE(PointInPolygon(p, {-1, 10}));
    EXPECT_FALSE(PointInPolygon(p, {31, 0}));
  }
}

TEST(SignedDistanceTest, SquareExactValues) {
  for (const Polygon& p : {Rectangle(0, 0, 2, 2), Reversed(Rectangle(0, 0, 2, 2))}) {
    Vector2d c;
    EXPECT_NEAR(SignedDistance(p, {1, 1}, &c), -1, kTol);        // center
    EXPECT_NEAR(SignedDistance(p, {0.5, 1.2}, &c), -0.5, kTol);  // near the left edge
    EXPECT_TRUE(c.isApprox(Vector2d(0, 1.2)));
    EXPECT_NEAR(SignedDistance(p, {3, 1}, &c), 1, kTol);  // beside an edge
    EXPECT_TRUE(c.isApprox(Vector2d(2, 1)));
    EXPECT_NEAR(SignedDistance(p, {1, -0.5}), 0.5, kTol);
    EXPECT_NEAR(SignedDistance(p, {3, 4}, &c), std::sqrt(1.0 + 4.0), kTol);  // beyond a vertex
    EXPECT_TRUE(c.isApprox(Vector2d(2, 2)));
    EXPECT_NEAR(SignedDistance(p, {-0.3, -0.4}), 0.5, kTol);
    EXPECT_NEAR(SignedDistance(p, {2, 1}), 0, kTol);  // on the boundary
    EXPECT_NEAR(SignedDistance(p, {2, 2}), 0, kTol);
  }
}

TEST(SignedDistanceTest, DockExactValues) {
  const Polygon dock = Dock();
  Vector2d c;
  EXPECT_NEAR(SignedDistance(dock, {15, 15}), 5, kTol);     // bay center: both walls
  EXPECT_NEAR(SignedDistance(dock, {15, 6}, &c), 1, kTol);  // just above the floor
  EXPECT_TRUE(c.isApprox(Vector2d(15, 5)));
  EXPECT_NEAR(SignedDistance(dock, {15, 25}, &c), std::sqrt(50.0), kTol);  // above the mouth
  EXPECT_NEAR(SignedDistance(dock, {25, 25}), 5, kTol);
  EXPECT_NEAR(SignedDistance(dock, {5, 10}), -5, kTol);  // arm center
  EXPECT_NEAR(SignedDistance(dock, {5, 18}), -2, kTol);
  EXPECT_NEAR(SignedDistance(dock, {15, 2}), -2, kTol);  // base, nearer the bottom
  EXPECT_NEAR(SignedDistance(dock, {9, 6}), -1, kTol);   // beside the bay wall
  // inside, nearest to the reflex corner of the bay
  EXPECT_NEAR(SignedDistance(dock, {9.5, 4.5}, &c), -std::sqrt(0.5), kTol);
  EXPECT_TRUE(c.isApprox(Vector2d(10, 5)));
  // outside, the reflex corner seen from the bay
  EXPECT_NEAR(SignedDistance(dock, {11, 6}), 1, kTol);
}

TEST(SignedDistanceTest, MatchesDenseSamplingAtRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-5, 35), uy(-5, 25);
  const Polygon dock = Dock();
  const double spacing = 1e-3;
  for (int k = 0; k < 200; ++k) {
    const Vector2d q(ux(rng), uy(rng));
    const double d = SignedDistance(dock, q);
    const double sampled = SampledBoundaryDistance(dock, q, spacing);
    EXPECT_LE(std::abs(d), sampled + kTol);
    EXPECT_GE(std::abs(d), sampled - spacing / 2);
    EXPECT_EQ(d < 0, PointInPolygon(dock, q));
  }
}

TEST(SignedDistanceTest, GradientIsUnitAndAwayFromPolygon) {
  const Polygon p = Rectangle(0, 0, 2, 2);
  Vector2d g, c;
  SignedDistanceWithGradient(p, {3, 4}, &c, &g);
  EXPECT_TRUE(g.isApprox(Vector2d(1, 2).normalized()));
  SignedDistanceWithGradient(p, {0.5, 1.2}, &c, &g);
  EXPECT_TRUE(g.isApprox(Vector2d(-1, 0)));
  // on the boundary: edge normal, or the mean normal at a vertex
  for (const Polygon& q : {p, Reversed(p)}) {
    SignedDistanceWithGradient(q, {2, 1}, &c, &g);
    EXPECT_TRUE(g.isApprox(Vector2d(1, 0)));
    SignedDistanceWithGradient(q, {2, 2}, &c, &g);
    EXPECT_TRUE(g.isApprox(Vector2d(1, 1).normalized()));
  }
  // central differences away from the medial axis
  const Polygon dock = Dock();
  const double h = 1e-6;
  for (const Vector2d& q : {Vector2d(15, 7), Vector2d(4, 8), Vector2d(33, 22), Vector2d(12, 4.5)}) {
    SignedDistanceWithGradient(dock, q, nullptr, &g);
    const Vector2d fd(
        (SignedDistance(dock, q + Vector2d(h, 0)) - SignedDistance(dock, q - Vector2d(h, 0))) /
            (2 * h),
        (SignedDistance(dock, q + Vector2d(0, h)) - SignedDistance(dock, q - Vector2d(0, h))) /
            (2 * h));
    EXPECT_LT((g - fd).norm(), 1e-6) << "at " << q.transpose();
  }
}

TEST(SignedDistanceTest, DegenerateInputsDoNotCrash) {
  EXPECT_EQ(SignedDistance({}, {0, 0}), std::numeric_limits<double>::infinity());
  EXPECT_NEAR(SignedDistance({{1, 1}}, {4, 5}), 5, kTol);
  EXPECT_NEAR(SignedDistance({{0, 0}, {2, 0}}, {1, -3}), 3, kTol);
}

TEST(IsConvexTest, Shapes) {
  EXPECT_TRUE(IsConvex(Rectangle(0, 0, 1, 1)));
  EXPECT_TRUE(IsConvex(Reversed(Rectangle(0, 0, 1, 1))));
  EXPECT_TRUE(IsConvex({{0, 0}, {1, 0}, {2, 0}, {2, 2}}));
  EXPECT_FALSE(IsConvex(Dock()));
  EXPECT_FALSE(IsConvex(Star({0, 0}, 5, 2, 1)));
}

// the decomposition checks shared by the shapes below
void ExpectValidDecomposition(const Polygon& p, std::mt19937& rng) {
  const std::vector<Polygon> parts = ConvexDecomposition(p);
  ASSERT_FALSE(parts.empty());
  double area = 0;
  for (const Polygon& part : parts) {
    EXPECT_EQ(ValidatePolygon(part), "");
    EXPECT_TRUE(IsConvex(part));
    EXPECT_GT(SignedArea(part), 0);  // counter-clockwise
    area += SignedArea(part);
  }
  EXPECT_NEAR(area, std::abs(SignedArea(p)), 1e-9 * std::abs(SignedArea(p)));
  // Hertel-Mehlhorn bound
  EXPECT_LE(static_cast<int>(parts.size()), 2 * CountReflex(CounterClockwise(p)) + 1);
  // random points: inside the union iff inside p (skip points on part boundaries)
  const Eigen::AlignedBox2d box = BoundingBox(p);
  std::uniform_real_distribution<double> ux(box.min().x() - 1, box.max().x() + 1);
  std::uniform_real_distribution<double> uy(box.min().y() - 1, box.max().y() + 1);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vector2d q(ux(rng), uy(rng));
    int inside_parts = 0;
    bool near_boundary = false;
    for (const Polygon& part : parts) {
      const double d = SignedDistance(part, q);
      near_boundary = near_boundary || std::abs(d) < 1e-9;
      inside_parts += d < 0;
    }
    if (near_boundary) continue;
    ++checked;
    EXPECT_LE(inside_parts, 1) << "parts overlap at " << q.transpose();
    EXPECT_EQ(inside_parts == 1, PointInPolygon(p, q)) << "at " << q.transpose();
  }
  EXPECT_GT(checked, 1900);
}

TEST(ConvexDecompositionTest, DockKeepsTheBayOpen) {
  std::mt19937 rng(1);
  for (const Polygon& dock : {Dock(), Reversed(Dock())}) {
    ExpectValidDecomposition(dock, rng);
    const std::vector<Polygon> parts = ConvexDecomposition(dock);
    EXPECT_EQ(parts.size(), 3u);  // two arms and the base, or equivalent
    for (const Polygon& part : parts) {
      EXPECT_FALSE(PointInPolygon(part, {15, 15}));
      EXPECT_GT(SignedDistance(part, {15, 15}), 5 - kTol);  // bay center is 5 from the walls
    }
  }
}

TEST(ConvexDecompositionTest, ConvexInputReturnsItselfCounterClockwise) {
  const Polygon square = Rectangle(0, 0, 1, 1);
  std::vector<Polygon> parts = ConvexDecomposition(square);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0], square);
  parts = ConvexDecomposition(Reversed(square));
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0], square);
  // a straight vertex stays
  const Polygon with_straight = {{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_EQ(ConvexDecomposition(with_straight).at(0), with_straight);
}

TEST(ConvexDecompositionTest, StarsCombsAndStraightVertices) {
  std::mt19937 rng(2);
  ExpectValidDecomposition(Star({1, -2}, 7, 5, 2), rng);
  ExpectValidDecomposition(Reversed(Star({0, 0}, 5, 3, 0.5)), rng);
  ExpectValidDecomposition(Comb(6), rng);
  // L shape with straight vertices along its edges
  ExpectValidDecomposition(
      {{0, 0}, {2, 0}, {4, 0}, {4, 1}, {2, 1}, {1, 1}, {1, 3}, {1, 4}, {0, 4}, {0, 2}}, rng);
  // random star-shaped polygons (simple by construction)
  std::uniform_real_distribution<double> ur(1, 10);
  for (int trial = 0; trial < 20; ++trial) {
    Polygon p;
    const int n = 5 + trial;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      p.push_back(ur(rng) * Vector2d(std::cos(a), std::sin(a)));
    }
    ASSERT_EQ(ValidatePolygon(p), "");
    ExpectValidDecomposition(p, rng);
  }
}

TEST(ConvexDecompositionTest, ThrowsOnInvalidPolygon) {
  try {
    ConvexDecomposition({{0, 0}, {1, 1}, {1, 0}, {0, 1}});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("edges 0 and 2 intersect"), std::string::npos);
  }
}

TEST(PolygonsIntersectTest, Cases) {
  const Polygon dock = Dock();
  EXPECT_TRUE(PolygonsIntersect(Rectangle(0, 0, 2, 2), Rectangle(1, 1, 3, 3)));
  EXPECT_FALSE(PolygonsIntersect(Rectangle(0, 0, 2, 2), Rectangle(3, 0, 4, 2)));
  EXPECT_TRUE(PolygonsIntersect(Rectangle(0, 0, 2, 2), Rectangle(2, 0, 4, 2)));    // touching
  EXPECT_TRUE(PolygonsIntersect(Rectangle(0, 0, 10, 10), Rectangle(4, 4, 5, 5)));  // contained
  EXPECT_TRUE(PolygonsIntersect(Rectangle(4, 4, 5, 5), Rectangle(0, 0, 10, 10)));
  // a truck body parked in the bay, and one clipping the left arm
  EXPECT_FALSE(PolygonsIntersect(dock, Rectangle(11, 6, 19, 25)));
  EXPECT_TRUE(PolygonsIntersect(dock, Rectangle(9, 6, 19, 25)));
  // a rotated bar across both arms: no vertex of either polygon inside the other
  const Vector2d c(15, 12);
  const Vector2d ax(std::cos(0.1), std::sin(0.1)), ay(-ax.y(), ax.x());
  const Polygon rotated = {c - 22 * ax - 0.5 * ay, c + 22 * ax - 0.5 * ay, c + 22 * ax + 0.5 * ay,
                           c - 22 * ax + 0.5 * ay};
  EXPECT_TRUE(PolygonsIntersect(dock, rotated));
  for (const Vector2d& v : rotated) EXPECT_FALSE(PointInPolygon(dock, v));
  for (const Vector2d& v : dock) EXPECT_FALSE(PointInPolygon(rotated, v));
  EXPECT_FALSE(PolygonsIntersect(dock, Rectangle(-3, 21, 33, 22)));  // above the dock
}

TEST(PenetrationDepthTest, ConvexPairs) {
  EXPECT_NEAR(PenetrationDepth(Rectangle(0, 0, 1, 1), Rectangle(0.75, 0.2, 1.75, 1.2)), 0.25, kTol);
  EXPECT_NEAR(PenetrationDepth(Rectangle(0, 0, 1, 1), Rectangle(-5, -5, 5, 5)), 5, kTol);
  EXPECT_EQ(PenetrationDepth(Rectangle(0, 0, 1, 1), Rectangle(2, 0, 3, 1)), 0);
  EXPECT_EQ(PenetrationDepth(Rectangle(0, 0, 1, 1), Rectangle(1, 0, 3, 1)), 0);  // touching
  // a triangle pushed into a square's corner by 0.1 in x and in y
  const Polygon triangle = {{1.9, 1.9}, {4, 1.9}, {1.9, 4}};
  EXPECT_NEAR(PenetrationDepth(Rectangle(0, 0, 2, 2), Reversed(triangle)), 0.1, kTol);
}

TEST(PolygonQueriesTest, DoNotAllocate) {
  const Polygon dock = Dock();
  const Polygon box = Rectangle(9, 6, 19, 25);
  const Polygon square = Rectangle(0, 0, 10, 10);
  Vector2d c, g;
  double sink = 0;
  const long before = testing::AllocationCount();
  for (int k = 0; k < 100; ++k) {
    const Vector2d q(0.37 * k - 3, 0.21 * k - 2);
    sink += SignedDistance(dock, q, &c);
    sink += SignedDistanceWithGradient(dock, q, &c, &g);
    sink += PointInPolygon(dock, q);
    sink += PolygonsIntersect(dock, box);
    sink += PenetrationDepth(box, square);
    sink += SignedArea(dock) + IsConvex(dock);
  }
  EXPECT_EQ(testing::AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
  // the counter itself works
  const long counted = testing::AllocationCount();
  const Polygon copy = dock;
  EXPECT_EQ(testing::AllocationCount() - counted, 1);
}

}  // namespace
}  // namespace pathwarp
