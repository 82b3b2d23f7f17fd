// Initial guesses taken from earlier plans (planner.initial_guess.from and
// .from_plan in the scenario file).
#ifndef PATHWARP_TOOLS_INITIAL_GUESS_H_
#define PATHWARP_TOOLS_INITIAL_GUESS_H_

#include <Eigen/Core>
#include <string>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"

namespace pathwarp {

// The file of the scenario named by planner.initial_guess.from: NAME.yaml in
// the folder of scenario.source_path. Empty when `from` is not set.
std::string InitialGuessScenarioPath(const Scenario& scenario);

// The coefficients of `plan` (m x (2K+1)) as an initial guess for
// `scenario`. Throws InputError naming scenario.source_path, `key` and
// `line` (0: unknown) when the plan is for another vehicle (different state
// or input names), has other harmonics, or has no finite coefficients.
// `plan_source` names the plan in the message (a file or a scenario).
Eigen::MatrixXd GuessFromPlan(const Plan& plan, const Scenario& scenario,
                              const std::string& plan_source, const std::string& key, int line = 0);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_INITIAL_GUESS_H_
