#include "pathwarp/sim/tracking_controller.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pathwarp/planner/math_util.h"

namespace pathwarp {
namespace {}  // namespace

bool LqrWeights::IsValid(std::string* error) const {
  const std::pair<const char*, double> values[] = {{"position", position},
                                                   {"steering", steering},
                                                   {"heading", heading},
                                                   {"speed", speed},
                                                   {"steering_rate", steering_rate},
                                                   {"terminal_factor", terminal_factor}};
  for (const auto& [name, value] : values) {
    if (!(value > 0) || !std::isfinite(value)) {
      if (error) *error = std::string(name) + ": expected > 0, got " + std::to_string(value);
      return false;
    }
  }
  if (error) error->clear();
  return true;
}

TrackingController::TrackingController(const TractorTrailerModel& model,
                                       const ReferenceTrajectory& ref, int steps_per_control,
                                       const LqrWeights& weights)
    : model_(&model), ref_(&ref), steps_per_control_(steps_per_control) {
  std::string error;
  if (!weights.IsValid(&error)) throw std::invalid_argument("LqrWeights: " + error);
  if (steps_per_control < 1) {
    throw std::invalid_argument("TrackingController: expected steps_per_control >= 1, got " +
                                std::to_string(steps_per_control));
  }
  const int n = model.num_states(), m = model.num_inputs();
  if (ref.states.rows() != n || ref.inputs.rows() != m || ref.num_steps() < 1) {
    throw std::invalid_argument("TrackingController: reference does not match the model");
  }

  // weights
  Eigen::VectorXd q(n), r(m);
  for (int i = 0; i < n; ++i) {
    const double scale = i < 2 ? weights.position
                         : i == TractorTrailerModel::kSteering || !model.IsPeriodic(i)
                             ? weights.steering
                             : weights.heading;
    q[i] = 1 / (scale * scale);
  }
  r[0] = 1 / (weights.speed * weights.speed);
  for (int i = 1; i < m; ++i) r[i] = 1 / (weights.steering_rate * weights.steering_rate);
  const Eigen::MatrixXd Q = q.asDiagonal();
  const Eigen::MatrixXd R = r.asDiagonal();

  // backward Riccati recursion over the control steps
  const int steps = (ref.num_steps() + steps_per_control - 1) / steps_per_control;
  gains_.assign(steps, Eigen::MatrixXd::Zero(m, n));
  const double h = steps_per_control * ref.timestep;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd P = weights.terminal_factor * Q;
  Eigen::MatrixXd A(n, n), B(n, m), Ad(n, n), Bd(n, m), BtP(m, n), S(m, m);
  Eigen::VectorXd xdot(n);
  for (int j = steps - 1; j >= 0; --j) {
    const int k = std::min(j * steps_per_control, ref.num_steps());
    model.Evaluate(ref.states.col(k), ref.inputs.col(k), xdot, &A, &B);
    Ad = I + A * h + 0.5 * h * h * A * A;
    Bd = (I * h + 0.5 * h * h * A) * B;
    BtP = Bd.transpose() * P;
    S = R + BtP * Bd;
    gains_[j] = S.ldlt().solve(BtP * Ad);
    P = Q + Ad.transpose() * P * (Ad - Bd * gains_[j]);
    P = 0.5 * (P + P.transpose()).eval();
  }
}

void TrackingController::Error(int k, const Eigen::VectorXd& x, Eigen::VectorXd* e) const {
  k = std::clamp(k, 0, ref_->num_steps());
  *e = x - ref_->states.col(k);
  for (int i = 0; i < e->size(); ++i) {
    if (model_->IsPeriodic(i)) (*e)[i] = WrapAngle((*e)[i]);
  }
}

void TrackingController::Feedback(int k, const Eigen::VectorXd& x, Eigen::VectorXd* e,
                                  Eigen::VectorXd* du) const {
  Error(k, x, e);
  const int j = std::clamp(k / steps_per_control_, 0, num_control_steps() - 1);
  du->noalias() = -gains_[j] * *e;
}

}  // namespace pathwarp
