// Comparisons of imported meshes for the tests of our own mesh readers
// against assimp's, and the check of a reader's error message
// (tests/sim/mesh_import_test.cc, stl_reader_test.cc).
#ifndef PATHWARP_TESTS_SIM_MESH_COMPARE_H_
#define PATHWARP_TESTS_SIM_MESH_COMPARE_H_

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "pathwarp/sim/mesh_import.h"
#include "tools/temp_dir.h"

namespace pathwarp::testing {

// the part's surface area
inline double PartArea(const TriangleMesh::Part& part) {
  double a = 0;
  for (const auto& t : part.triangles) {
    a += (part.vertices[t[1]] - part.vertices[t[0]])
             .cross(part.vertices[t[2]] - part.vertices[t[0]])
             .norm() /
         2;
  }
  return a;
}

// the sum of the triangles' oriented areas (a vector) and the signed volume
// they enclose with the origin: both change sign when the winding flips
inline Eigen::Vector4d OrientedMoments(const TriangleMesh::Part& part) {
  Eigen::Vector4d m = Eigen::Vector4d::Zero();
  for (const auto& t : part.triangles) {
    const Eigen::Vector3d &a = part.vertices[t[0]], &b = part.vertices[t[1]],
                          &c = part.vertices[t[2]];
    m.head<3>() += (b - a).cross(c - a) / 2;
    m[3] += a.dot(b.cross(c)) / 6;
  }
  return m;
}

// the part's vertices, sorted
inline std::vector<std::array<double, 3>> SortedVertices(const TriangleMesh::Part& part) {
  std::vector<std::array<double, 3>> v;
  for (const Eigen::Vector3d& x : part.vertices) v.push_back({x.x(), x.y(), x.z()});
  std::sort(v.begin(), v.end());
  return v;
}

// `text` read as NAME`ext` (by our reader for that extension) and as NAME.dat
// (an extension assimp does not know: assimp finds the format by the content)
// gives the same parts: names, vertices, triangle count, area, orientation,
// closedness
inline void ExpectSameAsAssimp(const std::string& text, const std::string& name,
                               const std::string& ext = ".obj") {
  TempDir dir;
  const TriangleMesh ours = ImportMesh(dir.Write(name + ext, text));
  const TriangleMesh theirs = ImportMesh(dir.Write(name + ".dat", text));
  ASSERT_EQ(ours.parts.size(), theirs.parts.size()) << name;
  EXPECT_EQ(ours.num_triangles(), theirs.num_triangles()) << name;
  for (size_t i = 0; i < ours.parts.size(); ++i) {
    const TriangleMesh::Part &a = ours.parts[i], &b = theirs.parts[i];
    EXPECT_EQ(a.name, b.name) << name << " part " << i;
    EXPECT_EQ(SortedVertices(a), SortedVertices(b)) << name << " part " << i;
    const double scale = std::max(1.0, PartArea(b));
    EXPECT_NEAR(PartArea(a), PartArea(b), 1e-9 * scale) << name << " " << i;
    const Eigen::Vector4d moments = OrientedMoments(b);
    EXPECT_LE((OrientedMoments(a) - moments).norm(), 1e-9 * std::max(1.0, moments.norm()))
        << name << " " << i;
    EXPECT_EQ(a.closed, b.closed) << name << " part " << i;
  }
}

// ImportMesh(path, options) throws a MeshError of one line that begins with
// "`path`: " and contains `text`
inline void ExpectMeshError(const std::string& path, const std::string& text,
                            const MeshImportOptions& options = {}) {
  try {
    ImportMesh(path, options);
    ADD_FAILURE() << "no error for " << path;
  } catch (const MeshError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(text), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_SIM_MESH_COMPARE_H_
