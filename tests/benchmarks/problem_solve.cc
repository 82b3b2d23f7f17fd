#include "problem_solve.h"

#include <time.h>

#include <chrono>
#include <stdexcept>

#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp::bench {
namespace {

double CpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

SolveOutcome SolveProblem(const Scenario& scenario) {
  SolveOutcome out;
  const double cpu0 = CpuMs();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    out.plan = PlanScenario(scenario);
  } catch (const std::invalid_argument& e) {
    out.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.cpu_ms = CpuMs() - cpu0;
    out.invalid = e.what();
    out.verdict = "invalid";
    return out;
  }
  out.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.cpu_ms = CpuMs() - cpu0;

  const TractorTrailerModel model(scenario.vehicle);
  out.dense = DenseCheck(scenario, model, StackedCoefficients(out.plan.coefficients));

  const bool converged = out.plan.summary.status == SolverStatus::kConverged;
  if (!converged) {
    out.verdict = SolverStatusName(out.plan.summary.status);
  } else if (!out.dense.CollisionFree()) {
    out.verdict = "penetration";
  } else if (out.dense.max_violation > scenario.planner.tolerance) {
    out.verdict = "dense";
  } else {
    out.solved = true;
    out.verdict = "solved";
  }
  return out;
}

}  // namespace pathwarp::bench
