// Scenarios built in code for planner tests (the YAML twins live in
// scenarios/; the tools tests check that both agree).
#ifndef PATHWARP_TESTS_PLANNER_TEST_SCENARIOS_H_
#define PATHWARP_TESTS_PLANNER_TEST_SCENARIOS_H_

#include <cmath>
#include <numbers>

#include "pathwarp/planner/scenario.h"

namespace pathwarp::testing {

inline double Deg(double d) { return d * std::numbers::pi / 180.0; }

// The paper's tractor-trailer (inches) backing into a loading bay:
// start facing +x, goal facing +y with the trailer in the bay.
inline Scenario PaperDockFree() {
  Scenario s;
  s.name = "tt-dock-free";
  s.units = LengthUnit::kInch;
  s.vehicle.tractor = {26.5, 48, 22, 11, 4, 18, 0, ""};
  TrailerGeometry tr;
  tr.hitch_offset = 12.25;
  tr.length = 39;
  tr.width = 22;
  tr.rear_overhang = 8;
  tr.body_length = 47;
  tr.wheel_radius = 4;
  tr.track = 18;
  s.vehicle.trailers = {tr};
  s.start = Eigen::VectorXd::Zero(5);
  s.goal.resize(5);
  s.goal << 80, 20, 0, Deg(90), Deg(90);
  s.planner.harmonics = 20;
  s.planner.path_points = 101;
  s.planner.initial_guess.segments = {{0.333, 150, 0, {}}, {0.667, -150, 0, {}}, {1.0, 150, 0, {}}};
  return s;
}

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_PLANNER_TEST_SCENARIOS_H_
