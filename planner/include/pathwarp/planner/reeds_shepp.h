// Exact shortest paths of the Reeds-Shepp car (Reeds & Shepp 1990): a vehicle
// that drives forward or backward along straight lines and circle arcs of a
// minimum turning radius, with cusps allowed. The shortest path between two
// poses is one of the paper's words of at most five segments, in the
// families CSC, CCC, CCCC, CCSC and CCSCC (C an arc, S a straight line, a
// cusp wherever the direction flips), together with their images under the
// time-flip, reflection and backwards symmetries. Obstacles are ignored: the
// length is the obstacle-free lower bound used as a search heuristic and the
// path is the analytic expansion of a Hybrid A* search toward its goal.
//
// Every function here is pure, allocates nothing and is safe to call from
// several threads.
#ifndef PATHWARP_PLANNER_REEDS_SHEPP_H_
#define PATHWARP_PLANNER_REEDS_SHEPP_H_

#include <array>

namespace pathwarp {

// A planar pose: position (world units) and heading (radians, counter-
// clockwise from the world x axis; any value, not necessarily wrapped).
struct Pose2 {
  double x = 0, y = 0, heading = 0;
};

// kLeft turns counter-clockwise (the heading increases while driving
// forward: positive steering), kRight clockwise.
enum class RsSegmentType { kLeft, kStraight, kRight };

struct RsSegment {
  RsSegmentType type = RsSegmentType::kStraight;
  // Signed arc length, world units: > 0 driving forward, < 0 backward. For an
  // arc the heading changes by length / radius (kLeft) or -length / radius
  // (kRight).
  double length = 0;
};

// The first num_segments entries of `segments`, in driving order; a sign
// change of the length between consecutive segments is a cusp.
struct ReedsSheppPath {
  std::array<RsSegment, 5> segments{};
  int num_segments = 0;
  // Sum of |segment lengths|, world units.
  double length() const;
};

// The number of words ReedsSheppCandidates() tries (CSC 8, CCC 8, CCCC 8,
// CCSC 16, CCSCC 4), so the most it can write.
inline constexpr int kMaxReedsSheppCandidates = 44;

// Shortest Reeds-Shepp path from `from` to `to` for a vehicle of minimum
// turning radius `radius` (world units, positive and finite). Zero-length
// segments are dropped, so a path has 0 (from == to) to 5 segments. Driving
// it with ReedsSheppInterpolate() from `from` ends at `to` (heading modulo
// 2 pi). Throws std::invalid_argument when `radius` is not positive and
// finite or a pose has a non-finite field.
ReedsSheppPath ShortestReedsSheppPath(const Pose2& from, const Pose2& to, double radius);

// ShortestReedsSheppPath(from, to, radius).length(), world units. A metric:
// symmetric in from/to, invariant under rigid motions and mirroring of both
// poses, at least the Euclidean distance and at least radius times the
// heading change (wrapped to [0, pi]).
double ReedsSheppDistance(const Pose2& from, const Pose2& to, double radius);

// Every candidate word that reaches `to` (the shortest is among them), into
// `candidates`; returns how many were written (<= kMaxReedsSheppCandidates).
// Each drives from `from` to `to`, most are not shortest; they are exposed
// for tests and for searches that want an alternative to the shortest word
// (e.g. one that avoids an obstacle). Same preconditions as
// ShortestReedsSheppPath().
int ReedsSheppCandidates(const Pose2& from, const Pose2& to, double radius,
                         std::array<ReedsSheppPath, kMaxReedsSheppCandidates>* candidates);

// The pose reached after driving arc length s along `path` from `from`
// (exact circle and straight-line geometry, no integration error). s is
// clamped to [0, path.length()]; the heading is from.heading plus the signed
// turning so far (continuous, not wrapped). `radius` must be the one the path
// was made for.
Pose2 ReedsSheppInterpolate(const Pose2& from, const ReedsSheppPath& path, double radius, double s);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_REEDS_SHEPP_H_
