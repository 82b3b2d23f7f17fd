#include "pathwarp/planner/polygon.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace pathwarp {
namespace {

using Eigen::Vector2d;

// z component of (b - a) x (c - a): > 0 for a left (counter-clockwise) turn
double Cross(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

int Sign(double x) { return (x > 0) - (x < 0); }

// c is collinear with segment ab: is it within the segment's box?
bool WithinBox(const Vector2d& a, const Vector2d& b, const Vector2d& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
}

// closed segments p1p2 and q1q2 share a point
bool SegmentsIntersect(const Vector2d& p1, const Vector2d& p2, const Vector2d& q1,
                       const Vector2d& q2) {
  const int d1 = Sign(Cross(q1, q2, p1));
  const int d2 = Sign(Cross(q1, q2, p2));
  const int d3 = Sign(Cross(p1, p2, q1));
  const int d4 = Sign(Cross(p1, p2, q2));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && WithinBox(q1, q2, p1)) return true;
  if (d2 == 0 && WithinBox(q1, q2, p2)) return true;
  if (d3 == 0 && WithinBox(p1, p2, q1)) return true;
  if (d4 == 0 && WithinBox(p1, p2, q2)) return true;
  return false;
}

// q in the closed triangle abc (abc counter-clockwise)
bool InClosedTriangle(const Vector2d& a, const Vector2d& b, const Vector2d& c, const Vector2d& q) {
  return Cross(a, b, q) >= 0 && Cross(b, c, q) >= 0 && Cross(c, a, q) >= 0;
}

// outward unit normal of edge a -> b for a polygon of orientation `ccw`
Vector2d EdgeNormal(const Vector2d& a, const Vector2d& b, bool ccw) {
  const Vector2d e = b - a;
  const double len = e.norm();
  if (len == 0) return Vector2d::Zero();
  const Vector2d n(e.y() / len, -e.x() / len);
  return ccw ? n : Vector2d(-n);
}

// position of directed edge u -> v in the ring `piece`, or -1
int FindEdge(const std::vector<int>& piece, int u, int v) {
  const int s = static_cast<int>(piece.size());
  for (int k = 0; k < s; ++k) {
    if (piece[k] == u && piece[(k + 1) % s] == v) return k;
  }
  return -1;
}

// ear clipping of a counter-clockwise simple polygon without repeated
// vertices; returns counter-clockwise index triangles
std::vector<std::array<int, 3>> Triangulate(const Polygon& v) {
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> ring(v.size());
  for (int i = 0; i < static_cast<int>(v.size()); ++i) ring[i] = i;

  while (ring.size() > 3) {
    const int s = static_cast<int>(ring.size());
    int ear = -1;
    for (int k = 0; k < s && ear < 0; ++k) {
      const int i0 = ring[(k + s - 1) % s], i1 = ring[k], i2 = ring[(k + 1) % s];
      if (Cross(v[i0], v[i1], v[i2]) <= 0) continue;
      // an ear: no other remaining vertex in the closed triangle
      bool empty = true;
      for (int j : ring) {
        if (j == i0 || j == i1 || j == i2) continue;
        if (InClosedTriangle(v[i0], v[i1], v[i2], v[j])) {
          empty = false;
          break;
        }
      }
      if (empty) ear = k;
    }
    if (ear >= 0) {
      triangles.push_back({ring[(ear + s - 1) % s], ring[ear], ring[(ear + 1) % s]});
      ring.erase(ring.begin() + ear);
      continue;
    }
    // no strict ear (rounding, or a straight vertex left over): drop a
    // straight vertex without a triangle, else clip the sharpest convex turn
    int best = 0;
    double best_cross = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < s; ++k) {
      const double c = Cross(v[ring[(k + s - 1) % s]], v[ring[k]], v[ring[(k + 1) % s]]);
      if (c == 0) {
        best = k;
        best_cross = 0;
        break;
      }
      if (c > best_cross) {
        best = k;
        best_cross = c;
      }
    }
    if (best_cross != 0) {
      triangles.push_back({ring[(best + s - 1) % s], ring[best], ring[(best + 1) % s]});
    }
    ring.erase(ring.begin() + best);
  }
  if (ring.size() == 3 && Cross(v[ring[0]], v[ring[1]], v[ring[2]]) > 0) {
    triangles.push_back({ring[0], ring[1], ring[2]});
  }
  return triangles;
}

}  // namespace

double SignedArea(const Polygon& p) {
  const int n = static_cast<int>(p.size());
  if (n < 3) return 0;
  // shoelace, relative to p[0] for accuracy far from the origin
  double twice = 0;
  for (int i = 1; i + 1 < n; ++i) twice += Cross(p[0], p[i], p[i + 1]);
  return 0.5 * twice;
}

std::string ValidatePolygon(const Polygon& p) {
  const int n = static_cast<int>(p.size());
  if (n < 3) return "fewer than 3 vertices (got " + std::to_string(n) + ")";
  for (int i = 0; i < n; ++i) {
    if (!p[i].allFinite()) return "non-finite coordinate at vertex " + std::to_string(i);
  }
  for (int i = 1; i < n; ++i) {
    for (int j = 0; j < i; ++j) {
      if (p[i] == p[j]) {
        return "repeated vertex " + std::to_string(i) + " (same as vertex " + std::to_string(j) +
               ")";
      }
    }
  }
  // all vertices on one line (a bow-tie also has zero signed area, but is
  // reported as self-intersecting below)
  int far = 0;
  for (int i = 1; i < n; ++i) {
    if ((p[i] - p[0]).squaredNorm() > (p[far] - p[0]).squaredNorm()) far = i;
  }
  const double tolerance = 1e-12 * (p[far] - p[0]).squaredNorm();
  bool collinear = true;
  for (int i = 0; i < n && collinear; ++i) {
    collinear = std::abs(Cross(p[0], p[far], p[i])) <= tolerance;
  }
  if (collinear) return "zero area";
  // adjacent edges i and i + 1 share vertex i + 1; they overlap when they fold back
  for (int i = 0; i < n; ++i) {
    const Vector2d& a = p[i];
    const Vector2d& b = p[(i + 1) % n];
    const Vector2d& c = p[(i + 2) % n];
    if (Cross(a, b, c) == 0 && (b - a).dot(c - b) < 0) {
      const int j = (i + 1) % n;
      return "edges " + std::to_string(std::min(i, j)) + " and " + std::to_string(std::max(i, j)) +
             " overlap";
    }
  }
  // non-adjacent edges must not share any point
  for (int i = 0; i < n; ++i) {
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through vertex 0
      if (SegmentsIntersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) {
        return "edges " + std::to_string(i) + " and " + std::to_string(j) + " intersect";
      }
    }
  }
  // a simple polygon has non-zero area, up to rounding for slivers
  if (std::abs(SignedArea(p)) <= 0.5 * tolerance) return "zero area";
  return "";
}

bool IsConvex(const Polygon& p) {
  const int n = static_cast<int>(p.size());
  if (n < 3) return false;
  bool left = false, right = false;
  for (int i = 0; i < n; ++i) {
    const double c = Cross(p[i], p[(i + 1) % n], p[(i + 2) % n]);
    left = left || c > 0;
    right = right || c < 0;
  }
  return !(left && right) && (left || right);
}

Polygon CounterClockwise(const Polygon& p) {
  Polygon q = p;
  if (SignedArea(p) < 0) std::reverse(q.begin(), q.end());
  return q;
}

Eigen::AlignedBox2d BoundingBox(const Polygon& p) {
  Eigen::AlignedBox2d box;  // empty
  for (const Vector2d& v : p) box.extend(v);
  return box;
}

bool PointInPolygon(const Polygon& p, const Vector2d& q) {
  const int n = static_cast<int>(p.size());
  if (n < 3) return false;
  // crossing number of a ray toward +x, half-open in y
  bool inside = false;
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const Vector2d& a = p[j];
    const Vector2d& b = p[i];
    if ((a.y() > q.y()) != (b.y() > q.y())) {
      const double x = a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (q.x() < x) inside = !inside;
    }
  }
  return inside;
}

double SignedDistance(const Polygon& p, const Vector2d& q, Vector2d* closest) {
  return SignedDistanceWithGradient(p, q, closest, nullptr);
}

double SignedDistanceWithGradient(const Polygon& p, const Vector2d& q, Vector2d* closest,
                                  Vector2d* gradient) {
  const int n = static_cast<int>(p.size());
  if (n == 0) {
    if (gradient != nullptr) gradient->setZero();
    return std::numeric_limits<double>::infinity();
  }
  // nearest point over all edges (edge i: p[i] -> p[i + 1])
  double best_d2 = std::numeric_limits<double>::infinity();
  Vector2d best_c = p[0];
  int best_edge = 0;
  double best_t = 0;
  for (int i = 0; i < n; ++i) {
    const Vector2d& a = p[i];
    const Vector2d& b = p[(i + 1) % n];
    const Vector2d e = b - a;
    const double len2 = e.squaredNorm();
    const double t = len2 > 0 ? std::clamp((q - a).dot(e) / len2, 0.0, 1.0) : 0.0;
    const Vector2d c = a + t * e;
    const double d2 = (q - c).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_c = c;
      best_edge = i;
      best_t = t;
    }
  }
  const bool inside = n >= 3 && PointInPolygon(p, q);
  const double d = std::sqrt(best_d2);
  if (closest != nullptr) *closest = best_c;
  if (gradient != nullptr) {
    const double scale = 1.0 + q.cwiseAbs().maxCoeff();
    if (d > 1e-12 * scale) {
      *gradient = (inside ? -1.0 : 1.0) * (q - best_c) / d;
    } else if (n >= 3) {
      // on the boundary: outward normal of the edge, or of both edges at a vertex
      const bool ccw = SignedArea(p) > 0;
      const int i = best_edge;
      Vector2d g = EdgeNormal(p[i], p[(i + 1) % n], ccw);
      if (best_t == 0) g += EdgeNormal(p[(i + n - 1) % n], p[i], ccw);
      if (best_t == 1) g += EdgeNormal(p[(i + 1) % n], p[(i + 2) % n], ccw);
      const double len = g.norm();
      *gradient = len > 0 ? Vector2d(g / len) : Vector2d::Zero();
    } else {
      gradient->setZero();
    }
  }
  return inside ? -d : d;
}

std::vector<Polygon> ConvexDecomposition(const Polygon& p) {
  const std::string problem = ValidatePolygon(p);
  if (!problem.empty()) {
    throw std::invalid_argument("ConvexDecomposition: invalid polygon: " + problem);
  }
  const Polygon ccw = CounterClockwise(p);
  if (IsConvex(ccw)) return {ccw};

  // drop straight vertices (their neighbors stay, so the shape is unchanged)
  Polygon v;
  const int n = static_cast<int>(ccw.size());
  for (int i = 0; i < n; ++i) {
    if (Cross(ccw[(i + n - 1) % n], ccw[i], ccw[(i + 1) % n]) != 0) v.push_back(ccw[i]);
  }
  const int m = static_cast<int>(v.size());

  // triangulate; every triangle is a counter-clockwise ring of indices
  std::vector<std::vector<int>> pieces;
  for (const std::array<int, 3>& t : Triangulate(v)) pieces.push_back({t[0], t[1], t[2]});
  std::vector<bool> alive(pieces.size(), true);

  // diagonals: triangle edges a -> b that are not polygon edges, once each
  std::vector<std::array<int, 2>> diagonals;
  for (const std::vector<int>& t : pieces) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (b != (a + 1) % m && a < b) diagonals.push_back({a, b});
    }
  }

  // Hertel-Mehlhorn: remove a diagonal when both merged corners stay convex
  for (const std::array<int, 2>& diagonal : diagonals) {
    const int u = diagonal[0], w = diagonal[1];
    int ia = -1, ib = -1, ka = -1, kb = -1;
    for (int i = 0; i < static_cast<int>(pieces.size()) && (ia < 0 || ib < 0); ++i) {
      if (!alive[i]) continue;
      if (ia < 0 && (ka = FindEdge(pieces[i], u, w)) >= 0) {
        ia = i;
      } else if (ib < 0 && (kb = FindEdge(pieces[i], w, u)) >= 0) {
        ib = i;
      }
    }
    if (ia < 0 || ib < 0) continue;  // a degenerate ear was dropped
    const std::vector<int>& a = pieces[ia];
    const std::vector<int>& b = pieces[ib];
    const int sa = static_cast<int>(a.size()), sb = static_cast<int>(b.size());
    // a = [.., u, w, ..] at ka, ka + 1; b = [.., w, u, ..] at kb, kb + 1
    const int a_before_u = a[(ka + sa - 1) % sa], a_after_w = a[(ka + 2) % sa];
    const int b_before_w = b[(kb + sb - 1) % sb], b_after_u = b[(kb + 2) % sb];
    if (Cross(v[a_before_u], v[u], v[b_after_u]) < 0) continue;
    if (Cross(v[b_before_w], v[w], v[a_after_w]) < 0) continue;
    // merged ring: a from w around to u, then b after u up to before w
    std::vector<int> merged;
    merged.reserve(sa + sb - 2);
    for (int k = 0; k < sa; ++k) merged.push_back(a[(ka + 1 + k) % sa]);
    for (int k = 0; k < sb - 2; ++k) merged.push_back(b[(kb + 2 + k) % sb]);
    pieces[ia] = std::move(merged);
    alive[ib] = false;
  }

  std::vector<Polygon> parts;
  for (int i = 0; i < static_cast<int>(pieces.size()); ++i) {
    if (!alive[i]) continue;
    Polygon part;
    part.reserve(pieces[i].size());
    for (int k : pieces[i]) part.push_back(v[k]);
    parts.push_back(std::move(part));
  }
  return parts;
}

bool PolygonsIntersect(const Polygon& a, const Polygon& b) {
  const int na = static_cast<int>(a.size()), nb = static_cast<int>(b.size());
  if (na == 0 || nb == 0) return false;
  if (!BoundingBox(a).intersects(BoundingBox(b))) return false;
  // boundaries share a point
  for (int i = 0; i < na; ++i) {
    for (int j = 0; j < nb; ++j) {
      if (SegmentsIntersect(a[i], a[(i + 1) % na], b[j], b[(j + 1) % nb])) return true;
    }
  }
  // disjoint boundaries: intersect only if one contains the other
  return PointInPolygon(b, a[0]) || PointInPolygon(a, b[0]);
}

double PenetrationDepth(const Polygon& convex_a, const Polygon& convex_b) {
  const Polygon* polygons[2] = {&convex_a, &convex_b};
  if (convex_a.empty() || convex_b.empty()) return 0;
  double depth = std::numeric_limits<double>::infinity();
  for (const Polygon* edges : polygons) {
    const int n = static_cast<int>(edges->size());
    for (int i = 0; i < n; ++i) {
      const Vector2d e = (*edges)[(i + 1) % n] - (*edges)[i];
      const double len = e.norm();
      if (len == 0) continue;
      const Vector2d axis(-e.y() / len, e.x() / len);
      // projections of both polygons on the axis
      double a_min = std::numeric_limits<double>::infinity(), a_max = -a_min;
      double b_min = a_min, b_max = -a_min;
      for (const Vector2d& v : convex_a) {
        a_min = std::min(a_min, axis.dot(v));
        a_max = std::max(a_max, axis.dot(v));
      }
      for (const Vector2d& v : convex_b) {
        b_min = std::min(b_min, axis.dot(v));
        b_max = std::max(b_max, axis.dot(v));
      }
      const double overlap = std::min(a_max - b_min, b_max - a_min);
      if (overlap <= 0) return 0;  // a separating axis
      depth = std::min(depth, overlap);
    }
  }
  return std::isfinite(depth) ? depth : 0;
}

double ConvexSeparation(const Polygon& convex_a, const Polygon& convex_b) {
  if (convex_a.empty() || convex_b.empty()) return std::numeric_limits<double>::infinity();
  const double depth = PenetrationDepth(convex_a, convex_b);
  if (depth > 0) return -depth;
  double d = std::numeric_limits<double>::infinity();
  for (const Vector2d& v : convex_a) d = std::min(d, std::abs(SignedDistance(convex_b, v)));
  for (const Vector2d& v : convex_b) d = std::min(d, std::abs(SignedDistance(convex_a, v)));
  return d;
}

}  // namespace pathwarp
