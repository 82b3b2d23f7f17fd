// A strict reader of STL files, binary and ASCII, that checks every count
// and number before anything grows with it, for ImportMesh (mesh_import.h).
// assimp 5.2's STL reader leaks its meshes on malformed ASCII files (2.4 KB
// each, found by tests/fuzz/fuzz_mesh_stl) and builds an importer for every
// file; ImportMesh therefore reads .stl files here, not through assimp, and
// makes the parts as assimp does: one part per ASCII `solid` (named by the
// first word after it), one unnamed part for a binary file, three vertices
// per facet (ImportMesh welds them), the file's winding. Private to sim.
#ifndef PATHWARP_SIM_SRC_STL_READER_H_
#define PATHWARP_SIM_SRC_STL_READER_H_

#include <string_view>
#include <vector>

#include "mesh_file_part.h"
#include "pathwarp/sim/mesh_import.h"

namespace pathwarp {

// Reads the STL file content `bytes`. Binary, as assimp decides it, when the
// file holds 84 + 50 x n bytes for the face count n at byte 80 (little
// endian; the 80-byte header and each facet's normal and attribute bytes are
// ignored); else ASCII when it starts (after blanks) with `solid` and is
// text (no control character but tabs and line ends in its first 512 bytes,
// NUL padding at the end allowed: binary writers start headers with `solid`
// too):
//   solid [name]
//     facet normal nx ny nz
//       outer loop              (optional, with its endloop)
//         vertex x y z          (exactly three)
//       endloop
//     endfacet
//   endsolid [name]             (optional at the end of the file)
// and any number of solids after it; keywords lower case, as assimp reads
// them. Checks, each a MeshError without the file name (the caller adds it),
// with the line (ASCII) or facet (binary) at fault: every number (finite as a
// float; coordinates rounded to float as assimp stores them), the structure
// above, at most options.max_triangles facets (checked before a binary file's
// facets are read; the message gives the count), a face count that wraps in
// assimp's 32-bit size check (a file assimp would take for binary), and
// nothing but blanks after the last solid.
std::vector<MeshFilePart> ReadStl(std::string_view bytes, const MeshImportOptions& options);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_SRC_STL_READER_H_
