// STL files are read by our own reader (sim/src/stl_reader.h), not by assimp
// (whose STL reader leaks its meshes on malformed files). The same bytes
// under an extension assimp does not know are read by assimp's STL reader,
// which finds the format by the content: both must give the same parts.
// Malformed files are one clear MeshError naming the file and the line or
// facet at fault.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "pathwarp/sim/mesh_import.h"
#include "sim/mesh_compare.h"
#include "sim/mesh_files.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

using testing::ExpectMeshError;
using testing::ExpectSameAsAssimp;
using testing::TempDir;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// a binary STL's bytes with a header that starts with "solid": assimp finds
// STL by that word in the content, and both readers must still take the file
// for binary (its size is 84 + 50 x its face count)
std::string WithSolidHeader(std::string binary) {
  const std::string header = "solid binary, header text only";
  binary.replace(0, header.size(), header);
  return binary;
}

const char* kTriangle =
    "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n"
    " endloop\nendfacet\n";

TEST(StlReaderTest, MatchesAssimp) {
  const std::string seeds = std::string(PATHWARP_SOURCE_DIR) + "/tests/fuzz/corpus/mesh_stl/";
  for (const std::string name : {"box_ascii", "tet_ascii"}) {
    ExpectSameAsAssimp(ReadFile(seeds + name + ".stl"), name, ".stl");
  }
  for (const std::string name : {"box_binary", "tet_binary"}) {
    ExpectSameAsAssimp(WithSolidHeader(ReadFile(seeds + name + ".stl")), name, ".stl");
  }
  // the dock of tt-dock-collision, both ways
  TempDir dir;
  const std::string binary = (dir.path() / "dock.stl").string();
  testing::WriteBinaryStl(testing::DockMesh(12), binary);
  ExpectSameAsAssimp(WithSolidHeader(ReadFile(binary)), "dock_binary", ".stl");
  const std::string ascii = (dir.path() / "dock_ascii.stl").string();
  testing::WriteAsciiStl(testing::DockMesh(12), ascii);
  ExpectSameAsAssimp(ReadFile(ascii), "dock_ascii", ".stl");
  // two solids, the first unnamed, the second of a two-word name (assimp
  // keeps the first word); facets without outer loop; no endsolid at the end;
  // tabs, CR LF line ends, trailing NUL padding
  const std::string solids = std::string("solid\n") + kTriangle + "endsolid\n" +
                             "solid second part\r\n\tfacet normal 0 0 1\r\n\tvertex 0 0 1\r\n"
                             "\tvertex 1 0 1\r\n\tvertex 0 1 1\r\n\tendfacet\r\n" +
                             std::string(4, '\0');
  ExpectSameAsAssimp(solids, "solids", ".stl");
}

TEST(StlReaderTest, PartsAndWinding) {
  TempDir dir;
  const std::string text = std::string("solid first\n") + kTriangle + "endsolid first\nsolid\n" +
                           kTriangle + "endsolid\n";
  const TriangleMesh mesh = ImportMesh(dir.Write("two.stl", text));
  ASSERT_EQ(mesh.parts.size(), 2u);
  EXPECT_EQ(mesh.parts[0].name, "first");
  EXPECT_EQ(mesh.parts[1].name, "");
  for (const TriangleMesh::Part& part : mesh.parts) {
    ASSERT_EQ(part.triangles.size(), 1u);
    const auto& t = part.triangles[0];
    const Eigen::Vector3d n = (part.vertices[t[1]] - part.vertices[t[0]])
                                  .cross(part.vertices[t[2]] - part.vertices[t[0]]);
    EXPECT_GT(n.z(), 0);  // the file's winding: counter-clockwise seen from +z
    EXPECT_FALSE(part.closed);
  }
  // a binary tetrahedron: one unnamed part, welded to 4 vertices, closed
  const TriangleMesh tet =
      ImportMesh(std::string(PATHWARP_SOURCE_DIR) + "/tests/fuzz/corpus/mesh_stl/tet_binary.stl");
  ASSERT_EQ(tet.parts.size(), 1u);
  EXPECT_EQ(tet.parts[0].name, "");
  EXPECT_EQ(tet.parts[0].vertices.size(), 4u);
  EXPECT_EQ(tet.parts[0].triangles.size(), 4u);
  EXPECT_TRUE(tet.parts[0].closed);
}

// a binary STL of the given facets (each 3 vertices)
std::string BinaryStl(const std::vector<std::array<float, 9>>& facets) {
  std::string data(80, '\0');
  const uint32_t count = static_cast<uint32_t>(facets.size());
  data.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : facets) {
    data.append(12, '\0');  // the normal
    data.append(reinterpret_cast<const char*>(f.data()), sizeof(float) * 9);
    data.append(2, '\0');
  }
  return data;
}

TEST(StlReaderTest, MalformedFilesAreClearErrors) {
  TempDir dir;
  struct Case {
    std::string name, content, message;
    int max_triangles = 1000;
  };
  const std::string head = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Case> cases = {
      {"short", "this is not a mesh",
       "cannot read mesh: not an STL file: shorter than a binary STL's 84 bytes, and an ASCII "
       "STL starts with \"solid\""},
      {"garbage", std::string(100, 'x'),
       "not an STL file: a binary STL of 2021161080 faces (the count at byte 80) has "
       "101058054084 bytes, this file 100, and an ASCII STL starts with \"solid\""},
      {"two_vertices", head + "endloop\nendfacet\nendsolid\n",
       "STL line 6: expected \"vertex\" (3 of the facet's 3), got \"endloop\""},
      {"four_vertices", head + "vertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\n",
       "STL line 7: expected \"endloop\" after the facet's 3 vertices, got \"vertex\""},
      {"typo", head + "verteh 0 1 0\nendloop\nendfacet\n",
       "STL line 6: expected \"vertex\" (3 of the facet's 3), got \"verteh\""},
      {"nan", head + "vertex 0 nan 0\nendloop\nendfacet\n",
       "STL line 6: \"nan\", not a finite float"},
      {"huge", head + "vertex 0 1e39 0\nendloop\nendfacet\n",
       "STL line 6: \"1e39\", not a finite float"},
      {"missing_number", head + "vertex 0 1\n", "expected a number, got the end of the file"},
      {"unfinished", head + "vertex 0 1 0\nendloop\n",
       "expected \"endfacet\", got the end of the file"},
      {"no_normal", "solid x\nfacet 0 0 1\n",
       "STL line 2: expected \"normal\" after \"facet\", got \"0\""},
      {"outer_without_loop", "solid x\nfacet normal 0 0 1\nouter\nvertex 0 0 0\n",
       "STL line 4: expected \"loop\" after \"outer\", got \"vertex\""},
      {"stray_word", "solid x\nvertex 0 0 0\n",
       "STL line 2: expected \"facet\" or \"endsolid\", got \"vertex\""},
      {"after_endsolid", std::string("solid x\n") + kTriangle + "endsolid x\n\ngarbage\n",
       "STL line 11: expected \"solid\" or the end of the file, got \"garbage\""},
      {"too_many_ascii",
       std::string("solid x\n") + kTriangle + kTriangle + kTriangle + "endsolid x\n",
       "3 triangles, more than the limit of 2", 2},
      {"too_many_binary", BinaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 0, 0, 0, 1, 0}}),
       "2 triangles, more than the limit of 1", 1},
      {"binary_nan", BinaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, nan, 0, 0, 1, 0}}),
       "binary STL facet 2: vertex 2 is not finite"},
      // a binary STL whose header starts with "solid", one byte short
      {"binary_short", WithSolidHeader(BinaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}})).substr(0, 133),
       "cannot read mesh: the file starts with \"solid\" but is not text, and a binary STL of 1 "
       "faces (the count at byte 80) has 134 bytes, this file 133"},
      {"empty_solid", "solid x\nendsolid x\n", "no triangles (empty geometry)"},
  };
  for (const Case& c : cases) {
    MeshImportOptions options;
    options.max_triangles = c.max_triangles;
    ExpectMeshError(dir.Write(c.name + ".stl", c.content), c.message, options);
  }
}

// the fuzz seed on which assimp's STL reader leaked (a typo in a vertex
// keyword): now an error that names the line, and nothing leaks (the leak
// check of the sanitizer build runs on this test)
TEST(StlReaderTest, TheSeedThatLeakedInAssimpIsAClearError) {
  ExpectMeshError(
      std::string(PATHWARP_SOURCE_DIR) + "/tests/fuzz/corpus/mesh_stl/regress-assimp-leak.stl",
      "STL line 13: expected \"vertex\" (3 of the facet's 3), got \"verteh\"");
}

}  // namespace
}  // namespace pathwarp
