#include "pathwarp/planner/path_cost.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace pathwarp {
namespace {

// smoothing of the lengths' |d|, per wheelbase: each path-point interval
// comes out shorter by at most this (0.0001 wheelbase over 101 points)
constexpr double kLengthEpsPerWheelbase = 1e-6;
// u_eps of the direction indicator tanh(u1 / u_eps): this share of the mean
// |u1| of the feasibility-only plan (floored at a thousandth of a wheelbase
// per unit time), wide enough that a change of direction spans a few path
// points, so the indicator has a gradient wherever the speed crosses zero
constexpr double kSpeedEpsShare = 0.25;
constexpr double kSpeedEpsFloorPerWheelbase = 1e-3;
// rho_c's smoothing of the indicator's changes
constexpr double kCuspDelta = 1e-3;
// exponent and floor of the smooth maximum of the steering rates
constexpr int kPeakExponent = 16;
constexpr double kPeakEps = 1e-3;  // rad per unit normalized time
// floors of the normalizers (path_cost.h)
constexpr double kCuspFloor = 1, kSharpnessFloor = 0.01, kEffortFloor = 1, kPeakFloor = 1;

double Smooth(double x2, double eps) { return std::sqrt(x2 + eps * eps) - eps; }

// The cusp terms of path `d` into t->cusps and t->cusp_sharpness: the
// changes of the direction indicator s_j = tanh(u1_j / speed_eps) between
// path points, alone and times the steering angle's square; when
// `want_gradient`, fc and fs times their gradients are added to *gradient
// (phi: basis scratch, M).
void CuspTerms(const PathIntegrator& integ, const PathData& d, double speed_eps, double fc,
               double fs, bool want_gradient, Eigen::VectorXd* phi, Eigen::VectorXd* gradient,
               ObjectiveTerms* t) {
  const int N = integ.path_points(), M = integ.basis().size();
  for (int j = 0; j + 1 < N; ++j) {
    const double s0 = std::tanh(d.inputs(0, j) / speed_eps);
    const double s1 = std::tanh(d.inputs(0, j + 1) / speed_eps);
    const double delta = s1 - s0;
    const double c = 0.5 * Smooth(delta * delta, kCuspDelta);
    const double phi0 = d.states(TractorTrailerModel::kSteering, j);
    const double phi1 = d.states(TractorTrailerModel::kSteering, j + 1);
    const double q = 0.5 * (phi0 * phi0 + phi1 * phi1);
    t->cusps += c;
    t->cusp_sharpness += c * q;
    if (!want_gradient) continue;
    // dc/ds1 = -dc/ds0 = delta / (2 sqrt(delta^2 + delta_c^2))
    const double dc = 0.5 * delta / std::sqrt(delta * delta + kCuspDelta * kCuspDelta);
    const double k = (fc + fs * q) * dc;  // d(fc c + fs c q)/d(s1)
    integ.basis().Evaluate(integ.path_time(j + 1), *phi);
    gradient->head(M) += k * (1 - s1 * s1) / speed_eps * *phi;
    integ.basis().Evaluate(integ.path_time(j), *phi);
    gradient->head(M) -= k * (1 - s0 * s0) / speed_eps * *phi;
    if (fs != 0) {
      gradient->noalias() += fs * c *
                             (phi0 * d.sensitivity[j].row(TractorTrailerModel::kSteering) +
                              phi1 * d.sensitivity[j + 1].row(TractorTrailerModel::kSteering))
                                 .transpose();
    }
  }
}

// The steering-rate terms of path `d` into t->steering_effort (the
// trapezoidal integral of the rates' squares) and t->peak_steering_rate
// (their smooth maximum); when `want_gradient`, fe and fp times their
// gradients are added to *gradient (phi: basis scratch, M).
void SteeringRateTerms(const PathIntegrator& integ, const PathData& d, double fe, double fp,
                       bool want_gradient, Eigen::VectorXd* phi, Eigen::VectorXd* gradient,
                       ObjectiveTerms* t) {
  const int N = integ.path_points(), M = integ.basis().size(), m = integ.num_inputs();
  const double h = 1.0 / (N - 1);
  double q_sum = 0;
  for (int j = 0; j < N; ++j) {
    const double wj = (j == 0 || j == N - 1) ? 0.5 * h : h;
    for (int i = 1; i < m; ++i) {
      const double u = d.inputs(i, j);
      t->steering_effort += wj * u * u;
      q_sum += wj * std::pow(u * u + kPeakEps * kPeakEps, 0.5 * kPeakExponent);
    }
  }
  t->peak_steering_rate = std::pow(q_sum, 1.0 / kPeakExponent);
  if (!want_gradient) return;
  // d peak / du_ij = Q^(1/p - 1) w_j (u^2 + e^2)^(p/2 - 1) u
  const double peak_scale = std::pow(q_sum, 1.0 / kPeakExponent - 1.0);
  for (int j = 0; j < N; ++j) {
    const double wj = (j == 0 || j == N - 1) ? 0.5 * h : h;
    integ.basis().Evaluate(integ.path_time(j), *phi);
    for (int i = 1; i < m; ++i) {
      const double u = d.inputs(i, j);
      const double du =
          fe * 2 * wj * u +
          fp * peak_scale * wj * std::pow(u * u + kPeakEps * kPeakEps, 0.5 * kPeakExponent - 1) * u;
      gradient->segment(i * M, M) += du * *phi;
    }
  }
}

}  // namespace

PathCost::PathCost(const TractorTrailerModel& model, const PathIntegrator& integrator,
                   const ObjectiveSettings& weights, Eigen::VectorXd x0,
                   const Eigen::VectorXd& reference)
    : model_(&model), integrator_(&integrator), weights_(weights), x0_(std::move(x0)) {
  if (reference.size() != integrator.num_parameters()) {
    throw std::invalid_argument("PathCost: expected " +
                                std::to_string(integrator.num_parameters()) +
                                " coefficients, got " + std::to_string(reference.size()));
  }
  length_eps_ = kLengthEpsPerWheelbase * model.wheelbase();
  PathCostWorkspace ws = CreateWorkspace();
  integrator.Integrate(x0_, reference, &ws.path);
  speed_eps_ = std::max(kSpeedEpsShare * ws.path.inputs.row(0).cwiseAbs().mean(),
                        kSpeedEpsFloorPerWheelbase * model.wheelbase());
  norm_ = ObjectiveTerms{1, 1, 1, 1, 1, 1, 0};
  const ObjectiveTerms t = Terms(reference, &ws, nullptr);
  norm_.length = std::max(t.length, model.wheelbase());
  norm_.trailer_length = std::max(t.trailer_length, model.wheelbase());
  norm_.cusps = std::max(t.cusps, kCuspFloor);
  norm_.cusp_sharpness = std::max(t.cusp_sharpness, kSharpnessFloor);
  norm_.steering_effort = std::max(t.steering_effort, kEffortFloor);
  norm_.peak_steering_rate = std::max(t.peak_steering_rate, kPeakFloor);
}

PathCostWorkspace PathCost::CreateWorkspace() const {
  PathCostWorkspace ws;
  const int N = integrator_->path_points(), P = integrator_->num_parameters();
  ws.path = integrator_->CreateData(/*sensitivity=*/true);
  ws.phi.resize(integrator_->basis().size());
  ws.u.resize(integrator_->num_inputs());
  ws.dp_dx.setZero(2, integrator_->num_states());
  ws.positions.resize(2, N);
  ws.dpos.resize(2, P);
  ws.dpos_prev.resize(2, P);
  return ws;
}

double PathCost::BodyLength(int body, PathCostWorkspace* ws, double weight,
                            Eigen::VectorXd* gradient) const {
  const int N = integrator_->path_points();
  const PathData& d = ws->path;
  double length = 0;
  Eigen::Vector2d p_prev = Eigen::Vector2d::Zero();
  for (int j = 0; j < N; ++j) {
    Eigen::Vector2d p;
    double heading = 0;
    model_->BodyPose(d.states.col(j), body, &p, &heading, gradient ? &ws->dp_dx : nullptr);
    if (gradient) ws->dpos.noalias() = ws->dp_dx * d.sensitivity[j];
    if (j > 0) {
      const Eigen::Vector2d delta = p - p_prev;
      length += Smooth(delta.squaredNorm(), length_eps_);
      if (gradient) {
        const Eigen::Vector2d unit =
            delta / std::sqrt(delta.squaredNorm() + length_eps_ * length_eps_);
        gradient->noalias() += weight * ws->dpos.transpose() * unit;
        gradient->noalias() -= weight * ws->dpos_prev.transpose() * unit;
      }
    }
    p_prev = p;
    if (gradient) ws->dpos_prev.swap(ws->dpos);
  }
  return length;
}

ObjectiveTerms PathCost::Terms(const Eigen::VectorXd& lambda, PathCostWorkspace* ws,
                               Eigen::VectorXd* gradient) const {
  const PathIntegrator& integ = *integrator_;
  if (gradient) {
    integ.IntegrateWithSensitivity(x0_, lambda, &ws->path);
  } else {
    integ.Integrate(x0_, lambda, &ws->path);
  }
  const PathData& d = ws->path;
  const ObjectiveSettings& w = weights_;
  // the gradient of term k enters with w_k / n_k; a zero weight skips it
  auto factor = [&](double weight, double norm) { return gradient ? weight / norm : 0.0; };
  auto wants = [&](double weight) { return gradient != nullptr && weight > 0; };
  ObjectiveTerms t;

  t.length =
      BodyLength(0, ws, factor(w.length, norm_.length), wants(w.length) ? gradient : nullptr);
  const int last = model_->num_trailers();
  t.trailer_length = BodyLength(last, ws, factor(w.trailer_length, norm_.trailer_length),
                                wants(w.trailer_length) ? gradient : nullptr);

  // direction indicator s_j and its changes
  CuspTerms(integ, d, speed_eps_, factor(w.cusps, norm_.cusps),
            factor(w.cusp_sharpness, norm_.cusp_sharpness),
            wants(w.cusps) || wants(w.cusp_sharpness), &ws->phi, gradient, &t);
  // the steering-rate inputs: effort and smooth peak
  SteeringRateTerms(integ, d, factor(w.steering_effort, norm_.steering_effort),
                    factor(w.peak_steering_rate, norm_.peak_steering_rate),
                    wants(w.steering_effort) || wants(w.peak_steering_rate), &ws->phi, gradient,
                    &t);
  return t;
}

ObjectiveTerms PathCost::Evaluate(const Eigen::VectorXd& lambda, PathCostWorkspace* ws,
                                  Eigen::VectorXd* gradient) const {
  if (lambda.size() != integrator_->num_parameters()) {
    throw std::invalid_argument("PathCost: expected " +
                                std::to_string(integrator_->num_parameters()) +
                                " coefficients, got " + std::to_string(lambda.size()));
  }
  if (gradient) gradient->setZero(lambda.size());
  ObjectiveTerms t = Terms(lambda, ws, gradient);
  const ObjectiveSettings& w = weights_;
  t.cost = w.length * t.length / norm_.length +
           w.trailer_length * t.trailer_length / norm_.trailer_length +
           w.cusps * t.cusps / norm_.cusps +
           w.cusp_sharpness * t.cusp_sharpness / norm_.cusp_sharpness +
           w.steering_effort * t.steering_effort / norm_.steering_effort +
           w.peak_steering_rate * t.peak_steering_rate / norm_.peak_steering_rate;
  return t;
}

}  // namespace pathwarp
