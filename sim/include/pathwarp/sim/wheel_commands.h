// Plan -> wheel commands: the per-wheel steering angles and rolling speeds
// that make every wheel of the generated model (mjcf_builder.h) roll without
// slip along the motion of the kinematic model (vehicle_model.h).
//
// Each body b moves with axle-midpoint velocity P'_b and yaw rate w_b given
// by x' = f(x) u; a wheel at p_BW (its body's axle frame) then moves with
//   v_B = R_WB^T P'_b + w_b z x p_BW,
// and rolls without slip when it points along v_B (its steering angle) and
// spins at |v_B| / r_eff. For the tractor's front wheels this is the
// Ackermann geometry (AckermannWheelAngles): both wheels' normals meet at the
// instantaneous centre of rotation on the rear-axle line, and each wheel's
// ground speed is the yaw rate times its distance to that centre. Steerable
// trailer wheels get the same treatment from their trailer's motion, which
// the wheel angle alpha sets.
#ifndef PATHWARP_SIM_WHEEL_COMMANDS_H_
#define PATHWARP_SIM_WHEEL_COMMANDS_H_

#include <Eigen/Core>
#include <vector>

#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/sim/mjcf_builder.h"

namespace pathwarp {

// The kinematic model of layout's vehicle in SI units (lengths in m), so that
// x' = f(x) u holds in m, rad and s.
TractorTrailerModel SiModel(const VehicleLayout& layout);

// Commands for every wheel, in the order of WheelCommandMap::wheels().
struct WheelCommands {
  std::vector<double> steer_angle;  // rad, positive left; 0 for unsteered wheels
  std::vector<double> spin_rate;    // rad/s, positive rolling forward
};

// Scratch of WheelCommandMap::Compute (allocation-free after creation).
struct WheelCommandData {
  BodyMotionWork motion;  // UnitSpeedRates' and BodyMotion's buffers
};

class WheelCommandMap {
 public:
  // One wheel of the vehicle with the body it belongs to.
  struct Wheel {
    const WheelLayout* layout = nullptr;
    int body = 0;               // 0: tractor, k: trailer k
    double rolling_radius = 0;  // m: wheel radius minus the static contact sink
  };

  // `layout` must outlive the map.
  explicit WheelCommandMap(const VehicleLayout& layout);

  const TractorTrailerModel& model() const { return model_; }
  // tractor front left, front right, rear left, rear right, then each
  // trailer's left and right wheel
  const std::vector<Wheel>& wheels() const { return wheels_; }
  int num_wheels() const { return static_cast<int>(wheels_.size()); }

  WheelCommandData CreateData() const;

  // Commands for state x and input u of model() (SI: m, rad, m/s, rad/s).
  // Steering angles depend on x only (they are taken at unit forward speed,
  // so they are defined at rest too); spin rates are proportional to the
  // speed input u[0]. `out` is resized on first use.
  void Compute(const Eigen::Ref<const Eigen::VectorXd>& x,
               const Eigen::Ref<const Eigen::VectorXd>& u, WheelCommandData* data,
               WheelCommands* out) const;

  // The bicycle-model steering angle phi that the tractor's front wheel
  // angles (rad) correspond to: the inverse of AckermannWheelAngles, averaged
  // over the two wheels.
  double BicycleAngle(double left_angle, double right_angle) const;

 private:
  const VehicleLayout* layout_;
  TractorTrailerModel model_;
  std::vector<Wheel> wheels_;
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_WHEEL_COMMANDS_H_
