// Mesh import (mesh_import.h) and footprints (mesh_footprint.h) on small
// meshes the tests write themselves: the loading dock of tt-dock-collision.
#include "pathwarp/sim/mesh_import.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/sim/mesh_footprint.h"
#include "sim/mesh_compare.h"
#include "sim/mesh_files.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

using testing::DockMesh;
using testing::DockPolygon;
using testing::ExpectMeshError;
using testing::ExpectSameAsAssimp;
using testing::PartArea;
using testing::SimpleMesh;
using testing::TempDir;

// the band and cell of tt-dock-collision's vehicle (wheel radius 4 in, width 22 in)
FootprintOptions DockBand() {
  FootprintOptions o;
  o.z_min = 0.4;
  o.z_max = 8;
  o.cell = 0.5;
  return o;
}

double TotalArea(const std::vector<Polygon>& polygons) {
  double a = 0;
  for (const Polygon& p : polygons) a += std::abs(SignedArea(p));
  return a;
}

// every footprint polygon valid and counter-clockwise
void ExpectValid(const std::vector<Polygon>& polygons) {
  for (const Polygon& p : polygons) {
    EXPECT_EQ(ValidatePolygon(p), "");
    EXPECT_GT(SignedArea(p), 0);
  }
}

struct Format {
  std::string name;
  std::string file;
  void (*write)(const SimpleMesh&, const std::string&);
};

void WriteGltfAt(const SimpleMesh& m, const std::string& path) {
  testing::WriteGltf(m, path, Eigen::Vector3d::Zero());
}
void WriteColladaAt(const SimpleMesh& m, const std::string& path) {
  testing::WriteCollada(m, path, Eigen::Vector3d::Zero());
}

class MeshFormatTest : public ::testing::TestWithParam<Format> {};

// every format gives the same closed part and the polygon twin's footprint
TEST_P(MeshFormatTest, DockFootprintMatchesThePolygon) {
  TempDir dir;
  const std::string path = (dir.path() / GetParam().file).string();
  GetParam().write(DockMesh(12), path);
  const TriangleMesh mesh = ImportMesh(path);
  ASSERT_EQ(mesh.parts.size(), 1u);
  EXPECT_EQ(mesh.parts[0].vertices.size(), 16u);
  EXPECT_EQ(mesh.num_triangles(), 28);
  EXPECT_TRUE(mesh.parts[0].closed);
  const Eigen::AlignedBox3d box = mesh.Bounds();
  EXPECT_NEAR(box.min().x(), -80, 1e-4);
  EXPECT_NEAR(box.max().z(), 12, 1e-4);

  const std::vector<Polygon> footprint = MeshFootprint(mesh, DockBand());
  ExpectValid(footprint);
  const double twin = std::abs(SignedArea(DockPolygon()));
  const double area = TotalArea(footprint);
  std::printf("[%s] footprint: %zu polygons, area %.2f vs %.2f (%.3f %%)\n",
              GetParam().name.c_str(), footprint.size(), area, twin, 100 * (area - twin) / twin);
  EXPECT_NEAR(area, twin, 0.01 * twin);
  // the bay stays open
  for (const Polygon& p : footprint) {
    EXPECT_FALSE(PointInPolygon(p, {80, -30}));
    EXPECT_FALSE(PointInPolygon(p, {80, 20}));
  }
  bool covered = false;
  for (const Polygon& p : footprint) covered = covered || PointInPolygon(p, {50, -30});
  EXPECT_TRUE(covered);
}

INSTANTIATE_TEST_SUITE_P(
    Formats, MeshFormatTest,
    ::testing::Values(Format{"obj", "dock.obj", testing::WriteObj},
                      Format{"binary_stl", "dock.stl", testing::WriteBinaryStl},
                      Format{"ascii_stl", "dock_ascii.stl", testing::WriteAsciiStl},
                      Format{"ply", "dock.ply", testing::WritePly},
                      Format{"gltf", "dock.gltf", WriteGltfAt},
                      Format{"collada", "dock.dae", WriteColladaAt}),
    [](const ::testing::TestParamInfo<Format>& info) { return info.param.name; });

// node transforms are applied (glTF translation, COLLADA matrix)
TEST(MeshImportTest, NodeTransformsAreApplied) {
  TempDir dir;
  const Eigen::Vector3d shift(10, -5, 0);
  const SimpleMesh moved = testing::Transformed(
      DockMesh(12), [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v - shift; });
  const std::string gltf = (dir.path() / "dock.gltf").string();
  const std::string dae = (dir.path() / "dock.dae").string();
  testing::WriteGltf(moved, gltf, shift);
  testing::WriteCollada(moved, dae, shift);
  for (const std::string& path : {gltf, dae}) {
    const Eigen::AlignedBox3d box = ImportMesh(path).Bounds();
    EXPECT_NEAR(box.min().x(), -80, 1e-4) << path;
    EXPECT_NEAR(box.min().y(), -60, 1e-4) << path;
    EXPECT_NEAR(box.max().x(), 220, 1e-4) << path;
  }
}

// scale and up axis: a dock stored in metres, y up (as glTF has it), or
// upside down, comes back as the same dock in inches, z up
TEST(MeshImportTest, ScaleAndUpAxis) {
  TempDir dir;
  const double m_per_inch = 0.0254;
  struct Case {
    std::string up;
    Eigen::Vector3d (*to_file)(const Eigen::Vector3d&);  // z-up inch -> file (before scale)
  };
  const Case cases[] = {
      {"z", [](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v; }},
      {"y",
       [](const Eigen::Vector3d& v) -> Eigen::Vector3d {
         return {v.x(), v.z(), -v.y()};
       }},
      {"-y",
       [](const Eigen::Vector3d& v) -> Eigen::Vector3d {
         return {v.x(), -v.z(), v.y()};
       }},
      {"x",
       [](const Eigen::Vector3d& v) -> Eigen::Vector3d {
         return {v.z(), v.y(), -v.x()};
       }},
      {"-x",
       [](const Eigen::Vector3d& v) -> Eigen::Vector3d {
         return {-v.z(), v.y(), v.x()};
       }},
      {"-z",
       [](const Eigen::Vector3d& v) -> Eigen::Vector3d {
         return {v.x(), -v.y(), -v.z()};
       }},
  };
  const double twin = std::abs(SignedArea(DockPolygon()));
  for (const Case& c : cases) {
    const SimpleMesh file = testing::Transformed(
        DockMesh(12),
        [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return c.to_file(v) * m_per_inch; });
    const std::string path = (dir.path() / ("dock_" + c.up + ".obj")).string();
    testing::WriteObj(file, path);
    MeshImportOptions opt;
    opt.scale = 1 / m_per_inch;
    opt.up = c.up;
    const TriangleMesh mesh = ImportMesh(path, opt);
    const Eigen::AlignedBox3d box = mesh.Bounds();
    EXPECT_NEAR(box.min().z(), 0, 1e-4) << c.up;
    EXPECT_NEAR(box.max().z(), 12, 1e-4) << c.up;
    EXPECT_NEAR(box.min().x(), -80, 1e-4) << c.up;
    EXPECT_NEAR(box.max().y(), -14, 1e-4) << c.up;
    EXPECT_TRUE(mesh.parts[0].closed);
    const std::vector<Polygon> footprint = MeshFootprint(mesh, DockBand());
    ExpectValid(footprint);
    EXPECT_NEAR(TotalArea(footprint), twin, 0.01 * twin) << c.up;
  }
}

// a dock rotated off the grid: area within 3 %, outlines simplified
TEST(MeshFootprintTest, RotatedDockIsCloseToThePolygon) {
  const double a = 30 * kPi / 180;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const SimpleMesh m = testing::Transformed(
      DockMesh(12), [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return R * v; });
  TempDir dir;
  const std::string path = (dir.path() / "dock.ply").string();
  testing::WritePly(m, path);
  const std::vector<Polygon> footprint = MeshFootprint(ImportMesh(path), DockBand());
  ExpectValid(footprint);
  const double twin = std::abs(SignedArea(DockPolygon()));
  size_t vertices = 0;
  for (const Polygon& p : footprint) vertices += p.size();
  std::printf("rotated dock: %zu polygons, %zu vertices, area error %.3f %%\n", footprint.size(),
              vertices, 100 * (TotalArea(footprint) - twin) / twin);
  EXPECT_NEAR(TotalArea(footprint), twin, 0.03 * twin);
  EXPECT_LT(vertices, 60u);
}

// geometry outside the band is not an obstacle; a tall wall is; a ring
// (a yard fence) becomes simple polygons with the yard left free
TEST(MeshFootprintTest, BandAndHoles) {
  TempDir dir;
  const FootprintOptions band = DockBand();
  // a slab below the band and a roof above it
  SimpleMesh low = DockMesh(0.2);
  SimpleMesh roof = testing::Transformed(
      DockMesh(2),
      [](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v + Eigen::Vector3d(0, 0, 10); });
  testing::WriteObj(low, (dir.path() / "low.obj").string());
  testing::WriteObj(roof, (dir.path() / "roof.obj").string());
  EXPECT_TRUE(MeshFootprint(ImportMesh((dir.path() / "low.obj").string()), band).empty());
  EXPECT_TRUE(MeshFootprint(ImportMesh((dir.path() / "roof.obj").string()), band).empty());
  // a wall much taller than the band: its cross-section counts
  SimpleMesh tall = DockMesh(500);
  testing::WriteObj(tall, (dir.path() / "tall.obj").string());
  EXPECT_NEAR(TotalArea(MeshFootprint(ImportMesh((dir.path() / "tall.obj").string()), band)),
              std::abs(SignedArea(DockPolygon())), 1e-6);

  // a square fence 100 x 100, 4 thick: outer box minus inner box, as two shells
  SimpleMesh ring;
  const auto add_box = [&ring](double lo, double hi, bool inward) {
    const int base = static_cast<int>(ring.vertices.size());
    for (int k = 0; k < 8; ++k) {
      ring.vertices.emplace_back((k & 1) ? hi : lo, (k & 2) ? hi : lo, (k & 4) ? 20.0 : 0.0);
    }
    const std::array<int, 3> faces[] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                        {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                        {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (auto f : faces) {
      if (inward) std::swap(f[1], f[2]);
      ring.triangles.push_back({base + f[0], base + f[1], base + f[2]});
    }
  };
  add_box(0, 100, false);
  add_box(4, 96, true);
  const std::string path = (dir.path() / "fence.stl").string();
  testing::WriteBinaryStl(ring, path);
  const std::vector<Polygon> fence = MeshFootprint(ImportMesh(path), band);
  ExpectValid(fence);
  EXPECT_GE(fence.size(), 2u);
  EXPECT_NEAR(TotalArea(fence), 100 * 100 - 92 * 92, 1e-6);
  for (const Polygon& p : fence) EXPECT_FALSE(PointInPolygon(p, {50, 50}));
}

// bad meshes: one clear MeshError naming the file, no crash
TEST(MeshImportTest, BadMeshesAreClearErrors) {
  TempDir dir;
  ExpectMeshError((dir.path() / "missing.obj").string(), "no such file");
  ExpectMeshError(dir.Write("empty.obj", ""), "empty file");
  ExpectMeshError(dir.Write("garbage.stl", "this is not a mesh"), "cannot read mesh");
  // assimp's PLY reader never returned on a header without end_header (found by fuzzing)
  ExpectMeshError(dir.Write("noend.ply",
                            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                            "end_head\n0\n1\n2\n"),
                  "PLY header line 5: unknown keyword \"end_head\"");
  ExpectMeshError(dir.Write("short.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
                  "PLY header without an end_header line");
  // a PLY on which assimp's triangulation failed an internal assertion (found
  // by fuzzing): its face list holds words, which the PLY reader rejects
  const std::string assert_ply =
      std::string(PATHWARP_SOURCE_DIR) + "/tests/fuzz/corpus/mesh_ply/regress-assimp-assert.ply";
  ExpectMeshError(assert_ply, "PLY element face 7, vertex_indices: expected an integer int");
  ExpectMeshError(dir.Write("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "contains no faces");
  ExpectMeshError(dir.Write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n"),
                  "degenerate geometry: all 2 triangles have zero area");
  const std::string dock = (dir.path() / "dock.obj").string();
  testing::WriteObj(DockMesh(12), dock);
  MeshImportOptions small;
  small.max_triangles = 20;
  ExpectMeshError(dock, "28 triangles, more than the limit of 20", small);
  MeshImportOptions huge;
  huge.scale = 1000;
  huge.max_extent = 39370;  // 1 km in inches
  ExpectMeshError(dock, "larger than the limit", huge);
  MeshImportOptions bad_up;
  bad_up.up = "w";
  ExpectMeshError(dock, "up: expected x, y, z, -x, -y or -z", bad_up);
  MeshImportOptions bad_scale;
  bad_scale.scale = 0;
  ExpectMeshError(dock, "scale: expected a positive number", bad_scale);
}

// PLY files are read by our own reader (sim/src/ply_reader.h), which checks
// every count before anything grows with it (assimp allocates by the counts)
const char* kPlyBoxHeader =
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
const char* kPlyBoxBody = "0 0 0\n2 0 0\n2 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

TEST(MeshImportTest, PlyCountsAreChecked) {
  TempDir dir;
  const auto expect_error = [&dir](const std::string& text, const std::string& problem) {
    const std::string path = dir.Write("bad.ply", text);
    try {
      ImportMesh(path);
      ADD_FAILURE() << "no error for " << text;
    } catch (const MeshError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(problem), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    }
  };
  const std::string ascii = std::string("ply\nformat ascii 1.0\n");
  // the fine file first
  EXPECT_EQ(ImportMesh(dir.Write("box.ply", ascii + kPlyBoxHeader + kPlyBoxBody)).num_triangles(),
            2);
  // an element count the file cannot hold (assimp: an allocation of that many)
  expect_error(ascii + "element color 2000000000\nproperty uchar red\n" + kPlyBoxHeader + "255\n" +
                   kPlyBoxBody,
               "PLY element color: 2000000000 declared, more than the rest of the file can hold");
  expect_error(ascii + "element vertex 2000000000\nproperty float x\nproperty float y\n" +
                   "property float z\nend_header\n0 0 0\n",
               "PLY element vertex: 2000000000 vertices, more than the limit of 3000000 (3 x "
               "the limit of 1000000 triangles)");
  // a face whose list length is 4 billion (found by fuzzing: assimp asked for 33 GB)
  expect_error(ascii + kPlyBoxHeader + "0 0 0\n2 0 0\n2 1 0\n0 1 0\n4294967295 0 1 2\n",
               "expected an integer uchar (0 to 255), got \"4294967295\"");
  expect_error(ascii +
                   "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 2\nproperty list uint int vertex_indices\nend_header\n"
                   "0 0 0\n2 0 0\n2 1 0\n0 1 0\n4000000000 0 1 2\n3 0 2 3\n",
               "PLY element face 0, vertex_indices: a list of 4000000000 values, more than the "
               "rest of the file holds");
  // the mesh-size limit, before reading the body
  MeshImportOptions small;
  small.max_triangles = 1;
  try {
    ImportMesh(dir.Write("two.ply", ascii + "element vertex 3\nproperty float x\nproperty float y\n"
                                            "property float z\nelement face 2\nproperty list uchar "
                                            "int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                                            "3 0 1 2\n3 0 2 1\n"),
               small);
    ADD_FAILURE() << "no error";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("2 faces, more than the limit of 1 triangles"),
              std::string::npos)
        << e.what();
  }
  expect_error(ascii + kPlyBoxHeader + "0 0 0\n2 0 0\n2 1 0\n0 1 0\n3 0 1 2\n3 0 2 4\n",
               "PLY element face 1, vertex_indices: vertex index 4 out of range (4 vertices)");
  expect_error(ascii + kPlyBoxHeader + "0 0 0\n2 0 0\n2 1 0\n0 1 1e39\n3 0 1 2\n3 0 2 3\n",
               "PLY element vertex 3, z: 1e+39, not a finite float");
  expect_error(ascii + kPlyBoxHeader + "0 0 0\n2 0 0\n2 1 0\n0 1 0\n3 0 1 2\n3 0\n",
               "PLY element face 1, vertex_indices: a list of 3 values, more than the rest of the "
               "file holds");
  expect_error(ascii + kPlyBoxHeader + "0 0 0\n2 0 0\n2 1 0\n0 1 0\n3 0 1 2\n",
               "PLY element face 1, vertex_indices: the file ends before this value");
  expect_error(ascii + "element vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
               "PLY element vertex: no scalar property z");
  expect_error(ascii + "element vertex 1\nproperty lst float x\nend_header\n",
               "PLY header line 4: expected \"property TYPE NAME\"");
  expect_error(ascii + "element vertex 1\nproperty float128 x\nend_header\n",
               "PLY header line 4: unknown type");
  expect_error(ascii + "element vertex -1\nend_header\n", "PLY header line 3: expected");
  expect_error("ply\nformat ascii 2.0\nend_header\n", "PLY header line 2: expected \"format");
  expect_error("plyx\nformat ascii 1.0\nend_header\n", "PLY header line 1: expected \"ply\"");
  expect_error(ascii + "end_header\n", "no triangles (empty geometry)");
  // binary: the counts against the bytes
  expect_error(
      std::string("ply\nformat binary_little_endian 1.0\n") + kPlyBoxHeader + std::string(47, '\0'),
      "PLY element vertex: 4 declared, more than the rest of the file can hold");
}

// equal positions weld into one vertex (0 and -0 are equal), numbered in the
// order of their first appearance in the file; a coordinate that is not
// finite after the scale is rejected, not welded
TEST(MeshImportTest, WeldsInOrderOfFirstAppearance) {
  TempDir dir;
  const TriangleMesh mesh =
      ImportMesh(dir.Write("weld.obj",
                           "v 2 0 0\nv 0 0 0\nv 0 1 0\nv -0 0 0\nv 2 0 -0\nv 0 -1 0\n"
                           "f 1 2 3\nf 5 6 4\n"));
  ASSERT_EQ(mesh.parts.size(), 1u);
  const TriangleMesh::Part& part = mesh.parts[0];
  ASSERT_EQ(part.vertices.size(), 4u);
  EXPECT_EQ(part.vertices[0], Eigen::Vector3d(2, 0, 0));
  EXPECT_EQ(part.vertices[1], Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(part.vertices[2], Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(part.vertices[3], Eigen::Vector3d(0, -1, 0));
  ASSERT_EQ(part.triangles.size(), 2u);
  EXPECT_EQ(part.triangles[0], (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(part.triangles[1], (std::array<int, 3>{0, 3, 1}));

  // finite in the file, infinite once scaled
  MeshImportOptions overflow;
  overflow.scale = 1e300;
  ExpectMeshError(dir.Write("far.obj", "v 0 0 0\nv 1e30 0 0\nv 0 1 0\nf 1 2 3\n"),
                  "non-finite vertex coordinates", overflow);
}

// a binary PLY (either byte order) imports like its ASCII twin, whatever the
// order of its properties; quads are triangulated
TEST(MeshImportTest, BinaryPlyMatchesAscii) {
  TempDir dir;
  const auto binary = [](bool big) {
    std::string out = std::string("ply\nformat binary_") + (big ? "big" : "little") +
                      "_endian 1.0\nelement vertex 4\nproperty double z\nproperty float y\n"
                      "property float x\nelement face 1\nproperty list uchar uint "
                      "vertex_indices\nend_header\n";
    const auto put = [&out, big](auto value) {
      char b[sizeof(value)];
      std::memcpy(b, &value, sizeof(value));
      if (big) std::reverse(b, b + sizeof(value));
      out.append(b, sizeof(value));
    };
    const double xyz[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0.5}, {0, 1, 0.5}};
    for (const auto& v : xyz) {
      put(v[2]);
      put(static_cast<float>(v[1]));
      put(static_cast<float>(v[0]));
    }
    put(uint8_t{4});
    for (const uint32_t i : {0u, 1u, 2u, 3u}) put(i);
    return out;
  };
  const TriangleMesh ascii =
      ImportMesh(dir.Write("a.ply",
                           "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\nproperty "
                           "list uchar int vertex_indices\nend_header\n0 0 0\n2 0 0\n"
                           "2 1 0.5\n0 1 0.5\n4 0 1 2 3\n"));
  ASSERT_EQ(ascii.num_triangles(), 2);
  for (const bool big : {false, true}) {
    const TriangleMesh mesh = ImportMesh(dir.Write(big ? "be.ply" : "le.ply", binary(big)));
    ASSERT_EQ(mesh.num_triangles(), 2) << big;
    EXPECT_TRUE(mesh.Bounds().min().isApprox(ascii.Bounds().min())) << big;
    EXPECT_TRUE(mesh.Bounds().max().isApprox(Eigen::Vector3d(2, 1, 0.5))) << big;
  }
}

// a binary STL whose face count wraps around in assimp's 32-bit size check
// (2^31 + 1 faces "fit" 134 bytes): rejected before assimp allocates by it
TEST(MeshImportTest, BinaryStlCountMustMatchTheSize) {
  TempDir dir;
  std::string stl(134, '\0');
  const uint32_t count = (1u << 31) + 1;
  std::memcpy(stl.data() + 80, &count, sizeof(count));
  ExpectMeshError(
      dir.Write("wrap.stl", stl),
      "binary STL: the face count 2147483649 does not match the file size of 134 bytes");
}

// OBJ files are read by our own reader (sim/src/obj_reader.h), not by assimp
// (which fills a 16 MiB buffer per file). The same file under an extension
// assimp does not know is read by assimp's OBJ reader, which finds the format
// by its content: both must give the same parts, vertices and surface.
TEST(MeshImportTest, ObjReaderMatchesAssimp) {
  // objects, groups (a name of two words, an empty one) and materials: one
  // part per object or group and material; faces before any object go to
  // assimp's "defaultobject"; texture and normal indices, negative indices
  const std::string parts =
      "# parts\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\no first\nf 1 2 3\ng two words\n"
      "f 1 3 4\no second\nusemtl red\nf -4 -3 -2\nusemtl blue\nvt 0 0\nvt 1 0\nvn 0 0 1\n"
      "f 1/1/1 3//1 4/2\ng\ns 1\nf 4 3 1\n";
  ExpectSameAsAssimp(parts, "parts");
  // a concave pentagon, a quad off the xy plane; points and lines are
  // dropped; vertices after the face that uses them
  const std::string polygons =
      "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 1 0.5 0\nv 0 2 0\nf 1 2 3 4 5\n"
      "f 6 7 8 9\nl 1 2\np 3\nv 0 0 1\nv 0 3 1\nv 0 3 2\nv 0 0 2\n";
  ExpectSameAsAssimp(polygons, "polygons");
  // the shipped dock and the fuzzer's seeds
  for (const std::string file :
       {"/models/dock.obj", "/tests/fuzz/corpus/mesh_obj/box.obj",
        "/tests/fuzz/corpus/mesh_obj/dock.obj", "/tests/fuzz/corpus/mesh_obj/tet.obj",
        "/tests/fuzz/corpus/mesh_obj/wall.obj"}) {
    std::ifstream in(std::string(PATHWARP_SOURCE_DIR) + file, std::ios::binary);
    ASSERT_TRUE(in) << file;
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ExpectSameAsAssimp(text, std::filesystem::path(file).stem().string());
  }
}

// a polygon is triangulated within its outline: the triangles' areas add up
// to the polygon's, and every triangle keeps the polygon's winding
TEST(MeshImportTest, ObjPolygonsAreTriangulatedInside) {
  TempDir dir;
  // a comb of 4 teeth, 0.5 wide, 2 deep, on a 4 x 1 base, clockwise seen from
  // +z (its normal points to -z)
  const std::vector<Eigen::Vector2d> comb = {
      {0, 0}, {0, 3}, {0.5, 3}, {0.5, 1}, {1, 1}, {1, 3}, {1.5, 3}, {1.5, 1},
      {2, 1}, {2, 3}, {2.5, 3}, {2.5, 1}, {3, 1}, {3, 3}, {3.5, 3}, {3.5, 0}};
  std::string text;
  for (const Eigen::Vector2d& p : comb) {
    text += "v " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " 0\n";
  }
  text += "f";
  for (size_t i = 0; i < comb.size(); ++i) text += std::string(" ") + std::to_string(i + 1);
  text += "\n";
  const TriangleMesh mesh = ImportMesh(dir.Write("comb.obj", text));
  ASSERT_EQ(mesh.parts.size(), 1u);
  const TriangleMesh::Part& part = mesh.parts[0];
  EXPECT_EQ(part.triangles.size(), comb.size() - 2);
  double area = 0;
  for (const auto& t : part.triangles) {
    const Eigen::Vector3d n = (part.vertices[t[1]] - part.vertices[t[0]])
                                  .cross(part.vertices[t[2]] - part.vertices[t[0]]);
    EXPECT_LT(n.z(), 0);  // clockwise, as the file's polygon
    area += n.norm() / 2;
  }
  EXPECT_NEAR(area, 3.5 * 1 + 4 * 0.5 * 2, 1e-12);  // base + teeth: no triangle outside

  // an L in the xz plane, where assimp 5.2's triangulation spans the notch
  // (its triangles add up to 4)
  const TriangleMesh ell = ImportMesh(dir.Write(
      "ell.obj", "v 3 0 0\nv 3 0 2\nv 4 0 2\nv 4 0 1\nv 5 0 1\nv 5 0 0\nf 1 2 3 4 5 6\n"));
  ASSERT_EQ(ell.parts.size(), 1u);
  EXPECT_EQ(ell.parts[0].triangles.size(), 4u);
  EXPECT_NEAR(PartArea(ell.parts[0]), 2 * 1 + 1 * 1, 1e-12);
}

TEST(MeshImportTest, ObjInputIsChecked) {
  TempDir dir;
  const auto expect_error = [&dir](const std::string& text, const std::string& problem,
                                   const MeshImportOptions& options = {}) {
    const std::string path = dir.Write("bad.obj", text);
    try {
      ImportMesh(path, options);
      ADD_FAILURE() << "no error for " << text.substr(0, 200);
    } catch (const MeshError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(problem), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    }
  };
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_EQ(ImportMesh(dir.Write("fine.obj", tri + "f 1 2 3\n")).num_triangles(), 1);
  expect_error(tri + "f 1 2 x\n",
               "OBJ line 4: expected a vertex index (1, 2, ... or -1, -2, "
               "...), got \"x\"");
  expect_error(tri + "f 0 1 2\n", "OBJ line 4: expected a vertex index");
  expect_error(tri + "f 1 2 4\nv 1 1 0\nf 1 2 5\n",
               "OBJ line 6: vertex index 5 out of range (4 vertices)");
  expect_error(tri + "f -1 -2 -4\n",
               "OBJ line 4: vertex index -4 out of range (3 vertices so far)");
  expect_error(tri + "f 1 2 99999999999\n", "OBJ line 4: vertex index 99999999999 out of range");
  expect_error("v 0 0\n", "OBJ line 1: expected \"v X Y Z\" with up to 4 more values, got 2");
  expect_error("v 0 0 zero\n", "OBJ line 1: expected a number, got \"zero\"");
  expect_error("v 0 0 1e39\n", "OBJ line 1: \"1e39\", not a finite float");
  expect_error("v 0 0 nan\n", "OBJ line 1: \"nan\", not a finite float");
  expect_error("v 0 0 0 1 inf\n", "OBJ line 1: \"inf\", not a finite float");
  expect_error(tri + "l 1 2\np 3\n", "contains no faces");
  std::string big_face = "f";
  for (int i = 0; i < 1025; ++i) big_face += " 1";
  expect_error(tri + big_face + "\n",
               "OBJ line 4: a face of 1025 vertices, more than the limit "
               "of 1024");
  // the triangle limit gives the file's whole count; the vertex limit is 3 x it
  MeshImportOptions small;
  small.max_triangles = 2;
  expect_error(tri + "f 1 2 3\nf 1 2 3 1\nf 3 2 1\n", "4 triangles, more than the limit of 2",
               small);
  expect_error(tri + tri + "v 0 0 1\n",
               "OBJ line 7: more than 6 vertices, the limit (3 x the triangle limit of 2)", small);
}

}  // namespace
}  // namespace pathwarp
