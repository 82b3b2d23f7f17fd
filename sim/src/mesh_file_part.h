// One part of a mesh file as our own readers make it (obj_reader.h,
// stl_reader.h), in the file's coordinates, before ImportMesh maps, welds and
// checks it (mesh_import.cc). Private to sim.
#ifndef PATHWARP_SIM_SRC_MESH_FILE_PART_H_
#define PATHWARP_SIM_SRC_MESH_FILE_PART_H_

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace pathwarp {

// The triangles of one object, group or solid of a file, and the vertices
// they use, as assimp would make its mesh.
struct MeshFilePart {
  std::string name;                           // the part's name in the file ("" when none)
  std::vector<Eigen::Vector3d> vertices;      // the file's coordinates, rounded to float
  std::vector<std::array<int, 3>> triangles;  // indices into vertices, the file's winding
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_SRC_MESH_FILE_PART_H_
