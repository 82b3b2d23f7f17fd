// Replay speed without rendering (docs/performance.md): model generation,
// and the collision-constrained docking replayed with the tracking
// controller at a 2 ms and a 1 ms step. Counters: realtime_factor (simulated
// time / wall time of the stepping loop), cpu_realtime_factor (simulated time
// / CPU time of the whole run: model data, loop, report; on a shared machine
// wall time counts the time other processes held the core, CPU time does
// not), and the figures, to show that they do not change materially when the
// step is halved.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <string>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/validation.h"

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

// CPU time of the calling thread, or of the whole process (all threads)
double CpuSeconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void BM_ModelGeneration(benchmark::State& state) {
  const Docking& d = GetDocking();
  for (auto _ : state) {
    MjModelPtr m = LoadModelFromString(BuildMjcf(d.scenario));
    benchmark::DoNotOptimize(m.get());
  }
}
BENCHMARK(BM_ModelGeneration)->Unit(benchmark::kMillisecond);

// the measured replay: tracking controller, no open-loop comparison
ReplayOptions TrackingOptions(double timestep) {
  ReplayOptions options;
  options.controller = Controller::kTracking;
  options.timestep = timestep;
  options.compare_open_loop = false;
  return options;
}

// state.range(0): timestep in microseconds
void BM_ReplayDocking(benchmark::State& state) {
  const Docking& d = GetDocking();
  const ReplayOptions options = TrackingOptions(state.range(0) * 1e-6);
  ReplayReport report;
  double simulated = 0, stepping = 0, cpu = 0;
  for (auto _ : state) {
    const Replayer replayer(d.scenario, d.plan, options);
    const double begin = CpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    report = replayer.Run();
    cpu += CpuSeconds(CLOCK_THREAD_CPUTIME_ID) - begin;
    simulated += report.duration_s;
    stepping += report.wall_time_s;
  }
  state.counters["realtime_factor"] = stepping > 0 ? simulated / stepping : 0;
  state.counters["cpu_realtime_factor"] = cpu > 0 ? simulated / cpu : 0;
  state.counters["simulated_s"] = report.duration_s;
  state.counters["feasible"] = report.feasible ? 1 : 0;
  state.counters["max_position_error_mm"] = 1e3 * report.tracking.max_position_error_m;
  state.counters["final_heading_error_deg"] = report.tracking.final_heading_error_deg;
  state.counters["max_slip_mm_per_s"] =
      1e3 * std::max(report.slip.max_lateral_mps, report.slip.max_longitudinal_mps);
}
BENCHMARK(BM_ReplayDocking)->Arg(2000)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);

// the bare simulator on the same model: mj_step with the vehicle held at
// rest, for the replay's overhead and for what MuJoCo's step costs by itself.
// state.range(0): 0 the model as the replay runs it (pathwarp's contact
// filter), 1 MuJoCo's built-in filter only (bounding spheres), 2 contacts
// disabled (the step without its six wheel contacts: the floor no contact
// handling can go below). Counters: realtime_factor (per CPU second), and
// the shares of MuJoCo's step in collision detection and the constraint
// solver (its timers, through mjcb_time)
double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void BM_BareSteps(benchmark::State& state) {
  const Docking& d = GetDocking();
  MjModelPtr m = LoadModelFromString(BuildMjcf(d.scenario));
  MjDataPtr data = MakeData(m.get());
  if (state.range(0) == 2) m->opt.disableflags |= mjDSBL_CONTACT;
  const mjfConFilt filter = mjcb_contactfilter;
  if (state.range(0) == 1) mjcb_contactfilter = nullptr;
  mjcb_time = SteadySeconds;
  constexpr int kSteps = 10000;
  for (auto _ : state) {
    for (int i = 0; i < kSteps; ++i) mj_step(m.get(), data.get());
  }
  mjcb_time = nullptr;
  mjcb_contactfilter = filter;
  const double steps = static_cast<double>(kSteps) * static_cast<double>(state.iterations());
  state.counters["realtime_factor"] =
      benchmark::Counter(steps * m->opt.timestep, benchmark::Counter::kIsRate);
  const double step = std::max(1e-12, data->timer[mjTIMER_STEP].duration);
  state.counters["collision_pct"] = 100 * data->timer[mjTIMER_POS_COLLISION].duration / step;
  state.counters["constraint_pct"] = 100 * data->timer[mjTIMER_CONSTRAINT].duration / step;
  state.counters["contacts_per_step"] = data->ncon;
}
BENCHMARK(BM_BareSteps)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// the docking replay (tracking, 2 ms, no open-loop comparison) with its
// profile: the share of the stepping loop in mj_step1 (collision), mj_step2
// (constraint solver, integration), the commands and the monitors, and
// MuJoCo's own collision and constraint timers, solver iterations and
// contacts per step

void BM_ReplayProfile(benchmark::State& state) {
  const Docking& d = GetDocking();
  ReplayOptions options = TrackingOptions(0.002);
  options.profile = true;
  mjcb_time = SteadySeconds;
  ReplayReport report;
  for (auto _ : state) report = Replay(d.scenario, d.plan, options);
  mjcb_time = nullptr;
  const ReplayProfile& p = *report.profile;
  const double loop = p.loop_s > 0 ? p.loop_s : 1;
  state.counters["realtime_factor"] = report.realtime_factor;
  state.counters["steps"] = p.steps;
  state.counters["us_per_step"] = 1e6 * p.loop_s / std::max(1, p.steps);
  state.counters["step1_pct"] = 100 * p.step1_s / loop;
  state.counters["step2_pct"] = 100 * p.step2_s / loop;
  state.counters["commands_pct"] = 100 * p.commands_s / loop;
  state.counters["monitors_pct"] = 100 * p.monitors_s / loop;
  state.counters["collision_pct"] = 100 * p.mujoco_collision_s / loop;
  state.counters["constraint_pct"] = 100 * p.mujoco_constraint_s / loop;
  state.counters["solver_iter_per_step"] =
      static_cast<double>(p.solver_iterations) / std::max(1, p.steps);
  state.counters["contacts_per_step"] = static_cast<double>(p.contacts) / std::max(1, p.steps);
}
BENCHMARK(BM_ReplayProfile)->Unit(benchmark::kMillisecond)->Iterations(1);

// how many geom pairs of the docking replay reach pathwarp's contact filter
// per step and how many it lets through to MuJoCo's narrow phase: pairs
// with an obstacle, and pairs with the ground plane
struct PairCounts {
  long obstacle = 0, obstacle_kept = 0, plane = 0, plane_kept = 0;
};
PairCounts pair_counts;

int CountingFilter(const mjModel* m, mjData* d, int g1, int g2) {
  const int reject = ExactBoxContactFilter(m, d, g1, g2);
  const bool plane = m->geom_type[g1] == mjGEOM_PLANE || m->geom_type[g2] == mjGEOM_PLANE;
  if (!(m->geom_contype[g1] & m->geom_conaffinity[g2]) &&
      !(m->geom_contype[g2] & m->geom_conaffinity[g1])) {
    return reject;  // never a candidate
  }
  (plane ? pair_counts.plane : pair_counts.obstacle) += 1;
  (plane ? pair_counts.plane_kept : pair_counts.obstacle_kept) += reject ? 0 : 1;
  return reject;
}

void BM_ReplayContactPairs(benchmark::State& state) {
  const Docking& d = GetDocking();
  ReplayOptions options = TrackingOptions(0.002);
  InstallContactFilter();
  const mjfConFilt filter = mjcb_contactfilter;
  mjcb_contactfilter = CountingFilter;
  pair_counts = {};
  ReplayReport report;
  for (auto _ : state) report = Replay(d.scenario, d.plan, options);
  mjcb_contactfilter = filter;
  const double steps = report.duration_s / 0.002 * static_cast<double>(state.iterations());
  state.counters["obstacle_pairs_per_step"] = pair_counts.obstacle / steps;
  state.counters["obstacle_pairs_kept_per_step"] = pair_counts.obstacle_kept / steps;
  state.counters["plane_pairs_per_step"] = pair_counts.plane / steps;
  state.counters["plane_pairs_kept_per_step"] = pair_counts.plane_kept / steps;
}
BENCHMARK(BM_ReplayContactPairs)->Unit(benchmark::kMillisecond)->Iterations(1);

// validation of the docking plan under its scenario's perturbations:
// state.range(0) samples with state.range(1) threads. Counters: wall time
// per sample and the projection to 1000 samples (the goal: within
// 2 minutes on 2 cores), CPU time per sample (all threads) and the
// projection from it to 1000 samples on two cores nobody else uses
void BM_ValidationDocking(benchmark::State& state) {
  const Docking& d = GetDocking();
  ValidationOptions options;
  options.samples = static_cast<int>(state.range(0));
  options.jobs = static_cast<int>(state.range(1));
  options.seed = 1;
  double success = 0, cpu = 0;
  for (auto _ : state) {
    const double begin = CpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
    const ValidationRun run = RunValidation(d.scenario, d.plan, "plan.json", options);
    cpu += CpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - begin;
    success = Summarize(run).success_probability;
  }
  const double samples = static_cast<double>(options.samples) * state.iterations();
  state.counters["success_probability"] = success;
  // CPU time per sample over all threads, and 1000 samples on 2 free cores
  state.counters["cpu_s_per_sample"] = cpu / samples;
  state.counters["projected_1000_2_cores_s"] = 1000 * cpu / samples / 2;
  state.counters["s_per_sample"] =
      benchmark::Counter(static_cast<double>(options.samples * state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["projected_1000_s"] =
      benchmark::Counter(static_cast<double>(options.samples) * state.iterations() / 1000.0,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ValidationDocking)
    ->Args({20, 1})
    ->Args({20, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
}  // namespace pathwarp
