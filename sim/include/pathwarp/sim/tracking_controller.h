// Feedback for the replay's `tracking` controller: a finite-horizon,
// time-varying LQR on the planner's own linearization along the reference,
//   e' = A(t) e + B(t) du,  A = d(f(x)u)/dx,  B = f(x)  (vehicle_model.h),
// discretized at a control period h (e_{j+1} = A_d e_j + B_d du_j with
// A_d = I + A h + A^2 h^2 / 2, B_d = (I h + A h^2 / 2) B), with the gains
// from the backward Riccati recursion over the whole reference.
#ifndef PATHWARP_SIM_TRACKING_CONTROLLER_H_
#define PATHWARP_SIM_TRACKING_CONTROLLER_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/sim/reference_trajectory.h"

namespace pathwarp {

// Diagonal LQR weights given as the error sizes that cost 1 (SI units):
// Q_ii = 1 / scale_i^2, R_ii = 1 / scale_i^2.
struct LqrWeights {
  double position = 0.005;        // m, x and y of the tractor's rear axle
  double steering = 0.05;         // rad, steering and trailer wheel angles
  double heading = 0.005;         // rad, every body's heading
  double speed = 0.05;            // m/s, front-wheel speed input
  double steering_rate = 0.5;     // rad/s, steering-rate inputs
  double terminal_factor = 10.0;  // Q_final = terminal_factor * Q

  bool IsValid(std::string* error = nullptr) const;
};

class TrackingController {
 public:
  // Gains along `ref` (which must outlive the controller) for a control
  // period of `steps_per_control` reference steps (>= 1). Throws
  // std::invalid_argument for bad weights or sizes.
  TrackingController(const TractorTrailerModel& model, const ReferenceTrajectory& ref,
                     int steps_per_control, const LqrWeights& weights = {});

  const ReferenceTrajectory& reference() const { return *ref_; }
  int steps_per_control() const { return steps_per_control_; }
  int num_control_steps() const { return static_cast<int>(gains_.size()); }
  // m x n gain of control step j (applied from reference step j * steps_per_control)
  const Eigen::MatrixXd& gain(int j) const { return gains_[j]; }

  // State error x - x_ref (headings wrapped to [-pi, pi]) at reference step k.
  void Error(int k, const Eigen::VectorXd& x, Eigen::VectorXd* e) const;

  // du = -K_j e for the control step j that contains reference step k
  // (k clamped to the reference). `e` and `du` are resized on first use.
  void Feedback(int k, const Eigen::VectorXd& x, Eigen::VectorXd* e, Eigen::VectorXd* du) const;

 private:
  const TractorTrailerModel* model_;
  const ReferenceTrajectory* ref_;
  int steps_per_control_;
  std::vector<Eigen::MatrixXd> gains_;
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_TRACKING_CONTROLLER_H_
