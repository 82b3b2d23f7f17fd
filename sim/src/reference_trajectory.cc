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

  // x at real time tau + dt from x at tau under `schedule`: the inputs are
  // lambda phi(t(tau)) dt/dtau (scale 1)
  void StepScheduled(const TimeSchedule& schedule, double tau, double dt, Eigen::VectorXd* x) {
    ScheduledInputs(schedule, tau);
    model_.Evaluate(*x, u_, k1_, nullptr, nullptr);
    xs_ = *x + 0.5 * dt * k1_;
    ScheduledInputs(schedule, tau + 0.5 * dt);
    model_.Evaluate(xs_, u_, k2_, nullptr, nullptr);
    xs_ = *x + 0.5 * dt * k2_;
    model_.Evaluate(xs_, u_, k3_, nullptr, nullptr);
    xs_ = *x + dt * k3_;
    ScheduledInputs(schedule, tau + dt);
    model_.Evaluate(xs_, u_, k4_, nullptr, nullptr);
    *x += dt / 6.0 * (k1_ + 2 * k2_ + 2 * k3_ + k4_);
  }

  // real-time inputs at tau under `schedule`
  const Eigen::VectorXd& ScheduledInputs(const TimeSchedule& schedule, double tau) {
    double t = 0, rate = 0;
    schedule.Evaluate(tau, &t, &rate);
    Inputs(t);
    u_ *= rate;
    return u_;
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

namespace {

// the plan sampled at samples + 1 evenly spaced normalized times t: the signed
// ground speed of the fastest driven wheel and the largest |angle-rate input|,
// both per unit normalized time (with SI coefficients: m and rad)
void SampleRates(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                 const Eigen::MatrixXd& lambda, int samples, Eigen::VectorXd* t,
                 Eigen::VectorXd* speed, Eigen::VectorXd* steering) {
  CheckShapes(map, x0, lambda);
  const TractorTrailerModel& model = map.model();
  Rk4 rk4(model, lambda, 1.0);
  WheelCommandData data = map.CreateData();
  WheelCommands commands;
  Eigen::VectorXd x = x0;
  t->resize(samples + 1);
  speed->setZero(samples + 1);
  steering->setZero(samples + 1);
  const double h = 1.0 / samples;
  for (int k = 0; k <= samples; ++k) {
    (*t)[k] = k * h;
    const Eigen::VectorXd& u = rk4.Inputs((*t)[k]);
    if (model.num_inputs() > 1)
      (*steering)[k] = u.tail(model.num_inputs() - 1).cwiseAbs().maxCoeff();
    map.Compute(x, u, &data, &commands);
    for (int i = 0; i < map.num_wheels(); ++i) {
      const WheelCommandMap::Wheel& w = map.wheels()[i];
      if (w.layout->drive_actuator.empty()) continue;
      const double v = commands.spin_rate[i] * w.rolling_radius;
      if (std::abs(v) > std::abs((*speed)[k])) (*speed)[k] = v;
    }
    if (k < samples) rk4.Step(k * h, h, h, &x);
  }
  (*t)[samples] = 1.0;  // exactly, for the schedule's grid
}

}  // namespace

double PeakDrivenWheelSpeed(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                            const Eigen::MatrixXd& lambda, int samples) {
  Eigen::VectorXd t, speed, steering;
  SampleRates(map, x0, lambda, samples, &t, &speed, &steering);
  return speed.cwiseAbs().maxCoeff();
}

namespace {

// steps of `timestep` for a reference of `duration` s (at least 1)
int ReferenceSteps(double duration, double timestep, double max_speed) {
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
  return std::max(1, static_cast<int>(exact_steps));
}

void CheckTimestep(double timestep) {
  if (!(timestep > 0) || !std::isfinite(timestep)) {
    throw std::invalid_argument("reference trajectory: expected a positive timestep, got " +
                                std::to_string(timestep));
  }
}

}  // namespace

ReferenceTrajectory MakeReferenceTrajectory(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                                            const Eigen::MatrixXd& lambda, double max_speed,
                                            double timestep, double min_duration) {
  CheckTimestep(timestep);
  if (!(max_speed > 0) || !std::isfinite(max_speed)) {
    throw std::invalid_argument("reference trajectory: expected a positive max_speed, got " +
                                std::to_string(max_speed));
  }
  const double peak = PeakDrivenWheelSpeed(map, x0, lambda);
  const double duration = std::max(peak / max_speed, min_duration);
  const int steps = ReferenceSteps(duration, timestep, max_speed);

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

ReferenceTrajectory MakeScheduledReference(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                                           const Eigen::MatrixXd& lambda,
                                           const ScheduleLimits& limits, double timestep,
                                           double min_duration, int samples) {
  CheckTimestep(timestep);
  if (std::string e; !limits.IsValid(&e)) throw std::invalid_argument("reference trajectory: " + e);
  if (samples < 1) throw std::invalid_argument("reference trajectory: expected samples >= 1");
  const TractorTrailerModel& model = map.model();

  // the rates along the path per unit normalized time
  Eigen::VectorXd t, speed, steering;
  SampleRates(map, x0, lambda, samples, &t, &speed, &steering);
  if (!speed.allFinite() || !steering.allFinite()) {
    throw std::invalid_argument("reference trajectory: the plan integrates to non-finite states");
  }
  TimeSchedule schedule = TimeOptimalSchedule(t, speed, steering, limits);
  const double wanted = std::max(schedule.duration(), min_duration);
  const int steps = ReferenceSteps(wanted, timestep, limits.max_speed);
  schedule = schedule.Stretched(steps * timestep / schedule.duration());

  ReferenceTrajectory ref;
  ref.timestep = timestep;
  ref.duration = steps * timestep;
  ref.scheduled = true;
  ref.states.resize(model.num_states(), steps + 1);
  ref.inputs.resize(model.num_inputs(), steps + 1);
  Rk4 rk4(model, lambda, 1.0);
  Eigen::VectorXd x = x0;
  for (int k = 0; k <= steps; ++k) {
    ref.states.col(k) = x;
    ref.inputs.col(k) = rk4.ScheduledInputs(schedule, k * timestep);
    if (k < steps) rk4.StepScheduled(schedule, k * timestep, timestep, &x);
  }
  if (!ref.states.allFinite()) {
    throw std::invalid_argument("reference trajectory: the plan integrates to non-finite states");
  }
  return ref;
}

ReferenceTrajectory MakeScenarioReference(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                                          const Eigen::MatrixXd& lambda,
                                          const SimulationSettings& simulation, double timestep) {
  if (simulation.max_acceleration > 0) {
    return MakeScheduledReference(
        map, x0, lambda,
        {simulation.max_speed, simulation.max_acceleration, simulation.max_steering_rate},
        timestep);
  }
  return MakeReferenceTrajectory(map, x0, lambda, simulation.max_speed, timestep);
}

}  // namespace pathwarp
