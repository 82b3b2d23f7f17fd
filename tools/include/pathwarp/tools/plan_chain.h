// Planning a scenario file, with its chain of initial guesses: a scenario
// whose planner.initial_guess is {from: NAME} starts from the result of
// NAME.yaml in the same folder, which is planned first (recursively).
#ifndef PATHWARP_TOOLS_PLAN_CHAIN_H_
#define PATHWARP_TOOLS_PLAN_CHAIN_H_

#include <functional>
#include <string>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"

namespace pathwarp {

// Loads the scenario file at `path` (LoadScenario), resolves its initial
// guess (plans the `from` scenario first, recursively; or reads the
// `from_plan` file) and plans it (PlanScenario). Scenarios planned along the
// way are not written anywhere. `scenario`, when not null, receives the
// loaded scenario of `path`. Throws InputError for bad files anywhere in the
// chain, for a cycle of `from` references (naming the cycle) and when a
// `from` plan cannot serve as initial guess (other vehicle or harmonics,
// non-finite coefficients). Non-convergence, of `path` or of a scenario in
// its chain, is not an error: see plan.summary.status (a `from` plan that
// did not converge still serves as initial guess).
// `adjust`, when set, changes the scenario of `path` after it is loaded and
// before it is planned (not the scenarios of its chain): pathwarp plan
// --optimize. A scenario it leaves invalid (ValidateScenario) is an
// InputError naming `path`, before anything is planned.
Plan PlanScenarioFile(const std::string& path, Scenario* scenario = nullptr,
                      const std::function<void(Scenario*)>& adjust = {});

// The adjustment of --optimize (pathwarp plan and batch, Python's optimize=):
// planner.objective on, with the scenario's own weights when it has any, else
// DefaultObjectiveWeights() (EnableObjective). Stateless, so thread-safe.
inline std::function<void(Scenario*)> OptimizeAdjustment() {
  return [](Scenario* s) { EnableObjective(&s->planner.objective); };
}

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_PLAN_CHAIN_H_
