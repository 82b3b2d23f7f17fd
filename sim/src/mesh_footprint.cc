#include "pathwarp/sim/mesh_footprint.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "pathwarp/planner/polygon.h"

namespace pathwarp {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

// occupancy raster with a one-cell empty border; cell (r, c) covers
// [x0 + c h, x0 + (c + 1) h] x [y0 + r h, y0 + (r + 1) h]
class Raster {
 public:
  Raster(double x0, double y0, double h, int nx, int ny)
      : x0_(x0), y0_(y0), h_(h), nx_(nx), ny_(ny), occ_(static_cast<size_t>(nx) * ny, 0) {}

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double h() const { return h_; }
  double x0() const { return x0_; }
  double y0() const { return y0_; }
  bool At(int r, int c) const {
    return r >= 0 && c >= 0 && r < ny_ && c < nx_ && occ_[Index(r, c)] != 0;
  }
  void Set(int r, int c) {
    if (r >= 1 && c >= 1 && r < ny_ - 1 && c < nx_ - 1) occ_[Index(r, c)] = 1;
  }
  size_t Index(int r, int c) const { return static_cast<size_t>(r) * nx_ + c; }

  // first/last row (column) whose centre lies in [lo, hi]
  int RowFrom(double y) const { return static_cast<int>(std::ceil((y - y0_) / h_ - 0.5)); }
  int RowTo(double y) const { return static_cast<int>(std::floor((y - y0_) / h_ - 0.5)); }
  int ColFrom(double x) const { return static_cast<int>(std::ceil((x - x0_) / h_ - 0.5)); }
  int ColTo(double x) const { return static_cast<int>(std::floor((x - x0_) / h_ - 0.5)); }
  double RowCenter(int r) const { return y0_ + (r + 0.5) * h_; }

  // cells whose centre has x in [xl, xr] on row r
  void FillRow(int r, double xl, double xr) {
    const int c1 = std::min(ColTo(xr), nx_ - 2);
    for (int c = std::max(ColFrom(xl), 1); c <= c1; ++c) Set(r, c);
  }

  // the cell containing p
  void Mark(const Vec2& p) {
    Set(static_cast<int>(std::floor((p.y() - y0_) / h_)),
        static_cast<int>(std::floor((p.x() - x0_) / h_)));
  }

 private:
  double x0_, y0_, h_;
  int nx_, ny_;
  std::vector<uint8_t> occ_;
};

// Sutherland-Hodgman against z >= lo and z <= hi
std::vector<Vec3> ClipToBand(const std::array<Vec3, 3>& tri, double lo, double hi) {
  std::vector<Vec3> poly(tri.begin(), tri.end());
  for (const int side : {0, 1}) {
    const auto inside = [&](const Vec3& p) { return side == 0 ? p.z() >= lo : p.z() <= hi; };
    const double plane = side == 0 ? lo : hi;
    std::vector<Vec3> out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vec3& a = poly[i];
      const Vec3& b = poly[(i + 1) % poly.size()];
      const bool ia = inside(a), ib = inside(b);
      if (ia) out.push_back(a);
      if (ia != ib) {
        const double t = (plane - a.z()) / (b.z() - a.z());
        out.push_back(a + t * (b - a));
      }
    }
    poly = std::move(out);
    if (poly.empty()) break;
  }
  return poly;
}

// cells whose centre a convex polygon covers
void FillConvex(const std::vector<Vec2>& poly, Raster* raster) {
  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  for (const Vec2& p : poly) {
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  const int r1 = std::min(raster->RowTo(ymax), raster->ny() - 2);
  for (int r = std::max(raster->RowFrom(ymin), 1); r <= r1; ++r) {
    const double yc = raster->RowCenter(r);
    double xl = std::numeric_limits<double>::infinity(), xr = -xl;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vec2& a = poly[i];
      const Vec2& b = poly[(i + 1) % poly.size()];
      if ((a.y() - yc) * (b.y() - yc) > 0) continue;
      if (a.y() == b.y()) {
        xl = std::min({xl, a.x(), b.x()});
        xr = std::max({xr, a.x(), b.x()});
      } else {
        const double x = a.x() + (yc - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
        xl = std::min(xl, x);
        xr = std::max(xr, x);
      }
    }
    if (xl <= xr) raster->FillRow(r, xl, xr);
  }
}

// every cell a segment passes through (sampled at a quarter cell)
void MarkSegment(const Vec2& a, const Vec2& b, Raster* raster) {
  const int steps = 1 + static_cast<int>(std::ceil(4 * (b - a).norm() / raster->h()));
  for (int i = 0; i <= steps; ++i) raster->Mark(a + (b - a) * (static_cast<double>(i) / steps));
}

// cross-section of a closed part at height z: nonzero winding or odd parity
void FillSection(const TriangleMesh::Part& part, double z, Raster* raster) {
  struct Segment {
    Vec2 p, q;  // the solid on the left of p -> q (for outward windings)
  };
  std::vector<std::vector<Segment>> rows(static_cast<size_t>(raster->ny()));
  for (const auto& t : part.triangles) {
    const Vec3* v[3] = {&part.vertices[t[0]], &part.vertices[t[1]], &part.vertices[t[2]]};
    std::vector<Vec2> cut;
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = *v[k];
      const Vec3& b = *v[(k + 1) % 3];
      if ((a.z() > z) != (b.z() > z)) {
        const double s = (z - a.z()) / (b.z() - a.z());
        cut.push_back((a + s * (b - a)).head<2>());
      }
    }
    if (cut.size() != 2) continue;
    const Vec3 n = (*v[1] - *v[0]).cross(*v[2] - *v[0]);
    const Vec2 tangent(-n.y(), n.x());
    Segment seg{cut[0], cut[1]};
    if ((seg.q - seg.p).dot(tangent) < 0) std::swap(seg.p, seg.q);
    const int r0 = std::max(raster->RowFrom(std::min(seg.p.y(), seg.q.y())), 1);
    const int r1 = std::min(raster->RowTo(std::max(seg.p.y(), seg.q.y())), raster->ny() - 2);
    for (int r = r0; r <= r1; ++r) rows[static_cast<size_t>(r)].push_back(seg);
  }
  std::vector<std::pair<double, int>> crossings;
  for (int r = 1; r < raster->ny() - 1; ++r) {
    const double yc = raster->RowCenter(r);
    crossings.clear();
    for (const Segment& s : rows[static_cast<size_t>(r)]) {
      if ((s.p.y() <= yc) == (s.q.y() <= yc)) continue;
      const double x = s.p.x() + (yc - s.p.y()) / (s.q.y() - s.p.y()) * (s.q.x() - s.p.x());
      crossings.emplace_back(x, s.q.y() > s.p.y() ? 1 : -1);
    }
    std::sort(crossings.begin(), crossings.end());
    int winding = 0;
    for (size_t k = 0; k + 1 < crossings.size(); ++k) {
      winding += crossings[k].second;
      if (winding != 0 || (k % 2) == 0) {
        raster->FillRow(r, crossings[k].first, crossings[k + 1].first);
      }
    }
  }
}

// fills one empty cell of every 2 x 2 block occupied only on a diagonal
void RemovePinches(Raster* raster) {
  for (bool changed = true; changed;) {
    changed = false;
    for (int r = 0; r + 1 < raster->ny(); ++r) {
      for (int c = 0; c + 1 < raster->nx(); ++c) {
        const bool a = raster->At(r, c), b = raster->At(r, c + 1);
        const bool d = raster->At(r + 1, c), e = raster->At(r + 1, c + 1);
        if (a && e && !b && !d) {
          raster->Set(r, c + 1);
          changed = true;
        } else if (b && d && !a && !e) {
          raster->Set(r, c);
          changed = true;
        }
      }
    }
  }
}

// integer grid vertex
using Node = std::array<int, 2>;  // x (column boundary), y (row boundary)

class Tracer {
 public:
  explicit Tracer(const Raster& raster)
      : raster_(raster),
        label_(static_cast<size_t>(raster.nx()) * raster.ny(), -1),
        barrier_(static_cast<size_t>(raster.nx()) * raster.ny(), 0) {}

  std::vector<Polygon> Run() {
    std::vector<std::vector<Node>> outlines;  // one per simply connected piece
    std::vector<int> piece_label;
    for (int iteration = 0;; ++iteration) {
      Label();
      outlines.clear();
      piece_label.clear();
      bool cut = false;
      for (int l = 0; l < num_labels_; ++l) {
        std::vector<std::vector<Node>> loops = Loops(l);
        if (loops.size() == 1 || iteration >= 64) {
          if (loops.size() == 1) {
            outlines.push_back(std::move(loops[0]));
            piece_label.push_back(l);
          } else {
            outlines.push_back({});  // rectangles below
            piece_label.push_back(l);
          }
          continue;
        }
        for (const std::vector<Node>& loop : loops) {
          if (LoopArea(loop) < 0) {
            Cut(loop);
            cut = true;
          }
        }
      }
      if (!cut) break;
    }
    std::vector<Polygon> result;
    for (size_t i = 0; i < outlines.size(); ++i) {
      if (!outlines[i].empty()) {
        std::optional<Polygon> p = Simplified(outlines[i]);
        if (p) {
          result.push_back(std::move(*p));
          continue;
        }
      }
      for (Polygon& r : Rectangles(piece_label[i])) result.push_back(std::move(r));
    }
    return result;
  }

 private:
  size_t Index(int r, int c) const { return raster_.Index(r, c); }
  int LabelAt(int r, int c) const {
    if (r < 0 || c < 0 || r >= raster_.ny() || c >= raster_.nx()) return -1;
    return label_[Index(r, c)];
  }
  // no connection between (r, c - 1) and (r, c)
  bool Barrier(int r, int c) const { return barrier_[Index(r, c)] != 0; }
  // the label of the neighbour of (r, c) across a side, as seen from (r, c)
  int Neighbour(int r, int c, int dr, int dc) const {
    if (dc == 1 && c + 1 < raster_.nx() && Barrier(r, c + 1)) return -1;
    if (dc == -1 && Barrier(r, c)) return -1;
    return LabelAt(r + dr, c + dc);
  }

  void Label() {
    std::fill(label_.begin(), label_.end(), -1);
    num_labels_ = 0;
    std::deque<std::array<int, 2>> queue;
    for (int r = 0; r < raster_.ny(); ++r) {
      for (int c = 0; c < raster_.nx(); ++c) {
        if (!raster_.At(r, c) || label_[Index(r, c)] >= 0) continue;
        const int l = num_labels_++;
        label_[Index(r, c)] = l;
        queue.push_back({r, c});
        while (!queue.empty()) {
          const auto [cr, cc] = queue.front();
          queue.pop_front();
          const int moves[4][2] = {{0, 1}, {0, -1}, {1, 0}, {-1, 0}};
          for (const auto& m : moves) {
            const int nr = cr + m[0], nc = cc + m[1];
            if (!raster_.At(nr, nc) || label_[Index(nr, nc)] >= 0) continue;
            if (m[1] == 1 && Barrier(cr, nc)) continue;
            if (m[1] == -1 && Barrier(cr, cc)) continue;
            label_[Index(nr, nc)] = l;
            queue.push_back({nr, nc});
          }
        }
      }
    }
  }

  // closed boundary loops of region l, region on the left
  std::vector<std::vector<Node>> Loops(int l) const {
    std::multimap<Node, Node> edges;
    for (int r = 0; r < raster_.ny(); ++r) {
      for (int c = 0; c < raster_.nx(); ++c) {
        if (label_[Index(r, c)] != l) continue;
        if (Neighbour(r, c, -1, 0) != l) edges.insert({{c, r}, {c + 1, r}});
        if (Neighbour(r, c, 0, 1) != l) edges.insert({{c + 1, r}, {c + 1, r + 1}});
        if (Neighbour(r, c, 1, 0) != l) edges.insert({{c + 1, r + 1}, {c, r + 1}});
        if (Neighbour(r, c, 0, -1) != l) edges.insert({{c, r + 1}, {c, r}});
      }
    }
    std::vector<std::vector<Node>> loops;
    while (!edges.empty()) {
      auto it = edges.begin();
      const Node first = it->first;
      std::vector<Node> loop = {first};
      Node prev = first, at = it->second;
      edges.erase(it);
      while (at != first) {
        loop.push_back(at);
        // the rightmost turn among the edges leaving `at`
        const auto [lo, hi] = edges.equal_range(at);
        if (lo == hi) break;  // open chain: cannot happen for a raster region
        auto best = lo;
        int best_rank = 9;
        const int dx = at[0] - prev[0], dy = at[1] - prev[1];
        for (auto e = lo; e != hi; ++e) {
          const int ex = e->second[0] - at[0], ey = e->second[1] - at[1];
          const int cross = dx * ey - dy * ex;  // > 0: left turn
          const int rank = cross < 0 ? 0 : cross == 0 ? 1 : 2;
          if (rank < best_rank) {
            best_rank = rank;
            best = e;
          }
        }
        prev = at;
        at = best->second;
        edges.erase(best);
      }
      loops.push_back(std::move(loop));
    }
    return loops;
  }

  static double LoopArea(const std::vector<Node>& loop) {
    double a = 0;
    for (size_t i = 0; i < loop.size(); ++i) {
      const Node& p = loop[i];
      const Node& q = loop[(i + 1) % loop.size()];
      a += static_cast<double>(p[0]) * q[1] - static_cast<double>(q[0]) * p[1];
    }
    return 0.5 * a;
  }

  // a vertical cut through the hole that the inner loop bounds
  void Cut(const std::vector<Node>& loop) {
    for (size_t i = 0; i < loop.size(); ++i) {
      const Node& p = loop[i];
      const Node& q = loop[(i + 1) % loop.size()];
      if (q[0] != p[0] + 1 || q[1] != p[1]) continue;
      // edge along +x: region cell (p.y, p.x) above, hole cell (p.y - 1, p.x) below
      const int b = p[0], r_hole = p[1] - 1;
      if (b < 1) continue;
      for (const int dir : {1, -1}) {
        bool seen = false;
        for (int r = dir == 1 ? r_hole : r_hole - 1; r >= 0 && r < raster_.ny(); r += dir) {
          const bool occupied = raster_.At(r, b - 1) || raster_.At(r, b);
          if (!occupied && seen) break;
          if (occupied) {
            seen = true;
            barrier_[Index(r, b)] = 1;
          }
        }
      }
      return;
    }
  }

  Vec2 World(const Node& n) const {
    return {raster_.x0() + n[0] * raster_.h(), raster_.y0() + n[1] * raster_.h()};
  }

  Polygon ToPolygon(const std::vector<Node>& nodes) const {
    Polygon p;
    for (const Node& n : nodes) p.push_back(World(n));
    return p;
  }

  // collinear vertices dropped, then Douglas-Peucker; nullopt when neither
  // that nor the plain outline is a valid polygon
  std::optional<Polygon> Simplified(const std::vector<Node>& loop) const {
    std::vector<Node> corners;
    const size_t n = loop.size();
    for (size_t i = 0; i < n; ++i) {
      const Node& a = loop[(i + n - 1) % n];
      const Node& b = loop[i];
      const Node& c = loop[(i + 1) % n];
      const long cross = static_cast<long>(b[0] - a[0]) * (c[1] - b[1]) -
                         static_cast<long>(b[1] - a[1]) * (c[0] - b[0]);
      if (cross != 0) corners.push_back(b);
    }
    if (corners.size() < 3) return std::nullopt;
    const Polygon plain = ToPolygon(corners);
    if (corners.size() > 4) {
      const Polygon simple = ToPolygon(DouglasPeucker(corners, 1.5));
      if (simple.size() >= 3 && ValidatePolygon(simple).empty() &&
          std::abs(SignedArea(simple)) > 0.5 * std::abs(SignedArea(plain))) {
        return CounterClockwise(simple);
      }
    }
    if (ValidatePolygon(plain).empty()) return CounterClockwise(plain);
    return std::nullopt;
  }

  // closed-ring Douglas-Peucker in grid units
  static std::vector<Node> DouglasPeucker(const std::vector<Node>& ring, double eps) {
    const size_t n = ring.size();
    // split at vertex 0 and the vertex farthest from it
    size_t far = 0;
    double best = -1;
    for (size_t i = 1; i < n; ++i) {
      const double d = std::hypot(ring[i][0] - ring[0][0], ring[i][1] - ring[0][1]);
      if (d > best) {
        best = d;
        far = i;
      }
    }
    std::vector<char> keep(n, 0);
    keep[0] = keep[far] = 1;
    const auto recurse = [&](auto&& self, size_t i, size_t j) -> void {
      // chain i .. j (indices mod n), j > i in unwrapped terms
      const Vec2 a(ring[i % n][0], ring[i % n][1]), b(ring[j % n][0], ring[j % n][1]);
      const Vec2 ab = b - a;
      const double len = ab.norm();
      double dmax = 0;
      size_t kmax = i;
      for (size_t k = i + 1; k < j; ++k) {
        const Vec2 p(ring[k % n][0], ring[k % n][1]);
        const double d =
            len > 0 ? std::abs(ab.x() * (p - a).y() - ab.y() * (p - a).x()) / len : (p - a).norm();
        if (d > dmax) {
          dmax = d;
          kmax = k;
        }
      }
      if (dmax > eps) {
        keep[kmax % n] = 1;
        self(self, i, kmax);
        self(self, kmax, j);
      }
    };
    recurse(recurse, 0, far);
    recurse(recurse, far, n);
    std::vector<Node> out;
    for (size_t i = 0; i < n; ++i) {
      if (keep[i]) out.push_back(ring[i]);
    }
    return out;
  }

  // region l as rectangles: runs of cells per row, merged with identical
  // runs of the rows below
  std::vector<Polygon> Rectangles(int l) const {
    std::map<std::pair<int, int>, int> open;  // run -> first row
    std::vector<Polygon> out;
    const auto close = [&](const std::pair<int, int>& run, int first, int last) {
      out.push_back(ToPolygon({{run.first, first},
                               {run.second + 1, first},
                               {run.second + 1, last + 1},
                               {run.first, last + 1}}));
    };
    for (int r = 0; r <= raster_.ny(); ++r) {
      std::map<std::pair<int, int>, int> next;
      for (int c = 0; r < raster_.ny() && c < raster_.nx();) {
        if (label_[Index(r, c)] != l) {
          ++c;
          continue;
        }
        int e = c;
        while (e + 1 < raster_.nx() && label_[Index(r, e + 1)] == l && !Barrier(r, e + 1)) ++e;
        const std::pair<int, int> run{c, e};
        const auto it = open.find(run);
        next[run] = it == open.end() ? r : it->second;
        if (it != open.end()) open.erase(it);
        c = e + 1;
      }
      for (const auto& [run, first] : open) close(run, first, r - 1);
      open = std::move(next);
    }
    return out;
  }

  const Raster& raster_;
  std::vector<int> label_;
  std::vector<uint8_t> barrier_;
  int num_labels_ = 0;
};

// 1, 2 or 5 times a power of ten, at most x
double NiceFloor(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (const double m : {5.0, 2.0, 1.0}) {
    if (m * p <= x * (1 + 1e-12)) return m * p;
  }
  return p;
}

}  // namespace

std::vector<Polygon> MeshFootprint(const TriangleMesh& mesh, const FootprintOptions& options) {
  const double lo = options.z_min, hi = options.z_max;
  // the geometry in the band and its extent
  std::vector<const TriangleMesh::Part*> parts;
  Eigen::AlignedBox2d box;
  for (const TriangleMesh::Part& part : mesh.parts) {
    double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
    for (const Vec3& v : part.vertices) {
      zmin = std::min(zmin, v.z());
      zmax = std::max(zmax, v.z());
    }
    if (zmax < lo || zmin > hi) continue;
    parts.push_back(&part);
    for (const Vec3& v : part.vertices) box.extend(v.head<2>());
  }
  if (parts.empty()) return {};

  double h = options.cell;
  const auto cells = [&](double cell, int* nx, int* ny) {
    const double x0 = std::floor(box.min().x() / cell) - 1,
                 y0 = std::floor(box.min().y() / cell) - 1;
    *nx = static_cast<int>(std::ceil(box.max().x() / cell) - x0) + 2;
    *ny = static_cast<int>(std::ceil(box.max().y() / cell) - y0) + 2;
    return static_cast<double>(*nx) * *ny;
  };
  int nx = 0, ny = 0;
  while (cells(h, &nx, &ny) > static_cast<double>(options.max_cells)) h *= 2;
  Raster raster((std::floor(box.min().x() / h) - 1) * h, (std::floor(box.min().y() / h) - 1) * h, h,
                nx, ny);

  const double dz = 1e-6 * std::max(hi - lo, 1e-9);
  for (const TriangleMesh::Part* part : parts) {
    for (const auto& t : part->triangles) {
      const std::vector<Vec3> clipped =
          ClipToBand({part->vertices[t[0]], part->vertices[t[1]], part->vertices[t[2]]}, lo, hi);
      if (clipped.size() < 3) continue;
      std::vector<Vec2> flat;
      for (const Vec3& p : clipped) flat.push_back(p.head<2>());
      FillConvex(flat, &raster);
      if (!part->closed) {
        for (size_t i = 0; i < flat.size(); ++i) {
          MarkSegment(flat[i], flat[(i + 1) % flat.size()], &raster);
        }
      }
    }
    if (part->closed) {
      FillSection(*part, lo + dz, &raster);
      FillSection(*part, hi - dz, &raster);
    }
  }
  RemovePinches(&raster);
  return Tracer(raster).Run();
}

FootprintOptions EnvironmentFootprintOptions(const Scenario& s) {
  double r_min = s.vehicle.tractor.wheel_radius, r_max = r_min;
  double width = s.vehicle.tractor.width;
  for (const TrailerGeometry& t : s.vehicle.trailers) {
    if (t.wheel_radius > 0) {
      r_min = std::min(r_min, t.wheel_radius);
      r_max = std::max(r_max, t.wheel_radius);
    }
    width = std::min(width, t.width);
  }
  FootprintOptions o;
  o.z_min = 0.1 * r_min;
  o.z_max = 2 * r_max;  // MjcfOptions defaults: chassis from 0.5 r to 2 r, wheels to 2 r
  o.cell = NiceFloor(width / 40);
  return o;
}

MeshImportOptions EnvironmentImportOptions(const Scenario& s) {
  MeshImportOptions o;
  o.scale = s.environment.scale;
  o.up = s.environment.up;
  o.max_triangles = 1000000;
  o.max_extent = 1000.0 / MetersPerUnit(s.units);  // 1 km
  return o;
}

std::vector<Polygon> EnvironmentObstacles(const Scenario& s) {
  if (s.environment.mesh.empty()) return {};
  const TriangleMesh mesh = ImportMesh(s.environment.mesh, EnvironmentImportOptions(s));
  return MeshFootprint(mesh, EnvironmentFootprintOptions(s));
}

}  // namespace pathwarp
