// A strict reader of Wavefront OBJ geometry that checks every index and
// count before anything grows with it, for ImportMesh (mesh_import.h).
// assimp 5.2's OBJ reader fills a 16 MiB line buffer for every file, which
// held tests/fuzz/fuzz_mesh_obj to 17 inputs a second, and resolves face
// indices without a limit on the faces' sizes. ImportMesh therefore reads
// .obj files here, not through assimp, and builds the parts as it does from
// assimp's meshes: one part per object or group (`o`, `g`) and material
// (`usemtl`), polygons triangulated, points and lines dropped. Private to sim.
#ifndef PATHWARP_SIM_SRC_OBJ_READER_H_
#define PATHWARP_SIM_SRC_OBJ_READER_H_

#include <string_view>
#include <vector>

#include "mesh_file_part.h"
#include "pathwarp/sim/mesh_import.h"

namespace pathwarp {

// The most vertices of one face (`f` line); a larger face is a MeshError.
inline constexpr int kMaxObjFaceVertices = 1024;

// One mesh of an OBJ file, as assimp makes them: the faces of one object or
// group with one material (named by the `o` or `g` name, "defaultobject"
// before any), and the vertices they use.
using ObjPart = MeshFilePart;

// Reads the OBJ file content `bytes`: `v` (x y z, then optional w or colour
// values), `f` (indices v, v/vt, v//vn or v/vt/vn; negative ones count back
// from the last vertex so far), `o`, `g`, `usemtl`; `vt`, `vn`, `vp`, `l`,
// `p`, `s`, `mtllib`, comments and other keywords are skipped. Polygons are
// triangulated by ear clipping in their plane (a fan when the polygon is not
// simple). Parts without triangles are dropped. Checks, each a MeshError
// without the file name (the caller adds it) and, where one is at fault, with
// its line number: every number (finite as a float), every index (not 0, in
// range of the file's vertices), faces of at most kMaxObjFaceVertices
// vertices, at most 3 x options.max_triangles vertices, at most
// options.max_triangles triangles (a polygon of n vertices counts n - 2; the
// message gives the file's whole count), and at least one face.
std::vector<ObjPart> ReadObj(std::string_view bytes, const MeshImportOptions& options);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_SRC_OBJ_READER_H_
