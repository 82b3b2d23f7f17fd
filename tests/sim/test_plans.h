// Vehicles and hand-made plans shared by the replay tests.
#ifndef PATHWARP_TESTS_SIM_TEST_PLANS_H_
#define PATHWARP_TESTS_SIM_TEST_PLANS_H_

#include <Eigen/Core>
#include <string>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp::testing {

// the paper's docking vehicle (tt-dock-free.yaml) with no limits or obstacles
inline Scenario PaperVehicle() {
  Scenario s = LoadScenario(std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-free.yaml");
  s.obstacles.clear();
  s.limits = Limits();
  return s;
}

// a plan of `s` with 2 harmonics and every coefficient zero, for a test to
// fill in
inline Plan TwoHarmonicPlan(const Scenario& s) {
  Plan p;
  p.scenario = s.name;
  p.units = s.units;
  p.state_names = StateNames(s.vehicle);
  p.input_names = InputNames(s.vehicle);
  p.harmonics = 2;
  p.coefficients = Eigen::MatrixXd::Zero(s.vehicle.num_inputs(), 5);
  return p;
}

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_SIM_TEST_PLANS_H_
