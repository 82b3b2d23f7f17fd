// Differences between the simulated vehicle and the one the plan and the
// replay's controller assume: what one validation sample (Monte Carlo under
// model error) changes. The controller, the feed-forward and the reference
// keep the nominal scenario; the simulated model and its actuators get these.
// Lengths in the scenario's units, angles in radians.
#ifndef PATHWARP_SIM_MODEL_ERROR_H_
#define PATHWARP_SIM_MODEL_ERROR_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"

namespace pathwarp {

struct ModelError {
  std::optional<double> friction;  // tyre-ground friction coefficient; unset: the scenario's
  // per body, tractor first (empty, or one value per body): chassis mass and
  // rotational inertia factors (> 0)
  std::vector<double> mass_scale;
  std::vector<double> inertia_scale;
  std::vector<double> hitch_offset_error;  // per trailer, added to hitch_offset
  // per body: relative wheel radius error, r = (1 + e) r_nominal (> -1)
  std::vector<double> wheel_radius_error;
  // the tractor's steering servos reach (1 + gain_error) * asked + bias
  double steering_bias = 0;
  double steering_gain_error = 0;
  double actuator_delay_s = 0;  // every actuator command arrives this late (>= 0)
  // start pose: x, y added to the rear axle, heading added to every body
  // (the vehicle turned rigidly about the tractor's rear axle)
  Eigen::Vector3d start_error = Eigen::Vector3d::Zero();
  // white noise (standard deviations) on the tracking controller's measured
  // rear-axle position and body headings, drawn every step from noise_seed
  double feedback_position_noise = 0;
  double feedback_heading_noise = 0;
  uint64_t noise_seed = 0;

  // True when usable for a vehicle with `num_bodies` bodies; otherwise
  // false and, when `error` is not null, a message naming the first bad field.
  bool IsValid(int num_bodies, std::string* error = nullptr) const;
};

// The scenario the simulated vehicle is built from: `nominal` with the
// friction, hitch offsets and wheel radii of `e` (masses, inertias and the
// actuators are changed on the compiled model by the replay).
Scenario SimulatedScenario(const Scenario& nominal, const ModelError& e);

// The simulated start state (scenario units): the nominal start with the
// start error, every body turned by the heading error. `heading_index` lists
// the state index of each body's heading (tractor first).
Eigen::VectorXd SimulatedStart(const Scenario& nominal, const std::vector<int>& heading_index,
                               const ModelError& e);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_MODEL_ERROR_H_
