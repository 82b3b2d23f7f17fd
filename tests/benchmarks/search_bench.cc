// Global search benchmarks (hybrid_astar.h): one whole search on a shipped
// scenario, with the seed stage's options and with the length-first ones of
// the optimization's first other start (LengthSearchOptions(0, ...),
// optimization_stage.h: reversing costs what driving forward does, a direction
// change half a width, the heuristic inflated 1.5x). Counters: expansions,
// generated children, the path's length.
// BM_SearchWithSetUp constructs the search in every iteration too (its
// obstacle grid, the grid's goal distances, the buffers for the node
// budget), as every plan does.
// Run: build/bin/pathwarp_bench --benchmark_filter=Search
#include <benchmark/benchmark.h>

#include <optional>
#include <string>

#include "pathwarp/planner/hybrid_astar.h"
#include "pathwarp/planner/optimization_stage.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp {
namespace {

void RunSearch(benchmark::State& state, const std::string& name, bool length_first, bool set_up) {
  const Scenario s =
      LoadScenario(std::string(PATHWARP_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  const TractorTrailerModel model(s.vehicle);
  HybridAStarOptions o;
  if (length_first) o = LengthSearchOptions(0, s.vehicle.num_trailers() > 0, 600);
  o.time_limit_s = 600;
  std::optional<HybridAStar> reused;
  if (!set_up) reused.emplace(s, model, o);
  HybridAStarResult r;
  for (auto _ : state) {
    r = set_up ? HybridAStar(s, model, o).Search() : reused->Search();
    // (not DoNotOptimize(r.length): with GCC 12 and benchmark 1.7.1 that
    // left a garbage double in r.length)
    benchmark::DoNotOptimize(r.segments.data());
  }
  state.counters["found"] = r.found;
  state.counters["expansions"] = r.expansions;
  state.counters["generated"] = r.generated;
  state.counters["length"] = r.length;
}

void BM_Search(benchmark::State& state, const std::string& name, bool length_first) {
  RunSearch(state, name, length_first, false);
}

void BM_SearchWithSetUp(benchmark::State& state, const std::string& name) {
  RunSearch(state, name, false, true);
}
BENCHMARK_CAPTURE(BM_SearchWithSetUp, tt_dock_collision, std::string("tt-dock-collision"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SearchWithSetUp, tt2_turn, std::string("tt2-turn"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Search, tt_dock_collision, std::string("tt-dock-collision"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Search, tt_dock_collision_length_first, std::string("tt-dock-collision"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Search, stt_dock_collision, std::string("stt-dock-collision"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Search, stt_dock_collision_length_first, std::string("stt-dock-collision"),
                  true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Search, tt2_turn, std::string("tt2-turn"), false)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pathwarp
