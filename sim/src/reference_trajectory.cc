#include "pathwarp/sim/reference_trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace pathwarp {
namespace {

// classical RK4 of x' = f(x) u(t) over normalized time with u = scale * lambda phi(t)
class Rk4 {
 public:
  Rk4(const KinematicModel& model, const Eigen::MatrixXd& lambda, double scale)
      : model_(model),
        lambda_(lambda),
        scale_(scale),
        basis_(static_cast<int>(lambda.cols() - 1) / 2),
        phi_(basis_.size()),
        u_(model.num_inputs()),
        k1_(model.num_states()),
        k2_(model.num_states()),
        k3_(model.num_states()),
        k4_(model.num_states()),
        xs_(model.num_states()) {}

  // u at normalized time t
  const Eigen::VectorXd& Inputs(double t) {
    basis_.Evaluate(t, phi_);
    u_.noalias() = scale_ * (lambda_ * phi_);
    return u_;
  }

  // x at normalized time t + h from x at t; the step's length h is in normalized time,
  // `dt` the same step in the time of the derivative (h / scale)
  void Step(double t, double h, double dt, Eigen::VectorXd* x) {
    model_.Evaluate(*x, Inputs(t), k1_, nullptr, nullptr);
    xs_ = *x + 0.5 * dt * k1_;
    model_.Evaluate(xs_, Inputs(t + 0.5 * h), k2_, nullptr, nullptr);
    xs_ = *x + 0.5 * dt * k2_;
    model_.Evaluate(xs_, Inputs(t + 0.5 * h), k3_, nullptr, nullptr);
    xs_ = *x + dt * k3_;
    model_.Evaluate(xs_, Inputs(t + h), k4_, nullptr, nullptr);
    *x += dt / 6.0 * (k1_ + 2 * k2_ + 2 * k3_ + k4_);
  }

 private:
  const KinematicModel& model_;
  const Eigen::MatrixXd& lambda_;
  double scale_;
  FourierBasis basis_;
  Eigen::VectorXd phi_, u_, k1_, k2_, k3_, k4_, xs_;
};

void CheckShapes(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                 const Eigen::MatrixXd& lambda) {
  const TractorTrailerModel& model = map.model();
  if (x0.size() != model.num_states()) {
    throw std::invalid_argument("reference trajectory: expected a start state of " +
                                std::to_string(model.num_states()) + " components, got " +
                                std::to_string(x0.size()));
  }
  if (lambda.rows() != model.num_inputs() || lambda.cols() < 1 || lambda.cols() % 2 != 1) {
    throw std::invalid_argument("reference trajectory: expected coefficients of " +
                                std::to_string(model.num_inputs()) +
                                " rows and 2K+1 columns, got " + std::to_string(lambda.rows()) +
                                " x " + std::to_string(lambda.cols()));
  }
  if (!x0.allFinite() || !lambda.allFinite()) {
    throw std::invalid_argument("reference trajectory: non-finite start state or coefficients");
  }
}

}  // namespace

Eigen::VectorXd StateToSi(const Eigen::VectorXd& x, double meters_per_unit) {
  Eigen::VectorXd si = x;
  si.head(2) *= meters_per_unit;
  return si;
}

Eigen::MatrixXd CoefficientsToSi(const Eigen::MatrixXd& coefficients, double meters_per_unit) {
  Eigen::MatrixXd si = coefficients;
  si.row(0) *= meters_per_unit;
  return si;
}

double PeakDrivenWheelSpeed(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                            const Eigen::MatrixXd& lambda, int samples) {
  CheckShapes(map, x0, lambda);
  Rk4 rk4(map.model(), lambda, 1.0);
  WheelCommandData data = map.CreateData();
  WheelCommands commands;
  Eigen::VectorXd x = x0;
  double peak = 0;
  const double h = 1.0 / samples;
  for (int k = 0; k <= samples; ++k) {
    const double t = k * h;
    map.Compute(x, rk4.Inputs(t), &data, &commands);
    for (int i = 0; i < map.num_wheels(); ++i) {
      const WheelCommandMap::Wheel& w = map.wheels()[i];
      if (w.layout->drive_actuator.empty()) continue;
      peak = std::max(peak, std::abs(commands.spin_rate[i]) * w.rolling_radius);
    }
    if (k < samples) rk4.Step(t, h, h, &x);
  }
  return peak;
}

ReferenceTrajectory MakeReferenceTrajectory(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                                            const Eigen::MatrixXd& lambda, double max_speed,
                                            double timestep, double min_duration) {
  if (!(timestep > 0) || !std::isfinite(timestep)) {
    throw std::invalid_argument("reference trajectory: expected a positive timestep, got " +
                                std::to_string(timestep));
  }
  if (!(max_speed > 0) || !std::isfinite(max_speed)) {
    throw std::invalid_argument("reference trajectory: expected a positive max_speed, got " +
                                std::to_string(max_speed));
  }
  const double peak = PeakDrivenWheelSpeed(map, x0, lambda);
  const double duration = std::max(peak / max_speed, min_duration);
  const double exact_steps = std::ceil(duration / timestep - 1e-9);
  if (!(exact_steps <= kMaxReferenceSteps)) {
    char text[240];
    std::snprintf(text, sizeof(text),
                  "the plan would take %.3g s at max_speed %.3g m/s: %.3g steps of %.3g s, more "
                  "than the maximum of %d (check the coefficients, simulation.max_speed and "
                  "simulation.timestep)",
                  duration, max_speed, exact_steps, timestep, kMaxReferenceSteps);
    throw std::invalid_argument(text);
  }
  const int steps = std::max(1, static_cast<int>(exact_steps));

  ReferenceTrajectory ref;
  ref.timestep = timestep;
  ref.duration = steps * timestep;
  const TractorTrailerModel& model = map.model();
  ref.states.resize(model.num_states(), steps + 1);
  ref.inputs.resize(model.num_inputs(), steps + 1);
  // real-time inputs are lambda phi(t_s / T) / T
  Rk4 rk4(model, lambda, 1.0 / ref.duration);
  const double h = 1.0 / steps;
  Eigen::VectorXd x = x0;
  for (int k = 0; k <= steps; ++k) {
    ref.states.col(k) = x;
    ref.inputs.col(k) = rk4.Inputs(k * h);
    if (k < steps) rk4.Step(k * h, h, timestep, &x);
  }
  if (!ref.states.allFinite()) {
    throw std::invalid_argument("reference trajectory: the plan integrates to non-finite states");
  }
  return ref;
}

}  // namespace pathwarp
