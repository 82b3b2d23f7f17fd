// Fuzz target: the scenario loader (YAML -> Scenario, validation, limits).
// Any input either loads or is rejected with InputError; nothing else may
// escape, crash or trip a sanitizer.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/scenario_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = pathwarp::fuzz::WriteInput(data, size, ".yaml");
  try {
    const pathwarp::Scenario s = pathwarp::LoadScenario(path);
    // a loaded scenario is valid
    if (!pathwarp::ValidateScenario(s).empty()) __builtin_trap();
  } catch (const pathwarp::InputError&) {
  }
  return 0;
}
