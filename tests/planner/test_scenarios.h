// Scenarios built in code for planner tests (the YAML twins live in
// scenarios/; the tools tests check that both agree).
#ifndef PATHWARP_TESTS_PLANNER_TEST_SCENARIOS_H_
#define PATHWARP_TESTS_PLANNER_TEST_SCENARIOS_H_

#include <cmath>
#include <numbers>

#include "pathwarp/planner/scenario.h"

namespace pathwarp::testing {

inline double Deg(double d) { return d * std::numbers::pi / 180.0; }

// The paper's docking vehicle (inches): a 48 x 22 car, wheelbase 26.5 ...
inline TractorGeometry PaperTractor() {
  TractorGeometry t;
  t.wheelbase = 26.5;
  t.length = 48;
  t.width = 22;
  t.rear_overhang = 11;
  t.wheel_radius = 4;
  t.track = 18;
  return t;
}

// ... and its trailer, hitched 12.25 behind the rear axle, 39 to its axle.
inline TrailerGeometry PaperTrailer() {
  TrailerGeometry g;
  g.hitch_offset = 12.25;
  g.length = 39;
  g.width = 22;
  g.rear_overhang = 8;
  g.body_length = 47;
  g.wheel_radius = 4;
  g.track = 18;
  return g;
}

// The paper's tractor-trailer backing into a loading bay:
// start facing +x, goal facing +y with the trailer in the bay.
inline Scenario PaperDockFree() {
  Scenario s;
  s.name = "tt-dock-free";
  s.units = LengthUnit::kInch;
  s.vehicle.tractor = PaperTractor();
  s.vehicle.trailers = {PaperTrailer()};
  s.start = Eigen::VectorXd::Zero(5);
  s.goal.resize(5);
  s.goal << 80, 20, 0, Deg(90), Deg(90);
  s.planner.harmonics = 20;
  s.planner.path_points = 101;
  s.planner.initial_guess.segments = {{0.333, 150, 0, {}}, {0.667, -150, 0, {}}, {1.0, 150, 0, {}}};
  return s;
}

// the car of scenarios/car-parallel-park.yaml (metres), steering 35 deg, no
// obstacles yet; states (x, y, steering, heading)
inline Scenario ParkingCar() {
  Scenario s;
  s.name = "car";
  s.units = LengthUnit::kMeter;
  s.vehicle.tractor.wheelbase = 2.7;
  s.vehicle.tractor.length = 4.5;
  s.vehicle.tractor.width = 1.8;
  s.vehicle.tractor.rear_overhang = 0.9;
  s.vehicle.tractor.wheel_radius = 0.32;
  s.vehicle.tractor.track = 1.55;
  s.limits.steering = Deg(35);
  s.start = Eigen::VectorXd::Zero(4);
  s.goal = Eigen::VectorXd::Zero(4);
  s.planner.harmonics = 10;
  s.collision_points = 16;
  return s;
}

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_PLANNER_TEST_SCENARIOS_H_
