// Replay speed without rendering (docs/performance.md): model generation,
// and the collision-constrained docking replayed with the tracking
// controller at a 2 ms and a 1 ms step. Counters: realtime_factor (simulated
// time / wall time of the stepping loop), and the figures, to show that they
// do not change materially when the step is halved.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <string>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/tools/plan_chain.h"

namespace pathwarp {
namespace {

struct Docking {
  Scenario scenario;
  Plan plan;
};

const Docking& GetDocking() {
  static const Docking docking = [] {
    Docking d;
    d.plan = PlanScenarioFile(
        std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-collision.yaml", &d.scenario);
    return d;
  }();
  return docking;
}

void BM_ModelGeneration(benchmark::State& state) {
  const Docking& d = GetDocking();
  for (auto _ : state) {
    MjModelPtr m = LoadModelFromString(BuildMjcf(d.scenario));
    benchmark::DoNotOptimize(m.get());
  }
}
BENCHMARK(BM_ModelGeneration)->Unit(benchmark::kMillisecond);

// state.range(0): timestep in microseconds
void BM_ReplayDocking(benchmark::State& state) {
  const Docking& d = GetDocking();
  ReplayOptions options;
  options.controller = "tracking";
  options.timestep = state.range(0) * 1e-6;
  options.compare_open_loop = false;
  ReplayReport report;
  double simulated = 0, stepping = 0;
  for (auto _ : state) {
    report = Replay(d.scenario, d.plan, options);
    simulated += report.duration_s;
    stepping += report.wall_time_s;
  }
  state.counters["realtime_factor"] = stepping > 0 ? simulated / stepping : 0;
  state.counters["simulated_s"] = report.duration_s;
  state.counters["feasible"] = report.feasible ? 1 : 0;
  state.counters["max_position_error_mm"] = 1e3 * report.tracking.max_position_error_m;
  state.counters["final_heading_error_deg"] = report.tracking.final_heading_error_deg;
  state.counters["max_slip_mm_per_s"] =
      1e3 * std::max(report.slip.max_lateral_mps, report.slip.max_longitudinal_mps);
}
BENCHMARK(BM_ReplayDocking)->Arg(2000)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);

// the bare simulator on the same model and duration: mj_step with the
// vehicle held at rest, for the replay's overhead
void BM_BareSteps(benchmark::State& state) {
  const Docking& d = GetDocking();
  MjModelPtr m = LoadModelFromString(BuildMjcf(d.scenario));
  MjDataPtr data = MakeData(m.get());
  for (auto _ : state) {
    for (int i = 0; i < 10000; ++i) mj_step(m.get(), data.get());
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(10000 * m->opt.timestep * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareSteps)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pathwarp
