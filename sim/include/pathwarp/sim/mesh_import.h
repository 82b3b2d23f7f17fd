// Triangle meshes read from files (OBJ, STL ASCII and binary, PLY, glTF/GLB,
// COLLADA and the other formats assimp reads), in scenario length units with
// z up. OBJ, STL and PLY files are read by strict readers of our own, which
// check every count before anything grows with it (PLY's geometry then goes
// to assimp from memory); the other formats by assimp.
//
// The importer lives in sim rather than tools because the MuJoCo model
// generator (mjcf_builder.h) builds the environment and the vehicles' visual
// bodies from the scenario alone, and dependencies point tools -> sim.
#ifndef PATHWARP_SIM_MESH_IMPORT_H_
#define PATHWARP_SIM_MESH_IMPORT_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace pathwarp {

// A plain triangle mesh, split into the parts of the file (one per mesh
// instance in the file's node tree: OBJ objects and groups, glTF primitives,
// COLLADA geometries).
struct TriangleMesh {
  struct Part {
    std::string name;                           // node name (may be empty)
    std::vector<Eigen::Vector3d> vertices;      // welded: no two are equal
    std::vector<std::array<int, 3>> triangles;  // indices into vertices, file's winding
    // every edge is shared by exactly two triangles (a closed surface)
    bool closed = false;
  };
  std::vector<Part> parts;  // only parts with at least one triangle of nonzero area

  int num_triangles() const;
  // bounding box of all vertices (empty when there are none)
  Eigen::AlignedBox3d Bounds() const;
};

struct MeshImportOptions {
  double scale = 1;      // file units -> scenario units, > 0
  std::string up = "z";  // the file's up axis: x, y, z, -x, -y or -z; mapped to +z
  // rejections: more triangles than this, or a bounding box larger than this
  // in any direction (scenario units; infinity: no limit)
  int max_triangles = 1000000;
  // files larger than this are rejected before they are read (bytes; 256 MiB)
  std::uintmax_t max_file_bytes = std::uintmax_t{256} << 20;
  double max_extent = std::numeric_limits<double>::infinity();
};

// A mesh file that cannot be used: missing, unreadable, malformed, empty,
// degenerate (every triangle of zero area) or beyond the options' limits.
// what() names the file and the problem.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// True when `up` is one of x, y, z, -x, -y, -z.
bool IsMeshUpAxis(const std::string& up);

// Reads `path`: applies the node transforms of the file, then the rotation
// taking `up` to +z (x, y keep their handedness: y up maps (x, y, z) to
// (x, -z, y)), then `scale`. Coordinates are not re-centred: the mesh's
// origin is the scenario's origin. COLLADA's <up_axis> is ignored (`up`
// describes the coordinates as stored); assimp does apply COLLADA's <unit>
// (its coordinates arrive in metres, so `scale` converts metres). Vertices are welded by exact
// position; triangles of zero area are dropped. Throws MeshError.
TriangleMesh ImportMesh(const std::string& path, const MeshImportOptions& options = {});

}  // namespace pathwarp

#endif  // PATHWARP_SIM_MESH_IMPORT_H_
