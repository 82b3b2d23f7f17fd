#include "pathwarp/sim/model_error.h"

#include <cmath>

namespace pathwarp {

bool ModelError::IsValid(int num_bodies, std::string* error) const {
  const auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  const auto per_body = [&](const std::vector<double>& v, size_t count, const char* name,
                            double above) -> bool {
    if (!v.empty() && v.size() != count) {
      return fail(std::string(name) + ": expected " + std::to_string(count) + " values, got " +
                  std::to_string(v.size()));
    }
    for (double x : v) {
      if (!std::isfinite(x) || !(x > above)) {
        return fail(std::string(name) + ": expected finite values > " + std::to_string(above));
      }
    }
    return true;
  };
  if (friction && !(std::isfinite(*friction) && *friction > 0)) {
    return fail("friction: expected > 0");
  }
  const size_t bodies = static_cast<size_t>(num_bodies);
  if (!per_body(mass_scale, bodies, "mass_scale", 0)) return false;
  if (!per_body(inertia_scale, bodies, "inertia_scale", 0)) return false;
  if (!per_body(hitch_offset_error, bodies - 1, "hitch_offset_error", -HUGE_VAL)) return false;
  if (!per_body(wheel_radius_error, bodies, "wheel_radius_error", -1)) return false;
  if (!std::isfinite(steering_bias)) return fail("steering_bias: expected a finite number");
  if (!std::isfinite(steering_gain_error) || !(steering_gain_error > -1)) {
    return fail("steering_gain_error: expected > -1");
  }
  if (!std::isfinite(actuator_delay_s) || actuator_delay_s < 0) {
    return fail("actuator_delay_s: expected >= 0");
  }
  if (!start_error.allFinite()) return fail("start_error: expected finite numbers");
  if (!std::isfinite(feedback_position_noise) || feedback_position_noise < 0) {
    return fail("feedback_position_noise: expected >= 0");
  }
  if (!std::isfinite(feedback_heading_noise) || feedback_heading_noise < 0) {
    return fail("feedback_heading_noise: expected >= 0");
  }
  if (error) error->clear();
  return true;
}

Scenario SimulatedScenario(const Scenario& nominal, const ModelError& e) {
  Scenario p = nominal;
  if (e.friction) p.simulation.friction = *e.friction;
  for (size_t k = 0; k < e.hitch_offset_error.size() && k < p.vehicle.trailers.size(); ++k) {
    p.vehicle.trailers[k].hitch_offset += e.hitch_offset_error[k];
  }
  if (!e.wheel_radius_error.empty()) {
    p.vehicle.tractor.wheel_radius *= 1 + e.wheel_radius_error[0];
    for (size_t k = 0; k < p.vehicle.trailers.size() && k + 1 < e.wheel_radius_error.size(); ++k) {
      // a trailer without its own radius has the (nominal) tractor's
      double& r = p.vehicle.trailers[k].wheel_radius;
      if (!(r > 0)) r = nominal.vehicle.tractor.wheel_radius;
      r *= 1 + e.wheel_radius_error[k + 1];
    }
  }
  return p;
}

Eigen::VectorXd SimulatedStart(const Scenario& nominal, const std::vector<int>& heading_index,
                               const ModelError& e) {
  Eigen::VectorXd start = nominal.start;
  start[0] += e.start_error[0];
  start[1] += e.start_error[1];
  for (int i : heading_index) start[i] += e.start_error[2];
  return start;
}

}  // namespace pathwarp
