// Exact 2-D geometry of simple polygons: area, validity, point location,
// signed distance, convex decomposition and intersection tests. Used by the
// contour map (obstacle cost, paper section 4), by exact body-vs-obstacle
// checks, and by the MuJoCo model generator (convex static bodies).
//
// Conventions: a Polygon (scenario.h) is a closed ring of vertices, the last
// vertex joined back to the first (do not repeat the first vertex), in either
// orientation, in scenario length units. Unless a function says otherwise the
// polygon must be valid in the sense of ValidatePolygon; on other input the
// functions do not crash, but their results are unspecified. None of the
// queries below (everything except ValidatePolygon and ConvexDecomposition)
// allocates memory, so they may run in inner loops.
#ifndef PATHWARP_PLANNER_POLYGON_H_
#define PATHWARP_PLANNER_POLYGON_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"

namespace pathwarp {

// Shoelace area: positive for counter-clockwise, negative for clockwise
// vertex order, in squared length units. 0 for fewer than 3 vertices.
double SignedArea(const Polygon& p);

// Returns "" when p is a simple, non-degenerate polygon, otherwise the first
// problem found, checked in this order:
//   "fewer than 3 vertices (got 2)"
//   "non-finite coordinate at vertex 1"
//   "repeated vertex 3 (same as vertex 0)"  (also a closing copy of vertex 0)
//   "zero area"                 (all vertices on one line: |cross| <= 1e-12 r^2)
//   "edges 3 and 4 overlap"     (adjacent edges fold back on each other)
//   "edges 0 and 2 intersect"   (non-adjacent edges touch or cross, e.g. a bow-tie)
//   "zero area"                 (a sliver: |area| <= 5e-13 r^2)
// where r is the largest distance from vertex 0 to another vertex.
// Edge i joins vertex i to vertex (i + 1) % n. Collinear consecutive vertices
// are allowed. Intersection tests use exact floating-point orientation signs.
std::string ValidatePolygon(const Polygon& p);

// True if p is convex: all turns have the same sign or are straight
// (collinear vertices allowed), either orientation. Assumes p is simple.
bool IsConvex(const Polygon& p);

// p with its vertex order reversed when it is clockwise (SignedArea < 0);
// otherwise an unchanged copy. Allocates.
Polygon CounterClockwise(const Polygon& p);

// Axis-aligned bounding box of the vertices (empty box for an empty polygon).
Eigen::AlignedBox2d BoundingBox(const Polygon& p);

// True if q is strictly inside p (even-odd rule, which for a simple polygon
// is the same as inside). Points exactly on the boundary may return either
// value; use SignedDistance when the boundary matters.
bool PointInPolygon(const Polygon& p, const Eigen::Vector2d& q);

// Exact Euclidean distance from q to the boundary of p, negative when q is
// inside p, 0 on the boundary. `closest`, when not null, receives the nearest
// boundary point (the first one found when several are equally near). For
// fewer than 3 vertices: the unsigned distance to the vertices/segment; an
// empty polygon gives +infinity and leaves `closest` untouched.
double SignedDistance(const Polygon& p, const Eigen::Vector2d& q,
                      Eigen::Vector2d* closest = nullptr);

// As SignedDistance, and `gradient`, when not null, receives the gradient of
// the signed distance with respect to q: a unit vector pointing away from p
// (from the nearest boundary point to q outside, from q to it inside). On the
// boundary itself: the outward normal of the edge, or at a vertex the
// normalized sum of the two edge normals. (The signed distance is not
// differentiable on p's medial axis; there one of the one-sided gradients is
// returned.) Requires at least 3 vertices for the gradient on the boundary.
double SignedDistanceWithGradient(const Polygon& p, const Eigen::Vector2d& q,
                                  Eigen::Vector2d* closest, Eigen::Vector2d* gradient);

// Splits a simple polygon (either orientation, possibly non-convex) into
// convex, counter-clockwise polygons with disjoint interiors whose union is p
// (ear-clipping triangulation, then Hertel-Mehlhorn removal of every diagonal
// whose removal keeps both sides convex). A convex input returns
// {CounterClockwise(p)}. Otherwise straight (collinear) vertices are dropped
// first, and the result has at most 2r + 1 parts for r reflex vertices, each
// part using vertices of p only. Throws std::invalid_argument with the
// ValidatePolygon message when p is not valid. Allocates.
std::vector<Polygon> ConvexDecomposition(const Polygon& p);

// True if the closed polygons a and b share a point: interiors overlap, the
// boundaries cross or touch, or one contains the other. Either may be
// non-convex. O(|a| |b|) after a bounding-box test; no allocation.
bool PolygonsIntersect(const Polygon& a, const Polygon& b);

// Penetration depth of two convex polygons (either orientation): the length
// of the shortest translation that separates them, by the separating-axis
// theorem over the edge normals of both. 0 when they do not overlap (or only
// touch). For a non-convex obstacle, the maximum over its
// ConvexDecomposition is a lower bound on the depth into the whole obstacle.
double PenetrationDepth(const Polygon& convex_a, const Polygon& convex_b);

// Signed distance between two convex polygons: the Euclidean distance
// between them when they are disjoint (attained between a vertex of one and
// an edge of the other), minus the PenetrationDepth when they overlap, 0 when
// they touch. No allocation.
double ConvexSeparation(const Polygon& convex_a, const Polygon& convex_b);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_POLYGON_H_
