// Small mesh files written by the tests themselves: the loading dock of
// scenarios/tt-dock-collision.yaml (a U) extruded to a height, in the formats
// assimp reads.
#ifndef PATHWARP_TESTS_SIM_MESH_FILES_H_
#define PATHWARP_TESTS_SIM_MESH_FILES_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"

namespace pathwarp::testing {

struct SimpleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  // outward winding
};

// the dock polygon of tt-dock-collision.yaml (inch)
inline Polygon DockPolygon() {
  return {{-80, -60}, {220, -60}, {220, -14}, {97, -14},
          {97, -42},  {63, -42},  {63, -14},  {-80, -14}};
}

// DockPolygon extruded from z = 0 to `height`, one closed part
inline SimpleMesh DockMesh(double height) {
  const Polygon u = DockPolygon();
  const int n = static_cast<int>(u.size());
  const std::array<int, 3> caps[] = {{0, 1, 4}, {1, 2, 3}, {1, 3, 4},
                                     {0, 4, 5}, {0, 5, 6}, {0, 6, 7}};
  SimpleMesh m;
  for (const double z : {0.0, height}) {
    for (const Eigen::Vector2d& p : u) m.vertices.emplace_back(p.x(), p.y(), z);
  }
  for (const auto& c : caps) {
    m.triangles.push_back({c[0] + n, c[1] + n, c[2] + n});
    m.triangles.push_back({c[0], c[2], c[1]});
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({i, j, j + n});
    m.triangles.push_back({i, j + n, i + n});
  }
  return m;
}

// every vertex mapped by f
template <typename F>
SimpleMesh Transformed(SimpleMesh m, F f) {
  for (Eigen::Vector3d& v : m.vertices) v = f(v);
  return m;
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline void WriteObj(const SimpleMesh& m, const std::string& path) {
  std::ostringstream s;
  s.precision(17);
  s << "o dock\n";
  for (const auto& v : m.vertices) s << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) {
    s << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  }
  WriteText(path, s.str());
}

inline Eigen::Vector3d Normal(const SimpleMesh& m, const std::array<int, 3>& t) {
  const Eigen::Vector3d n =
      (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
  return n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : n;
}

inline void WriteAsciiStl(const SimpleMesh& m, const std::string& path) {
  std::ostringstream s;
  s.precision(17);
  s << "solid dock\n";
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d n = Normal(m, t);
    s << " facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n  outer loop\n";
    for (const int i : t) {
      s << "   vertex " << m.vertices[i].x() << " " << m.vertices[i].y() << " " << m.vertices[i].z()
        << "\n";
    }
    s << "  endloop\n endfacet\n";
  }
  s << "endsolid dock\n";
  WriteText(path, s.str());
}

inline void WriteBinaryStl(const SimpleMesh& m, const std::string& path) {
  std::string data(80, '\0');
  const auto put_u32 = [&data](uint32_t v) { data.append(reinterpret_cast<char*>(&v), 4); };
  const auto put_f32 = [&data](double v) {
    const float f = static_cast<float>(v);
    data.append(reinterpret_cast<const char*>(&f), 4);
  };
  put_u32(static_cast<uint32_t>(m.triangles.size()));
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d n = Normal(m, t);
    for (int k = 0; k < 3; ++k) put_f32(n[k]);
    for (const int i : t) {
      for (int k = 0; k < 3; ++k) put_f32(m.vertices[i][k]);
    }
    data.append(2, '\0');
  }
  WriteText(path, data);
}

inline void WritePly(const SimpleMesh& m, const std::string& path) {
  std::ostringstream s;
  s.precision(17);
  s << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size()
    << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
    << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices) s << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) s << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  WriteText(path, s.str());
}

inline std::string Base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8) | uint8_t(in[i + 2]);
    for (const int shift : {18, 12, 6, 0}) out += k[(v >> shift) & 63];
  }
  if (i + 1 == in.size()) {
    const uint32_t v = uint8_t(in[i]) << 16;
    out += std::string{k[(v >> 18) & 63], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const uint32_t v = (uint8_t(in[i]) << 16) | (uint8_t(in[i + 1]) << 8);
    out += std::string{k[(v >> 18) & 63], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

// glTF 2.0 with an embedded buffer; the node carries `translation`
inline void WriteGltf(const SimpleMesh& m, const std::string& path,
                      const Eigen::Vector3d& translation) {
  std::string buffer;
  for (const auto& t : m.triangles) {
    for (const int i : t) {
      const uint32_t v = static_cast<uint32_t>(i);
      buffer.append(reinterpret_cast<const char*>(&v), 4);
    }
  }
  const size_t index_bytes = buffer.size();
  Eigen::Vector3d lo = m.vertices[0], hi = m.vertices[0];
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(v[k]);
      buffer.append(reinterpret_cast<const char*>(&f), 4);
    }
  }
  std::ostringstream s;
  s.precision(9);
  s << "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 0, \"scenes\": [{\"nodes\": [0]}],"
    << " \"nodes\": [{\"name\": \"dock\", \"mesh\": 0, \"translation\": [" << translation.x()
    << ", " << translation.y() << ", " << translation.z() << "]}],"
    << " \"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 1}, \"indices\": 0}]}],"
    << " \"buffers\": [{\"byteLength\": " << buffer.size()
    << ", \"uri\": \"data:application/octet-stream;base64," << Base64(buffer) << "\"}],"
    << " \"bufferViews\": [{\"buffer\": 0, \"byteOffset\": 0, \"byteLength\": " << index_bytes
    << ", \"target\": 34963}, {\"buffer\": 0, \"byteOffset\": " << index_bytes
    << ", \"byteLength\": " << buffer.size() - index_bytes << ", \"target\": 34962}],"
    << " \"accessors\": [{\"bufferView\": 0, \"componentType\": 5125, \"count\": "
    << 3 * m.triangles.size() << ", \"type\": \"SCALAR\"}, {\"bufferView\": 1,"
    << " \"componentType\": 5126, \"count\": " << m.vertices.size()
    << ", \"type\": \"VEC3\", \"min\": [" << lo.x() << ", " << lo.y() << ", " << lo.z()
    << "], \"max\": [" << hi.x() << ", " << hi.y() << ", " << hi.z() << "]}]}\n";
  WriteText(path, s.str());
}

// COLLADA 1.4 with the node's `matrix` a translation
inline void WriteCollada(const SimpleMesh& m, const std::string& path,
                         const Eigen::Vector3d& translation) {
  std::ostringstream s;
  s.precision(17);
  s << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
    << " <asset><unit name=\"meter\" meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n"
    << " <library_geometries><geometry id=\"dock\"><mesh>\n"
    << "  <source id=\"p\"><float_array id=\"pa\" count=\"" << 3 * m.vertices.size() << "\">";
  for (const auto& v : m.vertices) s << v.x() << " " << v.y() << " " << v.z() << " ";
  s << "</float_array><technique_common><accessor source=\"#pa\" count=\"" << m.vertices.size()
    << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
    << "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
    << "  <vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
    << "  <triangles count=\"" << m.triangles.size()
    << "\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>";
  for (const auto& t : m.triangles) s << t[0] << " " << t[1] << " " << t[2] << " ";
  s << "</p></triangles>\n </mesh></geometry></library_geometries>\n"
    << " <library_visual_scenes><visual_scene id=\"s\"><node id=\"dock\" name=\"dock\">"
    << "<matrix>1 0 0 " << translation.x() << " 0 1 0 " << translation.y() << " 0 0 1 "
    << translation.z() << " 0 0 0 1</matrix><instance_geometry url=\"#dock\"/></node>"
    << "</visual_scene></library_visual_scenes>\n"
    << " <scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
  WriteText(path, s.str());
}

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_SIM_MESH_FILES_H_
