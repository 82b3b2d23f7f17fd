// A strict reader of PLY files (ASCII, binary little and big endian) that
// checks every count before anything grows with it, for ImportMesh
// (mesh_import.h). assimp 5.2's PLY reader trusts the counts of a file: an
// element count or a face's list length of 4 billion makes it allocate that
// many entries (found by tests/fuzz/fuzz_mesh_ply), and a header without
// end_header makes it loop forever. ImportMesh therefore reads PLY files
// here and hands assimp the same geometry as a canonical PLY text whose
// counts are right (assimp still triangulates the polygons, as for the other
// formats). Private to sim.
#ifndef PATHWARP_SIM_SRC_PLY_READER_H_
#define PATHWARP_SIM_SRC_PLY_READER_H_

#include <string>

#include "pathwarp/sim/mesh_import.h"

namespace pathwarp {

// The most bytes of a PLY header (everything up to end_header).
inline constexpr size_t kMaxPlyHeaderBytes = 64 << 10;

// True when `bytes` starts with "ply" (any case), assimp's test for a PLY
// file.
bool LooksLikePly(const std::string& bytes);

// Reads the PLY file content `bytes` and returns its vertices (element
// vertex: x, y, z) and faces (element face: list vertex_indices or
// vertex_index) as an ASCII PLY with just those. Other elements and
// properties are read, checked and dropped. Checks, each a problem for
// MeshError (without the file name, which the caller adds): the header
// (format, types, names; at most kMaxPlyHeaderBytes), every element count
// against the bytes left in the file (ASCII: two bytes per value at least;
// binary: the sizes of the properties) and the limits (at most
// options.max_triangles faces, counting a polygon of n vertices as n - 2
// triangles, and 3 x options.max_triangles vertices), every list length
// against the values left, every value (a number of the property's type),
// every vertex index (in range) and coordinate (finite as a float).
std::string NormalizePly(const std::string& bytes, const MeshImportOptions& options);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_SRC_PLY_READER_H_
