// Fuzz target: mesh import and the footprint (rasterization, tracing,
// simplification). PATHWARP_FUZZ_MESH_EXTENSION selects the reader: ".obj"
// our OBJ reader, ".ply" our PLY reader then assimp, ".stl" our STL reader. Any input
// either imports or is rejected with MeshError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/sim/mesh_footprint.h"
#include "pathwarp/sim/mesh_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = pathwarp::fuzz::WriteInput(data, size, PATHWARP_FUZZ_MESH_EXTENSION);
  pathwarp::MeshImportOptions import;
  import.max_triangles = 20000;  // the fuzzer's budget per input
  import.max_extent = 1000;
  pathwarp::TriangleMesh mesh;
  try {
    mesh = pathwarp::ImportMesh(path, import);
  } catch (const pathwarp::MeshError&) {
    return 0;
  }
  pathwarp::FootprintOptions footprint;
  footprint.z_min = 0.1;
  footprint.z_max = 2;
  footprint.cell = 0.5;
  footprint.max_cells = 40000;
  for (const pathwarp::Polygon& p : pathwarp::MeshFootprint(mesh, footprint)) {
    // the footprint promises simple polygons
    if (!pathwarp::ValidatePolygon(p).empty()) __builtin_trap();
  }
  return 0;
}
