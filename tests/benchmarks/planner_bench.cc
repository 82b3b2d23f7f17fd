// Planner benchmarks: one Jacobian evaluation (state + forward sensitivities
// of the docking vehicle), the whole solves of the paper's cases, and the
// contour-map build. Run: build/bin/pathwarp_bench --benchmark_filter=Plan
#include <benchmark/benchmark.h>

#include <string>

#include "pathwarp/planner/contour_map.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/path_problem.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(PATHWARP_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

// dx(t_j)/dlambda at all 101 path points, 41 terms per input, 5 states
void BM_PlanJacobianEvaluation(benchmark::State& state) {
  const Scenario s = LoadScenario(ScenarioPath("tt-dock-free"));
  const TractorTrailerModel model(s.vehicle);
  const PathIntegrator in(model, s.planner.harmonics, s.planner.path_points, 2);
  const PathProblem problem(in, s.start, s.goal);
  PathWorkspace ws = problem.CreateWorkspace();
  const Plan plan = PlanScenario(s);
  const Eigen::VectorXd lambda = StackedCoefficients(plan.coefficients);
  Eigen::VectorXd r(problem.num_residuals());
  Eigen::MatrixXd G(problem.num_residuals(), problem.num_parameters());
  for (auto _ : state) {
    problem.ResidualAndJacobian(lambda, &ws, r, G);
    benchmark::DoNotOptimize(G.data());
  }
}
BENCHMARK(BM_PlanJacobianEvaluation)->Unit(benchmark::kMicrosecond);

// a whole solve from the scenario's initial guess: set-up (model, basis,
// contour map), Newton iterations, dense check, sampling (chained scenarios
// plan their source first, outside the timing)
void BM_PlanSolve(benchmark::State& state, const std::string& name, bool rest_to_rest) {
  Scenario s = LoadScenario(ScenarioPath(name));
  s.planner.rest_to_rest = rest_to_rest;
  Eigen::MatrixXd initial;
  const bool chained = !s.planner.initial_guess.from_scenario.empty();
  if (chained)
    initial = PlanScenarioFile(ScenarioPath(s.planner.initial_guess.from_scenario)).coefficients;
  int iterations = 0;
  bool converged = false;
  double solver_ms = 0;
  for (auto _ : state) {
    const Plan p = PlanScenario(s, chained ? &initial : nullptr);
    iterations = p.summary.iterations;
    converged = p.summary.status == SolverStatus::kConverged;
    solver_ms = p.summary.solve_time_ms;
    benchmark::DoNotOptimize(p.coefficients.data());
  }
  state.counters["iterations"] = iterations;
  state.counters["converged"] = converged;
  // plan.json's solve_time_ms, last run: the whole job but the sampling
  // (set-up, seed, Newton iterations, dense check with its exchange rounds)
  state.counters["solve_ms"] = solver_ms;
}
BENCHMARK_CAPTURE(BM_PlanSolve, tt_dock_free, std::string("tt-dock-free"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanSolve, tt_dock_limits, std::string("tt-dock-limits"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanSolve, tt_dock_collision, std::string("tt-dock-collision"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanSolve, stt_dock_limits, std::string("stt-dock-limits"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanSolve, stt_dock_collision, std::string("stt-dock-collision"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanSolve, tt_dock_free_not_rest_to_rest, std::string("tt-dock-free"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanSolve, tt_dock_limits_not_rest_to_rest, std::string("tt-dock-limits"),
                  false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanSolve, tt_dock_collision_not_rest_to_rest,
                  std::string("tt-dock-collision"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanSolve, stt_dock_limits_not_rest_to_rest, std::string("stt-dock-limits"),
                  false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanSolve, stt_dock_collision_not_rest_to_rest,
                  std::string("stt-dock-collision"), false)
    ->Unit(benchmark::kMillisecond);

// the dock's contour map at the planner's resolution (1 in) and margin
void BM_PlanContourMapBuild(benchmark::State& state) {
  const Scenario s = LoadScenario(ScenarioPath("tt-dock-collision"));
  ContourMapOptions o;
  o.resolution = s.vehicle.tractor.width / 22.0;
  o.margin = s.vehicle.tractor.width * 0.5 / 22.0;
  for (auto _ : state) {
    const ContourMap map(s.obstacles, o);
    benchmark::DoNotOptimize(&map);
  }
}
BENCHMARK(BM_PlanContourMapBuild)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pathwarp
