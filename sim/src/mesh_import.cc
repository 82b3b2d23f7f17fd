#include "pathwarp/sim/mesh_import.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "obj_reader.h"
#include "ply_reader.h"
#include "stl_reader.h"

// Debian's assimp 5.2 is built with ASSIMP_BUILD_DEBUG: a failed internal
// assertion calls Assimp::aiAssertViolation, which aborts the process (for
// example in its triangulation of a malformed PLY, found by
// tests/fuzz/fuzz_mesh_ply). This definition takes the place of assimp's (the
// library calls it through its PLT, so the executable's definition interposes)
// and throws instead: Importer::ReadFile catches std::exception and reports a
// failed read, which ImportMesh turns into a MeshError.
namespace Assimp {
[[noreturn]] void aiAssertViolation(const char* expression, const char* file, int line);
void aiAssertViolation(const char* expression, const char* file, int line) {
  throw std::runtime_error(std::string("internal check failed (") + expression + ", " + file + ":" +
                           std::to_string(line) + ")");
}
}  // namespace Assimp

namespace pathwarp {
namespace {

// the rotation taking the file's up axis to +z
Eigen::Matrix3d UpRotation(const std::string& up) {
  Eigen::Matrix3d R;
  if (up == "z") {
    R.setIdentity();
  } else if (up == "-z") {
    R << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // 180 deg about x
  } else if (up == "y") {
    R << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // +90 deg about x: (x, y, z) -> (x, -z, y)
  } else if (up == "-y") {
    R << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // -90 deg about x: (x, y, z) -> (x, z, -y)
  } else if (up == "x") {
    R << 0, 0, -1, 0, 1, 0, 1, 0, 0;  // -90 deg about y: (x, y, z) -> (-z, y, x)
  } else {
    R << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // -x: +90 deg about y: (x, y, z) -> (z, y, -x)
  }
  return R;
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return e;
}

// Welds exactly equal positions (0 and -0 are equal) into *unique, numbered
// in the order of their first appearance: an open-addressing hash table on
// the coordinates' bits, kept at most half full and grown by doubling, so
// its memory follows the unique positions (no node per vertex, as a map
// has). The positions must be finite.
class Welder {
 public:
  explicit Welder(std::vector<Eigen::Vector3d>* unique) : unique_(unique), table_(64, -1) {}

  // the index in *unique of position p (appended when new)
  int Add(const Eigen::Vector3d& p) {
    if (2 * (unique_->size() + 1) > table_.size()) Grow();
    size_t slot = Find(p);
    if (table_[slot] < 0) {
      table_[slot] = static_cast<int>(unique_->size());
      unique_->push_back(p);
    }
    return table_[slot];
  }

 private:
  static std::uint64_t Bits(double c) {
    c += 0.0;  // -0 -> +0
    std::uint64_t b;
    std::memcpy(&b, &c, sizeof(b));
    return b;
  }
  static std::uint64_t Mix(std::uint64_t h) {  // splitmix64's finalizer
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebULL;
    return h ^ (h >> 31);
  }
  // p's slot: where it is, or the empty slot where it belongs
  size_t Find(const Eigen::Vector3d& p) const {
    const size_t mask = table_.size() - 1;
    size_t slot = Mix(Bits(p[0]) ^ Mix(Bits(p[1]) ^ Mix(Bits(p[2])))) & mask;
    while (table_[slot] >= 0 && (*unique_)[table_[slot]] != p) slot = (slot + 1) & mask;
    return slot;
  }
  void Grow() {
    table_.assign(2 * table_.size(), -1);
    for (size_t k = 0; k < unique_->size(); ++k) table_[Find((*unique_)[k])] = static_cast<int>(k);
  }

  std::vector<Eigen::Vector3d>* unique_;
  std::vector<int> table_;  // indices into *unique_, -1: empty; size a power of 2
};

// every edge used by exactly two triangles (a sorted list of edges: no map)
bool IsClosed(const TriangleMesh::Part& part) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * part.triangles.size());
  for (const auto& t : part.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i != 2) return false;
    i = j;
  }
  return !edges.empty();
}

class Collector {
 public:
  explicit Collector(const Eigen::Matrix4d& T_root) : T_root_(T_root) {}

  // the meshes of assimp's node tree
  void Visit(const aiScene* scene, const aiNode* node, const Eigen::Matrix4d& T_parent) {
    const Eigen::Matrix4d T = T_parent * ToEigen(node->mTransformation);
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      AddMesh(scene->mMeshes[node->mMeshes[i]], T_root_ * T, node->mName.C_Str());
    }
    for (unsigned i = 0; i < node->mNumChildren; ++i) Visit(scene, node->mChildren[i], T);
  }

  // the parts of an OBJ or STL file (obj_reader.h, stl_reader.h)
  void Add(const std::vector<MeshFilePart>& parts) {
    for (const MeshFilePart& p : parts) AddPart(p.name, p.vertices, p.triangles, T_root_);
  }

  TriangleMesh mesh;
  long raw_triangles = 0;    // triangles in the file (before dropping degenerate ones)
  double max_abs_coord = 0;  // largest |coordinate| seen (for the degeneracy tolerance)
  bool non_finite = false;   // a NaN or infinite coordinate (after the transforms)

 private:
  void AddMesh(const aiMesh* m, const Eigen::Matrix4d& T, const std::string& name) {
    std::vector<Eigen::Vector3d> points(m->mNumVertices);
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      points[v] = Eigen::Vector3d(m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z);
    }
    std::vector<std::array<int, 3>> triangles;
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      triangles.push_back({static_cast<int>(face.mIndices[0]), static_cast<int>(face.mIndices[1]),
                           static_cast<int>(face.mIndices[2])});
    }
    AddPart(name, points, triangles, T);
  }

  // one part: `points` mapped by T and welded, the triangles' winding kept
  // outward under a mirroring T
  void AddPart(const std::string& name, const std::vector<Eigen::Vector3d>& points,
               const std::vector<std::array<int, 3>>& triangles, const Eigen::Matrix4d& T) {
    const Eigen::Matrix3d A = T.topLeftCorner<3, 3>();
    const Eigen::Vector3d b = T.topRightCorner<3, 1>();
    const bool mirrored = A.determinant() < 0;
    TriangleMesh::Part part;
    part.name = name;
    std::vector<int> welded(points.size());
    Welder welder(&part.vertices);
    for (size_t v = 0; v < points.size(); ++v) {
      const Eigen::Vector3d x = A * points[v] + b;
      if (!x.allFinite()) {  // the mesh is rejected (FinishMesh)
        non_finite = true;
        return;
      }
      welded[v] = welder.Add(x);
    }
    for (const Eigen::Vector3d& x : part.vertices) {
      max_abs_coord = std::max(max_abs_coord, x.cwiseAbs().maxCoeff());
    }
    part.triangles.reserve(triangles.size());
    for (const std::array<int, 3>& t : triangles) {
      ++raw_triangles;
      std::array<int, 3> w = {welded[t[0]], welded[t[1]], welded[t[2]]};
      if (mirrored) std::swap(w[1], w[2]);
      part.triangles.push_back(w);
    }
    parts_raw_.push_back(std::move(part));
  }

 public:
  // drops zero-area triangles (relative to the mesh's coordinate scale) and
  // empty parts
  void Finish() {
    const double tol = 1e-12 * std::max(1.0, max_abs_coord * max_abs_coord);
    for (TriangleMesh::Part& part : parts_raw_) {
      std::vector<std::array<int, 3>> kept;
      for (const auto& t : part.triangles) {
        const Eigen::Vector3d& a = part.vertices[t[0]];
        const double area2 = (part.vertices[t[1]] - a).cross(part.vertices[t[2]] - a).norm();
        if (area2 > tol) kept.push_back(t);
      }
      if (kept.empty()) continue;
      part.triangles = std::move(kept);
      part.closed = IsClosed(part);
      mesh.parts.push_back(std::move(part));
    }
  }

 private:
  Eigen::Matrix4d T_root_;
  std::vector<TriangleMesh::Part> parts_raw_;
};

}  // namespace

int TriangleMesh::num_triangles() const {
  int n = 0;
  for (const Part& p : parts) n += static_cast<int>(p.triangles.size());
  return n;
}

Eigen::AlignedBox3d TriangleMesh::Bounds() const {
  Eigen::AlignedBox3d box;
  for (const Part& p : parts) {
    for (const Eigen::Vector3d& v : p.vertices) box.extend(v);
  }
  return box;
}

namespace {

std::string ReadBytes(const std::string& path, size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(max_bytes, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<size_t>(in.gcount()));
  return bytes;
}

// assimp's binary STL: a face count at byte 80 and 50 bytes per face, which
// assimp recognizes when 84 + 50 x count equals the file size in 32-bit
// arithmetic (a count of 2^31 + 1 "fits" 134 bytes). Debian's assimp 5.2.5
// then rejects such a file itself; this check does not rely on it. Empty when
// the file is not such a binary STL or its count is right. For the files of
// an extension assimp does not know (.stl files are read by stl_reader.h).
std::string BinaryStlProblem(const std::string& path, std::uintmax_t file_bytes,
                             const MeshImportOptions& options) {
  if (file_bytes < 84) return "";
  const std::string head = ReadBytes(path, 84);
  if (head.size() < 84) return "";
  uint32_t count = 0;
  std::memcpy(&count, head.data() + 80, sizeof(count));  // little endian, as assimp reads it
  const uint32_t wrapped = count * 50u + 84u;
  if (wrapped != file_bytes) return "";  // assimp reads it as ASCII (or not at all)
  if (84 + 50 * static_cast<std::uintmax_t>(count) != file_bytes) {
    return "binary STL: the face count " + std::to_string(count) +
           " does not match the file size of " + std::to_string(file_bytes) + " bytes";
  }
  if (count > static_cast<uint32_t>(std::max(options.max_triangles, 0))) {
    return std::to_string(count) + " triangles, more than the limit of " +
           std::to_string(options.max_triangles);
  }
  return "";
}

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// "path: problem"
MeshError PathError(const std::string& path, const std::string& problem) {
  return MeshError(path + ": " + problem);
}

// scale and up must describe the file's coordinates
void CheckImportOptions(const std::string& path, const MeshImportOptions& options) {
  if (!(options.scale > 0) || !std::isfinite(options.scale)) {
    throw PathError(path,
                    "scale: expected a positive number, got " + std::to_string(options.scale));
  }
  if (!IsMeshUpAxis(options.up)) {
    throw PathError(path, "up: expected x, y, z, -x, -y or -z, got \"" + options.up + "\"");
  }
}

// the size of the readable, non-empty file at `path`, at most the limit
std::uintmax_t CheckMeshFile(const std::string& path, const MeshImportOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw PathError(path, "no such file");
  if (!std::ifstream(path, std::ios::binary)) throw PathError(path, "cannot open file for reading");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) throw PathError(path, "cannot read the file size: " + ec.message());
  if (bytes == 0) throw PathError(path, "empty file");
  if (bytes > options.max_file_bytes) {
    throw PathError(path, std::to_string(bytes) + " bytes, larger than the maximum of " +
                              std::to_string(options.max_file_bytes >> 20) + " MiB");
  }
  return bytes;
}

// the file's scene as assimp reads it (owned by `importer`)
const aiScene* ReadScene(const std::string& path, std::uintmax_t bytes,
                         const MeshImportOptions& options, Assimp::Importer* importer) {
  // the file's coordinates as stored: `up` and `scale` describe them
  importer->SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
#ifdef AI_CONFIG_IMPORT_COLLADA_IGNORE_UNIT_SIZE
  importer->SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UNIT_SIZE, true);
#endif
  // points and lines are dropped; polygons become triangles
  importer->SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                               aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags =
      aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure;

  // assimp picks its reader by the extension, else by the content: PLY files
  // are read by ply_reader.h, and assimp gets the checked geometry from memory
  const std::string ext = LowerExtension(path);
  const bool known = !ext.empty() && importer->IsExtensionSupported(ext);
  const aiScene* scene = nullptr;
  if (ext == ".ply" || (!known && LooksLikePly(ReadBytes(path, 3)))) {
    std::string ply;
    try {
      ply = NormalizePly(ReadBytes(path, static_cast<size_t>(bytes)), options);
    } catch (const MeshError& e) {
      throw PathError(path, e.what());
    }
    scene = importer->ReadFileFromMemory(ply.data(), ply.size(), flags, "ply");
  } else {
    if (!known) {
      if (const std::string problem = BinaryStlProblem(path, bytes, options); !problem.empty()) {
        throw PathError(path, problem);
      }
    }
    scene = importer->ReadFile(path, flags);
  }
  if (!scene || !scene->mRootNode) {
    throw PathError(path, std::string("cannot read mesh: ") + importer->GetErrorString());
  }
  return scene;
}

// the file's triangles, scaled and rotated to z up: .obj files through
// obj_reader.h, .stl files through stl_reader.h, the other formats through
// assimp
void CollectTriangles(const std::string& path, std::uintmax_t bytes,
                      const MeshImportOptions& options, Collector* collector) {
  const std::string ext = LowerExtension(path);
  if (ext == ".obj" || ext == ".stl") {
    try {
      const std::string content = ReadBytes(path, static_cast<size_t>(bytes));
      collector->Add(ext == ".obj" ? ReadObj(content, options) : ReadStl(content, options));
    } catch (const MeshError& e) {
      throw PathError(path, e.what());
    }
    return;
  }
  Assimp::Importer importer;
  const aiScene* scene = ReadScene(path, bytes, options, &importer);
  collector->Visit(scene, scene->mRootNode, Eigen::Matrix4d::Identity());
}

// the collected triangles, within the limits
TriangleMesh FinishMesh(const std::string& path, const MeshImportOptions& options,
                        Collector&& collector) {
  if (collector.non_finite) throw PathError(path, "non-finite vertex coordinates");
  if (collector.raw_triangles == 0) throw PathError(path, "no triangles (empty geometry)");
  if (collector.raw_triangles > options.max_triangles) {
    throw PathError(path, std::to_string(collector.raw_triangles) +
                              " triangles, more than the limit of " +
                              std::to_string(options.max_triangles));
  }
  collector.Finish();
  TriangleMesh mesh = std::move(collector.mesh);
  if (mesh.parts.empty()) {
    throw PathError(path, "degenerate geometry: all " + std::to_string(collector.raw_triangles) +
                              " triangles have zero area");
  }
  const Eigen::Vector3d size = mesh.Bounds().sizes();
  if (!size.allFinite()) throw PathError(path, "non-finite vertex coordinates");
  if (size.maxCoeff() > options.max_extent) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "mesh is %.6g scenario units across, larger than the limit of %.6g (check "
                  "scale and units)",
                  size.maxCoeff(), options.max_extent);
    throw PathError(path, text);
  }
  return mesh;
}

}  // namespace

bool IsMeshUpAxis(const std::string& up) {
  return up == "x" || up == "y" || up == "z" || up == "-x" || up == "-y" || up == "-z";
}

TriangleMesh ImportMesh(const std::string& path, const MeshImportOptions& options) {
  CheckImportOptions(path, options);
  const std::uintmax_t bytes = CheckMeshFile(path, options);
  Eigen::Matrix4d T_root = Eigen::Matrix4d::Identity();
  T_root.topLeftCorner<3, 3>() = options.scale * UpRotation(options.up);
  Collector collector(T_root);
  CollectTriangles(path, bytes, options, &collector);
  return FinishMesh(path, options, std::move(collector));
}

}  // namespace pathwarp
