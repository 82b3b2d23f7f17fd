// A small car scenario as YAML text, for tests that write scenario files.
#ifndef PATHWARP_TESTS_TOOLS_CAR_SCENARIO_H_
#define PATHWARP_TESTS_TOOLS_CAR_SCENARIO_H_

#include <string>

namespace pathwarp::testing {

// a car scenario whose planner.initial_guess is `guess`
inline std::string CarScenarioYaml(const std::string& guess) {
  return "units: m\n"
         "vehicle: {tractor: {wheelbase: 2.5, length: 4, width: 1.8}}\n"
         "start: {x: 0, y: 0, heading: 0}\n"
         "goal: {x: 10, y: 2, heading: 0}\n"
         "planner:\n"
         "  harmonics: 3\n"
         "  initial_guess: " +
         guess + "\n";
}

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_TOOLS_CAR_SCENARIO_H_
