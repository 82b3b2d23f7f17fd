// Reeds-Shepp benchmarks: the obstacle-free distance (the global search's
// heuristic, evaluated once per expanded node) and the shortest path with a
// sampled pose along it (the analytic expansion). Random pose pairs within
// 10 turning radii, cycled. Run: build/bin/pathwarp_bench --benchmark_filter=ReedsShepp
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "pathwarp/planner/reeds_shepp.h"

namespace pathwarp {
namespace {

struct PosePair {
  Pose2 from, to;
};

std::vector<PosePair> RandomPairs(double radius) {
  std::mt19937_64 rng(30);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<PosePair> pairs(1024);
  const double extent = 10.0 * radius, pi = 3.14159265358979323846;
  for (PosePair& p : pairs) {
    p.from = {extent * unit(rng), extent * unit(rng), pi * unit(rng)};
    p.to = {extent * unit(rng), extent * unit(rng), pi * unit(rng)};
  }
  return pairs;
}

void BM_ReedsSheppDistance(benchmark::State& state) {
  const double radius = 2.0;
  const std::vector<PosePair> pairs = RandomPairs(radius);
  size_t i = 0;
  for (auto _ : state) {
    const PosePair& p = pairs[i++ % pairs.size()];
    benchmark::DoNotOptimize(ReedsSheppDistance(p.from, p.to, radius));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ReedsSheppDistance);

// the shortest path and the pose halfway along it
void BM_ReedsSheppPathAndInterpolate(benchmark::State& state) {
  const double radius = 2.0;
  const std::vector<PosePair> pairs = RandomPairs(radius);
  size_t i = 0;
  for (auto _ : state) {
    const PosePair& p = pairs[i++ % pairs.size()];
    const ReedsSheppPath path = ShortestReedsSheppPath(p.from, p.to, radius);
    benchmark::DoNotOptimize(ReedsSheppInterpolate(p.from, path, radius, 0.5 * path.length()));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ReedsSheppPathAndInterpolate);

}  // namespace
}  // namespace pathwarp
