// Reeds-Shepp shortest paths: every word reaches its goal, the distance has
// the symmetries and bounds of a metric, closed-form cases, no allocation.
// The comparison with OMPL's implementation is tests/ompl/reeds_shepp_ompl_test.cc.
#include "pathwarp/planner/reeds_shepp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "pathwarp/planner/math_util.h"
#include "planner/allocation_counter.h"  // counts allocations in this program

namespace pathwarp {
namespace {

// a random pose pair within `extent` radii of each other, for radius `radius`
struct Case {
  Pose2 from, to;
  double radius;
};

Case RandomCase(std::mt19937_64& rng, double extent) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> log_radius(std::log(0.01), std::log(100.0));
  Case c;
  c.radius = std::exp(log_radius(rng));
  c.from = {c.radius * extent * unit(rng), c.radius * extent * unit(rng), 4.0 * kPi * unit(rng)};
  c.to = {c.radius * extent * unit(rng), c.radius * extent * unit(rng), 4.0 * kPi * unit(rng)};
  return c;
}

// how far `p` is from `q` (position and heading modulo 2 pi), relative to the
// problem's scale
double PoseError(const Pose2& p, const Pose2& q, double scale) {
  return std::max({std::abs(p.x - q.x) / scale, std::abs(p.y - q.y) / scale,
                   std::abs(WrapAngle(p.heading - q.heading))});
}

double Scale(const Case& c) {
  return std::max(
      {c.radius, std::abs(c.from.x), std::abs(c.from.y), std::abs(c.to.x), std::abs(c.to.y)});
}

// WrapAngle's shortcut for angles already in [-pi, pi] returns what
// std::remainder returns, bit for bit, at the edges and beyond them.
TEST(WrapAngle, EqualsTheRemainderBitForBit) {
  std::vector<double> angles = {0.0,      -0.0,   kPi,   -kPi,   kTwoPi,   -kTwoPi,   3 * kPi,
                                -3 * kPi, 1e-300, 1e300, -1e300, INFINITY, -INFINITY, NAN};
  for (double edge : {kPi, -kPi, kTwoPi, -kTwoPi}) {
    angles.push_back(std::nextafter(edge, 0.0));
    angles.push_back(std::nextafter(edge, 2 * edge));
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> wide(-20, 20);
  for (int i = 0; i < 10000; ++i) angles.push_back(wide(rng));
  for (double a : angles) {
    const double want = std::remainder(a, kTwoPi), got = WrapAngle(a);
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(got)) << a;
    } else {
      EXPECT_EQ(std::signbit(got), std::signbit(want)) << a;
      EXPECT_EQ(got, want) << a;
    }
  }
}

TEST(ReedsShepp, ShortestPathReachesTheGoal) {
  std::mt19937_64 rng(10);
  for (int k = 0; k < 5000; ++k) {
    const Case c = RandomCase(rng, k % 2 ? 10.0 : 2.0);
    const ReedsSheppPath path = ShortestReedsSheppPath(c.from, c.to, c.radius);
    ASSERT_GE(path.num_segments, 1);
    ASSERT_LE(path.num_segments, 5);
    const Pose2 end = ReedsSheppInterpolate(c.from, path, c.radius, path.length());
    ASSERT_LT(PoseError(end, c.to, Scale(c)), 1e-9) << "case " << k;
    ASSERT_DOUBLE_EQ(path.length(), ReedsSheppDistance(c.from, c.to, c.radius));
  }
}

TEST(ReedsShepp, EveryCandidateReachesTheGoalAndTheShortestIsTheLeast) {
  std::mt19937_64 rng(11);
  std::array<ReedsSheppPath, kMaxReedsSheppCandidates> candidates;
  for (int k = 0; k < 2000; ++k) {
    const Case c = RandomCase(rng, k % 2 ? 6.0 : 1.5);
    const int n = ReedsSheppCandidates(c.from, c.to, c.radius, &candidates);
    ASSERT_GE(n, 1);
    const double shortest = ReedsSheppDistance(c.from, c.to, c.radius);
    double least = 1e300;
    for (int i = 0; i < n; ++i) {
      const ReedsSheppPath& path = candidates[i];
      const Pose2 end = ReedsSheppInterpolate(c.from, path, c.radius, path.length());
      ASSERT_LT(PoseError(end, c.to, Scale(c)), 1e-9) << "case " << k << " candidate " << i;
      least = std::min(least, path.length());
    }
    ASSERT_DOUBLE_EQ(least, shortest);
  }
}

TEST(ReedsShepp, InterpolationIsContinuousWithUnitSpeed) {
  // consecutive samples are at most ds apart (arc length >= chord), the
  // heading changes by at most ds / radius, and s = 0 is the start
  std::mt19937_64 rng(12);
  for (int k = 0; k < 200; ++k) {
    const Case c = RandomCase(rng, 3.0);
    const ReedsSheppPath path = ShortestReedsSheppPath(c.from, c.to, c.radius);
    const Pose2 start = ReedsSheppInterpolate(c.from, path, c.radius, 0.0);
    EXPECT_EQ(start.x, c.from.x);
    EXPECT_EQ(start.y, c.from.y);
    EXPECT_EQ(start.heading, c.from.heading);
    const int steps = 400;
    const double ds = path.length() / steps;
    Pose2 prev = start;
    for (int i = 1; i <= steps; ++i) {
      const Pose2 p = ReedsSheppInterpolate(c.from, path, c.radius, i * ds);
      ASSERT_LE(std::hypot(p.x - prev.x, p.y - prev.y), ds * (1 + 1e-9) + 1e-12);
      ASSERT_LE(std::abs(p.heading - prev.heading), ds / c.radius * (1 + 1e-9) + 1e-12);
      prev = p;
    }
    // beyond the end: clamped
    const Pose2 past = ReedsSheppInterpolate(c.from, path, c.radius, 2 * path.length() + 1);
    EXPECT_LT(PoseError(past, c.to, Scale(c)), 1e-9);
  }
}

TEST(ReedsShepp, DistanceIsSymmetricAndMirrorInvariant) {
  std::mt19937_64 rng(13);
  for (int k = 0; k < 2000; ++k) {
    const Case c = RandomCase(rng, 4.0);
    const double d = ReedsSheppDistance(c.from, c.to, c.radius);
    const double tol = 1e-9 * Scale(c);
    // reversing the path
    EXPECT_NEAR(ReedsSheppDistance(c.to, c.from, c.radius), d, tol);
    // mirroring both poses in the x axis and in the y axis
    const Pose2 mx_from{c.from.x, -c.from.y, -c.from.heading};
    const Pose2 mx_to{c.to.x, -c.to.y, -c.to.heading};
    EXPECT_NEAR(ReedsSheppDistance(mx_from, mx_to, c.radius), d, tol);
    const Pose2 my_from{-c.from.x, c.from.y, kPi - c.from.heading};
    const Pose2 my_to{-c.to.x, c.to.y, kPi - c.to.heading};
    EXPECT_NEAR(ReedsSheppDistance(my_from, my_to, c.radius), d, tol);
    // time flip: the goal mirrored through the start's lateral axis (driving
    // the same word backward), in the start's frame
    const double ch = std::cos(c.from.heading), sh = std::sin(c.from.heading);
    const double gx = ch * (c.to.x - c.from.x) + sh * (c.to.y - c.from.y);
    const double gy = -sh * (c.to.x - c.from.x) + ch * (c.to.y - c.from.y);
    const Pose2 flipped{-gx, gy, -(c.to.heading - c.from.heading)};
    EXPECT_NEAR(ReedsSheppDistance(Pose2{}, flipped, c.radius), d, tol);
    // a rigid motion of both poses
    const double a = 0.7, tx = 3.0 * c.radius, ty = -2.0 * c.radius;
    auto move = [&](const Pose2& p) {
      return Pose2{std::cos(a) * p.x - std::sin(a) * p.y + tx,
                   std::sin(a) * p.x + std::cos(a) * p.y + ty, p.heading + a};
    };
    EXPECT_NEAR(ReedsSheppDistance(move(c.from), move(c.to), c.radius), d, 1e-8 * Scale(c));
    // a heading that differs by whole turns
    EXPECT_NEAR(ReedsSheppDistance(c.from, {c.to.x, c.to.y, c.to.heading + 4 * kPi}, c.radius), d,
                tol);
  }
}

TEST(ReedsShepp, DistanceHasTheBoundsOfAMetric) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const Case c = RandomCase(rng, 4.0);
    const double d = ReedsSheppDistance(c.from, c.to, c.radius);
    const double tol = 1e-9 * Scale(c);
    EXPECT_GE(d + tol, std::hypot(c.to.x - c.from.x, c.to.y - c.from.y));
    EXPECT_GE(d + tol, c.radius * std::abs(WrapAngle(c.to.heading - c.from.heading)));
    // turning on the spot costs at most pi radii (a C|C|C word), so turning to
    // face the goal, driving straight and turning again is an upper bound
    EXPECT_LE(d, std::hypot(c.to.x - c.from.x, c.to.y - c.from.y) + 2 * kPi * c.radius + tol);
    // the triangle inequality through a random third pose
    const Pose2 via{c.from.x + 3 * c.radius * unit(rng), c.from.y + 3 * c.radius * unit(rng),
                    kPi * unit(rng)};
    EXPECT_LE(d, ReedsSheppDistance(c.from, via, c.radius) +
                     ReedsSheppDistance(via, c.to, c.radius) + tol);
  }
}

TEST(ReedsShepp, ClosedFormCases) {
  for (const double r : {0.5, 1.0, 7.0}) {
    SCOPED_TRACE(r);
    const Pose2 from{1.0, 2.0, 0.3};
    const double c = std::cos(from.heading), s = std::sin(from.heading);
    // straight ahead and straight back: one straight segment
    for (const double d : {0.01, 2.5, 40.0, -3.0}) {
      const Pose2 to{from.x + d * c, from.y + d * s, from.heading};
      const ReedsSheppPath path = ShortestReedsSheppPath(from, to, r);
      ASSERT_EQ(path.num_segments, 1);
      EXPECT_EQ(path.segments[0].type, RsSegmentType::kStraight);
      EXPECT_NEAR(path.segments[0].length, d, 1e-12 * std::max(1.0, std::abs(d)));
      EXPECT_NEAR(ReedsSheppDistance(from, to, r), std::abs(d), 1e-12 * std::max(1.0, d));
    }
    // a quarter circle forward left, forward right, backward left: pi r / 2
    struct Turn {
      double forward, left;  // +-1
      RsSegmentType type;
    };
    for (const Turn t : {Turn{1, 1, RsSegmentType::kLeft}, Turn{1, -1, RsSegmentType::kRight},
                         Turn{-1, 1, RsSegmentType::kLeft}, Turn{-1, -1, RsSegmentType::kRight}}) {
      // in the start frame: forward r, sideways r, heading +-pi/2
      const double lx = t.forward * r, ly = t.left * r;
      const Pose2 to{from.x + c * lx - s * ly, from.y + s * lx + c * ly,
                     from.heading + t.forward * t.left * kPi / 2};
      const ReedsSheppPath path = ShortestReedsSheppPath(from, to, r);
      ASSERT_EQ(path.num_segments, 1);
      EXPECT_EQ(path.segments[0].type, t.type);
      EXPECT_NEAR(path.segments[0].length, t.forward * kPi * r / 2, 1e-12 * r);
    }
    // a half circle: pi r
    const Pose2 half{from.x - 2 * r * s, from.y + 2 * r * c, from.heading + kPi};
    EXPECT_NEAR(ReedsSheppDistance(from, half, r), kPi * r, 1e-12 * r);
    // the same pose: 0, no segments
    const ReedsSheppPath none = ShortestReedsSheppPath(from, from, r);
    EXPECT_EQ(none.num_segments, 0);
    EXPECT_EQ(none.length(), 0.0);
  }
}

TEST(ReedsShepp, PathTypesAndCuspsAreConsistent) {
  // segments alternate turning where a word has no straight between arcs, and
  // a straight never neighbours another straight
  std::mt19937_64 rng(15);
  for (int k = 0; k < 1000; ++k) {
    const Case c = RandomCase(rng, 3.0);
    const ReedsSheppPath path = ShortestReedsSheppPath(c.from, c.to, c.radius);
    for (int i = 0; i + 1 < path.num_segments; ++i) {
      EXPECT_FALSE(path.segments[i].type == RsSegmentType::kStraight &&
                   path.segments[i + 1].type == RsSegmentType::kStraight);
      EXPECT_NE(path.segments[i].length, 0.0);
    }
    // at most two cusps in a shortest path (Reeds & Shepp 1990)
    // (segments of round-off length do not count)
    int cusps = 0;
    double direction = 0;
    for (int i = 0; i < path.num_segments; ++i) {
      const double l = path.segments[i].length;
      if (std::abs(l) < 1e-9 * c.radius) continue;
      cusps += direction * l < 0;
      direction = l;
    }
    EXPECT_LE(cusps, 2);
  }
}

TEST(ReedsShepp, AllocatesNothing) {
  std::mt19937_64 rng(16);
  std::array<Case, 100> cases;
  for (Case& c : cases) c = RandomCase(rng, 3.0);
  std::array<ReedsSheppPath, kMaxReedsSheppCandidates> candidates;
  const long before = testing::AllocationCount();
  double sum = 0;
  for (const Case& c : cases) {
    const ReedsSheppPath path = ShortestReedsSheppPath(c.from, c.to, c.radius);
    sum += ReedsSheppDistance(c.from, c.to, c.radius);
    sum += ReedsSheppInterpolate(c.from, path, c.radius, 0.5 * path.length()).x;
    sum += ReedsSheppCandidates(c.from, c.to, c.radius, &candidates);
  }
  EXPECT_EQ(testing::AllocationCount(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(ReedsShepp, RejectsBadArguments) {
  const Pose2 a, b{1, 2, 3};
  EXPECT_THROW(ReedsSheppDistance(a, b, 0.0), std::invalid_argument);
  EXPECT_THROW(ReedsSheppDistance(a, b, -1.0), std::invalid_argument);
  EXPECT_THROW(ReedsSheppDistance(a, b, std::nan("")), std::invalid_argument);
  EXPECT_THROW(ReedsSheppDistance(a, b, INFINITY), std::invalid_argument);
  EXPECT_THROW(ShortestReedsSheppPath(a, {std::nan(""), 0, 0}, 1.0), std::invalid_argument);
  EXPECT_THROW(ShortestReedsSheppPath({0, 0, INFINITY}, b, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace pathwarp
