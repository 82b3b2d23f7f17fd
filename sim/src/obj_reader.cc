#include "obj_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_text.h"

namespace pathwarp {
namespace {

// assimp's name for the object of the faces before any `o` or `g`
constexpr const char* kDefaultObject = "defaultobject";

// "OBJ line N: "
std::string Where(int line) { return "OBJ line " + std::to_string(line) + ": "; }

// the line's text after its keyword, without surrounding blanks
std::string_view Rest(std::string_view line, std::string_view keyword) {
  std::string_view rest = line.substr(line.find(keyword) + keyword.size());
  while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
  while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\t')) rest.remove_suffix(1);
  return rest;
}

// a coordinate: a number, finite as a float, rounded to float as assimp
// stores it
double Coordinate(std::string_view word, int line) {
  return FloatCoordinate(word, [line] { return Where(line); });
}

// A polygon of a part: `size` vertex indices from `first` in
// ObjParser::indices_ (0-based, unchecked against the vertex count until the
// file ends, as OBJ allows references to later vertices).
struct Polygon {
  int first = 0, size = 0;
};

struct PartFaces {
  std::string name, material;
  std::vector<Polygon> polygons;
};

// twice the signed area of triangle (a, b, c) in the plane
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// q inside or on the counter-clockwise triangle (a, b, c)
bool InTriangle(const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                const Eigen::Vector2d& c) {
  return Cross(a, b, q) >= 0 && Cross(b, c, q) >= 0 && Cross(c, a, q) >= 0;
}

// Triangulates the polygon `p` (n indices into `v`) into *out, keeping its
// winding: ear clipping in the plane of its Newell normal, a fan of what is
// left when no ear is found (a polygon that is not simple, or not planar
// enough to project).
class EarClipper {
 public:
  void Triangulate(const std::vector<Eigen::Vector3d>& v, const int* p, int n,
                   std::vector<std::array<int, 3>>* out) {
    if (n == 3) {
      out->push_back({p[0], p[1], p[2]});
      return;
    }
    ring_.resize(n);
    for (int i = 0; i < n; ++i) ring_[i] = i;
    if (!Project(v, p, n)) return Fan(p, out);
    int start = 0;
    while (ring_.size() > 3) {
      const int m = static_cast<int>(ring_.size());
      int ear = -1;
      for (int scan = 0; scan < m && ear < 0; ++scan) {
        if (IsEar((start + scan) % m)) ear = (start + scan) % m;
      }
      if (ear < 0) return Fan(p, out);
      out->push_back({p[ring_[(ear + m - 1) % m]], p[ring_[ear]], p[ring_[(ear + 1) % m]]});
      ring_.erase(ring_.begin() + ear);
      start = ear % (m - 1);
    }
    out->push_back({p[ring_[0]], p[ring_[1]], p[ring_[2]]});
  }

 private:
  // the polygon's vertices in 2D, counter-clockwise (the axis of the Newell
  // normal's largest component dropped); false when the normal vanishes
  bool Project(const std::vector<Eigen::Vector3d>& v, const int* p, int n) {
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& a = v[p[i]];
      const Eigen::Vector3d& b = v[p[(i + 1) % n]];
      normal += (a - b).cross(a + b);
    }
    if (!normal.allFinite() || normal.cwiseAbs().maxCoeff() == 0) return false;
    int axis = 0;
    normal.cwiseAbs().maxCoeff(&axis);
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const double sign = normal[axis] > 0 ? 1 : -1;  // (u, w, axis) is right-handed
    flat_.resize(n);
    for (int i = 0; i < n; ++i) flat_[i] = Eigen::Vector2d(v[p[i]][u], sign * v[p[i]][w]);
    return true;
  }

  // the ring's vertex i is convex and its triangle holds no other vertex
  bool IsEar(int i) const {
    const int m = static_cast<int>(ring_.size());
    const Eigen::Vector2d& a = flat_[ring_[(i + m - 1) % m]];
    const Eigen::Vector2d& b = flat_[ring_[i]];
    const Eigen::Vector2d& c = flat_[ring_[(i + 1) % m]];
    if (!(Cross(a, b, c) > 0)) return false;
    for (int k = 0; k < m; ++k) {
      const Eigen::Vector2d& q = flat_[ring_[k]];
      if (q == a || q == b || q == c) continue;
      if (InTriangle(q, a, b, c)) return false;
    }
    return true;
  }

  void Fan(const int* p, std::vector<std::array<int, 3>>* out) const {
    for (size_t j = 1; j + 1 < ring_.size(); ++j) {
      out->push_back({p[ring_[0]], p[ring_[j]], p[ring_[j + 1]]});
    }
  }

  std::vector<int> ring_;  // remaining polygon vertices (local indices)
  std::vector<Eigen::Vector2d> flat_;
};

class ObjParser {
 public:
  explicit ObjParser(const MeshImportOptions& options)
      : max_triangles_(std::max(options.max_triangles, 0)),
        max_vertices_(3 * static_cast<long>(max_triangles_)) {}

  void Line(std::string_view line, int number) {
    const std::vector<std::string_view> w = Words(line);
    if (w.empty() || w[0].front() == '#') return;
    if (w[0] == "v") return Vertex(w, number);
    if (w[0] == "f") return Face(w, number);
    if (w[0] == "o" || w[0] == "g") return StartPart(std::string(Rest(line, w[0])), material_);
    if (w[0] == "usemtl") {
      material_ = std::string(Rest(line, w[0]));
      if (!parts_.empty() && parts_.back().material != material_) {
        StartPart(parts_.back().name, material_);
      }
    }
    // vt, vn, vp, l, p, s, mtllib and the free-form keywords: not geometry
  }

  std::vector<ObjPart> Finish() {
    if (triangles_ == 0) throw MeshError("the OBJ file contains no faces");
    if (triangles_ > max_triangles_) {
      throw MeshError(std::to_string(triangles_) + " triangles, more than the limit of " +
                      std::to_string(max_triangles_));
    }
    if (max_index_ >= static_cast<long>(vertices_.size())) {
      throw MeshError(Where(max_index_line_) + "vertex index " + std::to_string(max_index_ + 1) +
                      " out of range (" + std::to_string(vertices_.size()) + " vertices)");
    }
    std::vector<ObjPart> parts;
    std::vector<int> local(vertices_.size(), -1);
    std::vector<std::array<int, 3>> triangles;
    for (const PartFaces& faces : parts_) {
      if (faces.polygons.empty()) continue;
      ObjPart part;
      part.name = faces.name;
      triangles.clear();
      for (const Polygon& poly : faces.polygons) {
        clipper_.Triangulate(vertices_, indices_.data() + poly.first, poly.size, &triangles);
      }
      for (const std::array<int, 3>& t : triangles) {
        std::array<int, 3> mapped;
        for (int k = 0; k < 3; ++k) {
          if (local[t[k]] < 0) {
            local[t[k]] = static_cast<int>(part.vertices.size());
            part.vertices.push_back(vertices_[t[k]]);
          }
          mapped[k] = local[t[k]];
        }
        part.triangles.push_back(mapped);
      }
      for (const std::array<int, 3>& t : triangles) {
        for (const int i : t) local[i] = -1;
      }
      parts.push_back(std::move(part));
    }
    return parts;
  }

 private:
  void Vertex(const std::vector<std::string_view>& w, int line) {
    if (w.size() < 4 || w.size() > 8) {
      throw MeshError(Where(line) + "expected \"v X Y Z\" with up to 4 more values, got " +
                      std::to_string(w.size() - 1) + " values");
    }
    for (size_t k = 4; k < w.size(); ++k) Coordinate(w[k], line);  // checked, unused
    if (static_cast<long>(vertices_.size()) >= max_vertices_) {
      throw MeshError(Where(line) + "more than " + std::to_string(max_vertices_) +
                      " vertices, the limit (3 x the triangle limit of " +
                      std::to_string(max_triangles_) + ")");
    }
    vertices_.emplace_back(Coordinate(w[1], line), Coordinate(w[2], line), Coordinate(w[3], line));
  }

  // the 0-based vertex of a face word v, v/vt, v//vn or v/vt/vn
  int FaceVertex(std::string_view word, int line) {
    const std::string_view head = word.substr(0, word.find('/'));
    long index = 0;
    const auto [end, ec] = std::from_chars(head.data(), head.data() + head.size(), index);
    if (ec != std::errc() || end != head.data() + head.size() || index == 0) {
      throw MeshError(Where(line) + "expected a vertex index (1, 2, ... or -1, -2, ...), got " +
                      Quote(word));
    }
    const long so_far = static_cast<long>(vertices_.size());
    if (index < 0) {
      if (-index > so_far) {
        throw MeshError(Where(line) + "vertex index " + std::to_string(index) + " out of range (" +
                        std::to_string(so_far) + " vertices so far)");
      }
      return static_cast<int>(so_far + index);
    }
    if (index > max_vertices_) {
      throw MeshError(Where(line) + "vertex index " + std::to_string(index) +
                      " out of range (at most " + std::to_string(max_vertices_) + " vertices)");
    }
    if (index - 1 > max_index_) {
      max_index_ = index - 1;
      max_index_line_ = line;
    }
    return static_cast<int>(index - 1);
  }

  void Face(const std::vector<std::string_view>& w, int line) {
    const int n = static_cast<int>(w.size()) - 1;
    if (n > kMaxObjFaceVertices) {
      throw MeshError(Where(line) + "a face of " + std::to_string(n) +
                      " vertices, more than the limit of " + std::to_string(kMaxObjFaceVertices));
    }
    face_.clear();
    for (int k = 1; k <= n; ++k) face_.push_back(FaceVertex(w[k], line));
    if (n < 3) return;  // a point or a line: dropped, as assimp drops them
    triangles_ += n - 2;
    if (triangles_ > max_triangles_) return;  // counted for the message, not kept
    if (parts_.empty()) StartPart(kDefaultObject, material_);
    parts_.back().polygons.push_back({static_cast<int>(indices_.size()), n});
    indices_.insert(indices_.end(), face_.begin(), face_.end());
  }

  void StartPart(std::string name, std::string material) {
    if (!parts_.empty() && parts_.back().polygons.empty()) parts_.pop_back();
    parts_.push_back({std::move(name), std::move(material), {}});
  }

  int max_triangles_;
  long max_vertices_;
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<PartFaces> parts_;
  std::vector<int> indices_;  // of all kept polygons
  std::vector<int> face_;     // the face being read
  std::string material_;
  long triangles_ = 0;                        // of every face read, kept or not
  long max_index_ = -1, max_index_line_ = 0;  // the largest positive index and its line
  EarClipper clipper_;
};

}  // namespace

std::vector<ObjPart> ReadObj(std::string_view bytes, const MeshImportOptions& options) {
  ObjParser parser(options);
  int number = 0;
  size_t at = 0;
  while (at < bytes.size()) {
    size_t end = bytes.find('\n', at);
    if (end == std::string_view::npos) end = bytes.size();
    std::string_view line = bytes.substr(at, end - at);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    parser.Line(line, ++number);
    at = end + 1;
  }
  return parser.Finish();
}

}  // namespace pathwarp
