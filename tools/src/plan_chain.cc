#include "pathwarp/tools/plan_chain.h"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/tools/initial_guess.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_io.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp {
namespace {

namespace fs = std::filesystem;

// one spelling per file, to recognise cycles
std::string Identity(const std::string& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  return ec ? fs::absolute(path).lexically_normal().string() : canonical.string();
}

// `chain`: the files being planned, outermost first
Plan PlanChain(const std::string& path, std::vector<std::string>* chain,
               std::vector<std::string>* chain_paths, Scenario* scenario_out,
               const std::function<void(Scenario*)>& adjust) {
  Scenario scenario = LoadScenario(path);
  if (adjust) {
    adjust(&scenario);
    if (std::string e = ValidateScenario(scenario); !e.empty()) throw InputError(path, "", e);
  }
  chain->push_back(Identity(path));
  chain_paths->push_back(path);

  // the initial guess
  const InitialGuess& guess = scenario.planner.initial_guess;
  Eigen::MatrixXd coefficients;
  bool have_coefficients = false;
  if (!guess.from_scenario.empty()) {
    const std::string key = "planner.initial_guess.from";
    const std::string from_path = InitialGuessScenarioPath(scenario);
    const auto seen = std::find(chain->begin(), chain->end(), Identity(from_path));
    if (seen != chain->end()) {
      std::string cycle;
      for (auto it = seen; it != chain->end(); ++it) {
        cycle += (*chain_paths)[static_cast<size_t>(it - chain->begin())] + " -> ";
      }
      throw InputError(path, key, "cycle of initial guesses: " + cycle + from_path);
    }
    const Plan from_plan = PlanChain(from_path, chain, chain_paths, nullptr, {});
    coefficients = GuessFromPlan(from_plan, scenario, "the plan of " + from_path, key);
    have_coefficients = true;
  } else if (!guess.from_plan.empty()) {
    const std::string key = "planner.initial_guess.from_plan";
    Plan from_plan;
    try {
      from_plan = ReadPlanJson(guess.from_plan);
    } catch (const InputError& e) {
      throw InputError(path, key, e.what());
    }
    coefficients = GuessFromPlan(from_plan, scenario, guess.from_plan, key);
    have_coefficients = true;
  }
  chain->pop_back();
  chain_paths->pop_back();

  // plan; the scenario was validated, so invalid arguments point at the file
  Plan plan;
  try {
    plan = PlanScenario(scenario, have_coefficients ? &coefficients : nullptr);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "", e.what());
  }
  // name the given seed after where it came from
  const std::string given_name = !guess.from_scenario.empty() ? "from:" + guess.from_scenario
                                 : !guess.from_plan.empty()   ? "from_plan:" + guess.from_plan
                                                              : "given";
  if (plan.seed == "given") plan.seed = given_name;
  for (SeedAttempt& a : plan.attempts)
    if (a.seed == "given") a.seed = given_name;
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(path, ec);
  plan.scenario_file = ec ? path : abs.lexically_normal().string();
  if (scenario_out != nullptr) *scenario_out = scenario;
  return plan;
}

}  // namespace

Plan PlanScenarioFile(const std::string& path, Scenario* scenario,
                      const std::function<void(Scenario*)>& adjust) {
  std::vector<std::string> chain;
  std::vector<std::string> chain_paths;
  return PlanChain(path, &chain, &chain_paths, scenario, adjust);
}

}  // namespace pathwarp
