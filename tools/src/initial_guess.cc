#include "pathwarp/tools/initial_guess.h"

#include <filesystem>
#include <string>
#include <vector>

#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/tools/input_error.h"

namespace pathwarp {
namespace {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out = "[";
  for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out + "]";
}

}  // namespace

std::string InitialGuessScenarioPath(const Scenario& scenario) {
  const std::string& name = scenario.planner.initial_guess.from_scenario;
  if (name.empty()) return "";
  const std::filesystem::path dir = std::filesystem::path(scenario.source_path).parent_path();
  return (dir / (name + ".yaml")).string();
}

Eigen::MatrixXd GuessFromPlan(const Plan& plan, const Scenario& scenario,
                              const std::string& plan_source, const std::string& key, int line) {
  auto fail = [&](const std::string& problem) {
    throw InputError(scenario.source_path, key, plan_source + " " + problem, line);
  };

  // same vehicle: same state and input names
  const std::vector<std::string> states = StateNames(scenario.vehicle);
  const std::vector<std::string> inputs = InputNames(scenario.vehicle);
  if (plan.state_names != states) {
    fail("is for another vehicle: its states are " + JoinNames(plan.state_names) +
         ", this scenario's are " + JoinNames(states));
  }
  if (plan.input_names != inputs) {
    fail("is for another vehicle: its inputs are " + JoinNames(plan.input_names) +
         ", this scenario's are " + JoinNames(inputs));
  }

  // same basis
  if (plan.harmonics != scenario.planner.harmonics) {
    fail("has " + std::to_string(plan.harmonics) + " harmonics, this scenario has " +
         std::to_string(scenario.planner.harmonics) + " (planner.harmonics)");
  }
  const Eigen::Index rows = static_cast<Eigen::Index>(inputs.size());
  const Eigen::Index cols = 2 * scenario.planner.harmonics + 1;
  if (plan.coefficients.rows() != rows || plan.coefficients.cols() != cols) {
    fail("has no coefficients of the expected shape " + std::to_string(rows) + " x " +
         std::to_string(cols));
  }
  if (!plan.coefficients.allFinite())
    fail("has non-finite coefficients (status of that plan: " +
         std::string(SolverStatusName(plan.summary.status)) + ")");
  return plan.coefficients;
}

}  // namespace pathwarp
