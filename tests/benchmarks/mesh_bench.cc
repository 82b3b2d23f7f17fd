// Mesh import throughput (ImportMesh, sim/include/pathwarp/sim/mesh_import.h):
// a height-field surface of N x N cells (2 N^2 triangles, each inner vertex
// shared by six of them) written once as ASCII STL, binary STL or OBJ, then
// imported in the loop: reading, welding the repeated STL vertices, dropping
// degenerate triangles and the closedness test. Counter `triangles_per_s`.
//   build/bin/pathwarp_bench --benchmark_filter=BM_ImportMesh
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pathwarp/sim/mesh_import.h"

namespace pathwarp {
namespace {

enum Format { kAsciiStl = 0, kBinaryStl = 1, kObj = 2 };

// the surface's vertex (i, j): a smooth, irregular height
void Vertex(int i, int j, float out[3]) {
  out[0] = static_cast<float>(i);
  out[1] = static_cast<float>(j);
  out[2] =
      static_cast<float>(std::sin(0.37 * i) * std::cos(0.23 * j) + 0.01 * ((i * 7 + j * 13) % 11));
}

// the two triangles of cell (i, j), as vertex (i, j) pairs
void CellTriangles(int i, int j, int tri[2][3][2]) {
  const int v[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
  for (int k = 0; k < 3; ++k) {
    tri[0][k][0] = v[k][0];
    tri[0][k][1] = v[k][1];
    tri[1][k][0] = v[(k + 2) % 4][0];
    tri[1][k][1] = v[(k + 2) % 4][1];
  }
}

std::string WriteSurface(Format format, int n) {
  const char* ext = format == kObj ? ".obj" : ".stl";
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("pathwarp_mesh_bench_" + std::to_string(format) + "_" + std::to_string(n) + ext))
          .string();
  std::ofstream f(path, std::ios::binary);
  float x[3];
  int tri[2][3][2];
  if (format == kObj) {
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        Vertex(i, j, x);
        f << "v " << x[0] << ' ' << x[1] << ' ' << x[2] << '\n';
      }
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        CellTriangles(i, j, tri);
        for (const auto& t : tri) {
          f << 'f';
          for (const auto& v : t) f << ' ' << v[0] * (n + 1) + v[1] + 1;
          f << '\n';
        }
      }
    }
  } else if (format == kAsciiStl) {
    f << "solid surface\n";
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        CellTriangles(i, j, tri);
        for (const auto& t : tri) {
          f << " facet normal 0 0 1\n  outer loop\n";
          for (const auto& v : t) {
            Vertex(v[0], v[1], x);
            f << "   vertex " << x[0] << ' ' << x[1] << ' ' << x[2] << '\n';
          }
          f << "  endloop\n endfacet\n";
        }
      }
    }
    f << "endsolid surface\n";
  } else {
    const char header[80] = "pathwarp mesh bench";
    f.write(header, 80);
    const std::uint32_t count = 2u * static_cast<std::uint32_t>(n) * static_cast<std::uint32_t>(n);
    f.write(reinterpret_cast<const char*>(&count), 4);
    const float normal[3] = {0, 0, 1};
    const std::uint16_t attribute = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        CellTriangles(i, j, tri);
        for (const auto& t : tri) {
          f.write(reinterpret_cast<const char*>(normal), 12);
          for (const auto& v : t) {
            Vertex(v[0], v[1], x);
            f.write(reinterpret_cast<const char*>(x), 12);
          }
          f.write(reinterpret_cast<const char*>(&attribute), 2);
        }
      }
    }
  }
  return path;
}

// args: format (0 ASCII STL, 1 binary STL, 2 OBJ), cells per side
void BM_ImportMesh(benchmark::State& state) {
  const auto format = static_cast<Format>(state.range(0));
  const int n = static_cast<int>(state.range(1));
  const std::string path = WriteSurface(format, n);
  int triangles = 0;
  for (auto _ : state) {
    const TriangleMesh mesh = ImportMesh(path);
    triangles = mesh.num_triangles();
    benchmark::DoNotOptimize(triangles);
  }
  std::filesystem::remove(path);
  if (triangles != 2 * n * n) {
    state.SkipWithError("the surface did not import whole");
    return;
  }
  state.counters["triangles"] = triangles;
  state.counters["triangles_per_s"] = benchmark::Counter(
      static_cast<double>(triangles), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ImportMesh)
    ->ArgNames({"format", "cells"})
    ->Args({kAsciiStl, 300})
    ->Args({kBinaryStl, 300})
    ->Args({kObj, 300})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pathwarp
