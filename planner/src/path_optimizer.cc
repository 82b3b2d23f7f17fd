#include "pathwarp/planner/path_optimizer.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <future>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/path_problem.h"
#include "pathwarp/planner/seed_portfolio.h"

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
// floors of the normalizers (path_optimizer.h)
// the null-space step's own projection onto the equality rows: at most this
// many Newton steps, until the end-point error is this share of the tolerance
constexpr int kEqualityNewtonSteps = 4;
constexpr double kEqualityShare = 0.01;
// L-BFGS pairs kept
constexpr int kMemory = 6;
// how many blocking directions the descent keeps clear of
constexpr int kMaxBlocking = 8;
constexpr double kCuspFloor = 1, kSharpnessFloor = 0.01, kEffortFloor = 1, kPeakFloor = 1;
// dense samples per path-point interval of the clearance certificate a trial
// must keep (Descent::ClearanceOf): four times the refiner's, so that the
// certificate's lower bound between samples, (c_j + c_j+1 - motion) / 2, is
// within an eighth of the refiner's per-sample motion of the true clearance
constexpr int kClearanceFactor = 40;

double Smooth(double x2, double eps) { return std::sqrt(x2 + eps * eps) - eps; }

// the angles the envelope keeps: i = 0 the steering angle, 1..T the hitch
// angles, T + 1..2T the trailer wheel angles (0 for a trailer without)
int NumEnvelopeAngles(const TractorTrailerModel& model) { return 1 + 2 * model.num_trailers(); }

// angle i at path point j of `states` (n x N)
double EnvelopeAngle(const TractorTrailerModel& model, const Eigen::MatrixXd& states, int i,
                     int j) {
  const int T = model.num_trailers();
  if (i == 0) return states(TractorTrailerModel::kSteering, j);
  if (i <= T) return states(model.heading_index(i - 1), j) - states(model.heading_index(i), j);
  const int a = model.trailer_steering_index(i - T);
  return a >= 0 ? states(a, j) : 0.0;
}

// the largest |angle| over the path points
Eigen::VectorXd EnvelopePeaks(const TractorTrailerModel& model, const Eigen::MatrixXd& states) {
  Eigen::VectorXd peaks = Eigen::VectorXd::Zero(NumEnvelopeAngles(model));
  for (int j = 0; j < states.cols(); ++j)
    for (int i = 0; i < peaks.size(); ++i)
      peaks[i] = std::max(peaks[i], std::abs(EnvelopeAngle(model, states, i, j)));
  return peaks;
}

// d(angle i)/dlambda (P) at path point j of `path` (with sensitivities), for
// the angles of EnvelopePeaks
Eigen::VectorXd EnvelopeGradient(const TractorTrailerModel& model, const PathData& path, int i,
                                 int j) {
  const int T = model.num_trailers();
  const Eigen::MatrixXd& S = path.sensitivity[j];
  if (i == 0) return S.row(TractorTrailerModel::kSteering).transpose();
  if (i <= T)
    return (S.row(model.heading_index(i - 1)) - S.row(model.heading_index(i))).transpose();
  return S.row(model.trailer_steering_index(i - T)).transpose();
}

// the angle (index of EnvelopePeaks) and path point where `states` exceed
// `caps` most; false when they keep within them
bool WorstEnvelopeExcess(const TractorTrailerModel& model, const Eigen::MatrixXd& states,
                         const Eigen::VectorXd& caps, int* angle, int* point) {
  double worst = 1e-9;
  bool found = false;
  for (int j = 0; j < states.cols(); ++j) {
    for (int i = 0; i < caps.size(); ++i) {
      const double excess = std::abs(EnvelopeAngle(model, states, i, j)) - caps[i];
      if (excess > worst) {
        worst = excess;
        *angle = i;
        *point = j;
        found = true;
      }
    }
  }
  return found;
}

// the envelope of the plan with peaks `peaks`: no cap where the scenario
// limits the angle (the refiner's verdict holds the limit), else the larger
// of the peak and the vehicle's physical range when it gives one
Eigen::VectorXd EnvelopeCaps(const Scenario& s, const Eigen::VectorXd& peaks) {
  const int T = s.vehicle.num_trailers();
  Eigen::VectorXd caps = peaks;
  const auto cap = [&](const std::optional<double>& limit, double physical, int i) {
    if (limit) {
      caps[i] = std::numeric_limits<double>::infinity();
    } else if (physical > 0) {
      caps[i] = std::max(caps[i], physical);
    }
  };
  cap(s.limits.steering, s.vehicle.tractor.max_steering, 0);
  for (int k = 1; k <= T; ++k) {
    cap(s.limits.jackknife, 0, k);
    cap(s.limits.trailer_steering, s.vehicle.trailers[k - 1].max_steering, T + k);
  }
  return caps;
}

// The caps on each steerable trailer's wheels (TrailerWheelAngle; index k =
// trailer k, +infinity where nothing caps them): the larger of the wheel
// angle the reference needs at its path points and the Ackermann angle of the
// inner wheel at the wheel angle's range (the physical one, else the limit),
// within the tolerance as every limit. The replay's model puts the joint's
// stop at that Ackermann angle plus a margin (sim/src/vehicle_layout.cc).
// The wheel angle's own limit does not hold the wheels: where the tractor's
// motion turns the trailer they need more than its Ackermann angle
// (stt-dock-011: 35.8 deg at a wheel whose joint stops at 35.7, the wheel
// angle within 30 deg).
Eigen::VectorXd WheelCaps(const Scenario& s, const TractorTrailerModel& model,
                          const Eigen::MatrixXd& reference_states, BodyMotionWork* work) {
  const int T = model.num_trailers();
  Eigen::VectorXd caps = Eigen::VectorXd::Constant(T + 1, std::numeric_limits<double>::infinity());
  for (int k = 1; k <= T; ++k) {
    const TrailerGeometry& g = s.vehicle.trailers[k - 1];
    const double range = g.max_steering > 0          ? g.max_steering
                         : s.limits.trailer_steering ? std::abs(*s.limits.trailer_steering)
                                                     : 0.0;
    if (model.trailer_steering_index(k) < 0 || !(range > 0)) continue;
    const double track = g.track > 0 ? g.track : s.vehicle.tractor.track;
    const auto [inner, outer] = AckermannWheelAngles(g.length, track, range);
    caps[k] = std::max(std::abs(inner), std::abs(outer)) + s.planner.tolerance;
    for (int j = 0; j < reference_states.cols(); ++j)
      caps[k] =
          std::max(caps[k], TrailerWheelAngle(model, reference_states.col(j), k, track, work));
  }
  return caps;
}

// whether a steerable trailer's wheels need more than `caps` (WheelCaps) at a
// path point of `states`
bool WheelsOutside(const Scenario& s, const TractorTrailerModel& model,
                   const Eigen::MatrixXd& states, const Eigen::VectorXd& caps,
                   BodyMotionWork* work) {
  for (int k = 1; k < caps.size(); ++k) {
    if (!std::isfinite(caps[k])) continue;
    const TrailerGeometry& g = s.vehicle.trailers[k - 1];
    const double track = g.track > 0 ? g.track : s.vehicle.tractor.track;
    for (int j = 0; j < states.cols(); ++j) {
      if (TrailerWheelAngle(model, states.col(j), k, track, work) > caps[k] + 1e-9) return true;
    }
  }
  return false;
}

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

using Clock = std::chrono::steady_clock;
// OptimizePath's message when its start leaves the reference's envelope, or
// comes closer to an obstacle than the trials may (Descent::clearance_floor)
constexpr char kStartOutside[] = "the start leaves the reference's envelope";
constexpr char kStartTooClose[] =
    "the start comes closer to an obstacle than the reference and the required clearance";
double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// why OptimizePath stops before a trial step, or null
const char* StopReason(double left, int iterations, double step, const OptimizeOptions& options) {
  if (left <= 0) return "time budget reached";
  if (iterations >= options.max_iterations) return "iteration limit reached";
  if (step < options.min_step) return "no step length decreased the cost";
  return nullptr;
}

// The L-BFGS two-loop recursion on the accepted steps memory_s and their
// gradient changes memory_y (not empty), applied to *dir.
void LbfgsDirection(const std::vector<Eigen::VectorXd>& memory_s,
                    const std::vector<Eigen::VectorXd>& memory_y, Eigen::VectorXd* dir_io) {
  Eigen::VectorXd& dir = *dir_io;
  const int h = static_cast<int>(memory_s.size());
  std::vector<double> alpha(h);
  for (int i = h - 1; i >= 0; --i) {
    alpha[i] = memory_s[i].dot(dir) / memory_s[i].dot(memory_y[i]);
    dir -= alpha[i] * memory_y[i];
  }
  dir *= memory_s.back().dot(memory_y.back()) / memory_y.back().squaredNorm();
  for (int i = 0; i < h; ++i) {
    const double beta = memory_y[i].dot(dir) / memory_s[i].dot(memory_y[i]);
    dir += (alpha[i] - beta) * memory_s[i];
  }
}

// Appends `v` normalized to `list` (when not zero), keeping the latest `keep`.
void PushNormalized(const Eigen::VectorXd& v, int keep, std::vector<Eigen::VectorXd>* list) {
  if (!(v.norm() > 0)) return;
  list->push_back(v.normalized());
  if (static_cast<int>(list->size()) > keep) list->erase(list->begin());
}

// The state of OptimizePath's descent, in scaled coefficients (the solver's
// lambda_i / s_i): the directions the refiner's Newton pushed rejected
// trials back along (unit length: the normals of the limits and obstacles
// the descent runs into; the step keeps clear of the latest kMaxBlocking),
// the L-BFGS memory (accepted steps and gradient changes), the current cost
// and step length, and every buffer.
struct Descent {
  Descent(const PathRefiner& refiner, const PathCost& cost, const PathProblem& equalities,
          const Eigen::VectorXd& reference, const Eigen::VectorXd& lambda, double initial_step)
      : refiner(refiner),
        cost(cost),
        equalities(equalities),
        R(equalities.num_residuals()),
        P(refiner.integrator().num_parameters()),
        ws(cost.CreateWorkspace()),
        pws(equalities.CreateWorkspace()),
        r(R),
        y(R),
        gs(P),
        dir(P),
        grad(P),
        trial_grad(P),
        trial(P),
        before_refine(P),
        scale(P),
        wheel_work(refiner.model()),
        G(R, P),
        Gs(R, P),
        GGt(R, R),
        step(initial_step) {
    const int M = refiner.integrator().basis().size();
    const Eigen::VectorXd input_scale = refiner.model().InputScale();
    for (int i = 0; i < input_scale.size(); ++i)
      scale.segment(i * M, M).setConstant(input_scale[i]);
    cost.Evaluate(reference, &ws);
    caps = EnvelopeCaps(refiner.scenario(), EnvelopePeaks(refiner.model(), ws.path.states));
    wheel_caps = WheelCaps(refiner.scenario(), refiner.model(), ws.path.states, &wheel_work);
    current = cost.Evaluate(lambda, &ws, &grad);
    int angle = 0, point = 0;
    start_outside =
        WorstEnvelopeExcess(refiner.model(), ws.path.states, caps, &angle, &point) ||
        WheelsOutside(refiner.scenario(), refiner.model(), ws.path.states, wheel_caps, &wheel_work);
    clearance_floor = std::min(refiner.RequiredClearance(), ClearanceOf(reference));
    // (the reference itself keeps the floor by definition)
    start_too_close =
        !start_outside && lambda != reference && ClearanceOf(lambda) < clearance_floor;
  }

  // A lower bound on the distance of the bodies to the obstacles over the
  // whole path of `coefficients`, in continuous time (DenseCheck's
  // certificate on kClearanceFactor samples per interval; +infinity without
  // obstacles). The refiner's verdict asks the required clearance only at
  // its own samples, and between them only no overlap: a descent that
  // presses a body against an obstacle corner ends with samples that keep
  // the clearance on either side of a corner that passes within a
  // millimetre, and the replay's tracking error hits it (car-parallel-028,
  // docs/performance.md). So a trial keeps clearance_floor everywhere: the
  // required clearance, or the reference's own clearance when it keeps less.
  double ClearanceOf(const Eigen::VectorXd& coefficients) const {
    return DenseCheck(refiner.scenario(), refiner.model(), coefficients, kClearanceFactor)
        .min_clearance_bound;
  }

  // The direction into dir and its length: the quasi-Newton direction
  // (L-BFGS on the accepted steps) projected onto the null space of G and of
  // the blocking directions, -(I - A^T (A A^T)^-1 A) H gs; the projected
  // gradient when that is no descent.
  double Direction(const Eigen::VectorXd& lambda) {
    equalities.ResidualAndJacobian(lambda, &pws, r, G);
    const int nb = static_cast<int>(blocking.size());
    A.resize(R + nb, P);
    A.topRows(R).noalias() = G * scale.asDiagonal();
    for (int b = 0; b < nb; ++b) A.row(R + b) = blocking[b].transpose();
    gs = grad.cwiseProduct(scale);
    AAt.noalias() = A * A.transpose();
    AAt.diagonal().array() += 1e-12 * std::max(AAt.trace(), 1e-300);
    const auto ldlt = AAt.ldlt();
    dir = -gs;
    if (!memory_s.empty()) LbfgsDirection(memory_s, memory_y, &dir);
    dir -= A.transpose() * ldlt.solve(A * dir);
    if (!(dir.dot(gs) < 0)) {
      memory_s.clear();
      memory_y.clear();
      dir = -gs;
      dir -= A.transpose() * ldlt.solve(A * dir);
    }
    return dir.norm();
  }

  // The trial point: the quasi-Newton step, or the steepest one of length
  // `step`, capped at `step`; then back onto the equality rows by Newton with
  // the minimum-norm step (the paper's iteration on the end point alone), to
  // well inside the tolerance: the refiner's Newton then has no end-point
  // error to remove (it would stop at the tolerance's edge, and the next step
  // would cross it again), and acts only where a limit or an obstacle needs it.
  void Trial(const Eigen::VectorXd& lambda, double norm, double tolerance, int iteration,
             const std::function<void(const OptimizeTrial&)>& callback) {
    const double length = memory_s.empty() ? step : std::min(step, norm);
    trial = lambda + (length / norm) * dir.cwiseProduct(scale);
    for (int k = 0; k < kEqualityNewtonSteps; ++k) {
      const PathMetrics pm = equalities.ResidualAndJacobian(trial, &pws, r, G);
      if (k == 0 && callback) callback({iteration, length, pm.end_point_error});
      if (pm.end_point_error <= kEqualityShare * tolerance) break;
      Gs.noalias() = G * scale.asDiagonal();
      GGt.noalias() = Gs * Gs.transpose();
      GGt.diagonal().array() += 1e-12 * std::max(GGt.trace(), 1e-300);
      y = GGt.ldlt().solve(r);
      dir.noalias() = Gs.transpose() * y;
      trial -= dir.cwiseProduct(scale);
    }
    before_refine = trial;
  }

  // The verdict on the refined trial (rs): accepted into *lambda when it
  // converged, lowers the cost and keeps within the envelope; the step grows
  // after an acceptance and shrinks otherwise, and what blocked the trial
  // joins the blocking directions.
  void Judge(const RefineSummary& rs, const OptimizeOptions& options, Eigen::VectorXd* lambda,
             OptimizeSummary* out) {
    const bool converged = rs.solver.status == SolverStatus::kConverged;
    bool accepted = false;
    if (converged) {
      const ObjectiveTerms t = cost.Evaluate(trial, &ws, &trial_grad);
      int angle = 0, point = 0;
      const bool outside =
          WorstEnvelopeExcess(refiner.model(), ws.path.states, caps, &angle, &point);
      // the angle's gradient where it left the envelope blocks the next steps
      if (outside) {
        PushNormalized(EnvelopeGradient(refiner.model(), ws.path, angle, point).cwiseProduct(scale),
                       kMaxBlocking, &blocking);
      }
      if (t.cost < current.cost && !outside &&
          !WheelsOutside(refiner.scenario(), refiner.model(), ws.path.states, wheel_caps,
                         &wheel_work) &&
          ClearanceOf(trial) >= clearance_floor) {
        Accept(t, rs, options, lambda, out);
        accepted = true;
      }
    }
    if (!accepted) step *= 0.3;
    // a converged trial that the refiner's Newton had to push back, and that
    // lost more than it gained: the push is the normal of a limit or an
    // obstacle in the way, and the next steps keep clear of it
    if (!accepted && converged && rs.solver.iterations > 0)
      PushNormalized((trial - before_refine).cwiseQuotient(scale), kMaxBlocking, &blocking);
  }

  // takes the trial (cost terms t) as the new iterate
  void Accept(const ObjectiveTerms& t, const RefineSummary& rs, const OptimizeOptions& options,
              Eigen::VectorXd* lambda, OptimizeSummary* out) {
    const double improvement = (current.cost - t.cost) / std::max(current.cost, 1e-12);
    // the curvature pair of this step (scaled coefficients)
    Eigen::VectorXd ds = (trial - *lambda).cwiseQuotient(scale);
    Eigen::VectorXd dg = trial_grad.cwiseProduct(scale) - gs;
    if (ds.dot(dg) > 1e-12 * ds.norm() * dg.norm()) {
      memory_s.push_back(std::move(ds));
      memory_y.push_back(std::move(dg));
      if (static_cast<int>(memory_s.size()) > kMemory) {
        memory_s.erase(memory_s.begin());
        memory_y.erase(memory_y.begin());
      }
    }
    *lambda = trial;
    current = t;
    grad.swap(trial_grad);
    out->end_point_error = rs.solver.end_point_error;
    out->max_violation = rs.solver.max_violation;
    ++out->accepted;
    step *= 1.5;
    small = improvement < options.min_relative_improvement ? small + 1 : 0;
  }

  const PathRefiner& refiner;
  const PathCost& cost;
  const PathProblem& equalities;
  const int R, P;
  PathCostWorkspace ws;
  PathWorkspace pws;
  Eigen::VectorXd r, y, gs, dir, grad, trial_grad, trial, before_refine, scale, caps;
  BodyMotionWork wheel_work;
  Eigen::VectorXd wheel_caps;    // WheelCaps of the reference
  bool start_outside = false;    // the start itself leaves the reference's envelope
  bool start_too_close = false;  // the start keeps less than clearance_floor
  double clearance_floor = 0;    // ClearanceOf every accepted trial (see there)
  Eigen::MatrixXd G, Gs, GGt, A, AAt;
  std::vector<Eigen::VectorXd> blocking, memory_s, memory_y;
  ObjectiveTerms current;
  double step;
  int small = 0;  // accepted steps in a row that improved too little
};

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

bool OptimizeOptions::IsValid(std::string* error) const {
  if (!(time_budget_s > 0) || !std::isfinite(time_budget_s)) {
    return Invalid(error,
                   "time_budget_s: expected a positive number, got " + FormatNumber(time_budget_s));
  }
  if (max_iterations < 0) {
    return Invalid(error, "max_iterations: expected >= 0, got " + std::to_string(max_iterations));
  }
  if (!(initial_step > 0) || !std::isfinite(initial_step)) {
    return Invalid(error,
                   "initial_step: expected a positive number, got " + FormatNumber(initial_step));
  }
  if (!(min_step > 0)) {
    return Invalid(error, "min_step: expected a positive number, got " + FormatNumber(min_step));
  }
  if (!(min_relative_improvement >= 0)) {
    return Invalid(error, "min_relative_improvement: expected >= 0, got " +
                              FormatNumber(min_relative_improvement));
  }
  if (patience < 1) {
    return Invalid(error, "patience: expected at least 1, got " + std::to_string(patience));
  }
  if (trial_newton_iterations < 1) {
    return Invalid(error, "trial_newton_iterations: expected at least 1, got " +
                              std::to_string(trial_newton_iterations));
  }
  return true;
}

OptimizeSummary OptimizePath(const PathRefiner& refiner, const ObjectiveSettings& weights,
                             Eigen::VectorXd* lambda, const OptimizeOptions& options) {
  if (lambda->size() != refiner.integrator().num_parameters()) {
    throw std::invalid_argument("OptimizePath: expected " +
                                std::to_string(refiner.integrator().num_parameters()) +
                                " coefficients, got " + std::to_string(lambda->size()));
  }
  const Eigen::VectorXd reference = *lambda;
  return OptimizePath(refiner, weights, reference, lambda, options);
}

OptimizeSummary OptimizePath(const PathRefiner& refiner, const ObjectiveSettings& weights,
                             const Eigen::VectorXd& reference, Eigen::VectorXd* lambda,
                             const OptimizeOptions& options) {
  const auto t0 = Clock::now();
  if (std::string e; !options.IsValid(&e)) throw std::invalid_argument("OptimizeOptions: " + e);
  const Scenario& s = refiner.scenario();
  const PathIntegrator& integ = refiner.integrator();
  const int P = integ.num_parameters(), M = integ.basis().size();
  if (lambda->size() != P || reference.size() != P) {
    throw std::invalid_argument("OptimizePath: expected " + std::to_string(P) +
                                " coefficients, got " + std::to_string(lambda->size()) +
                                " and a reference of " + std::to_string(reference.size()));
  }
  OptimizeSummary out;
  out.ran = true;
  const PathCost cost(refiner.model(), integ, weights, s.start, reference);

  // the equality rows: the end point and, for rest to rest, u1(0) = u1(1) = 0
  // (the refiner's own linear equality)
  PathProblem equalities(integ, s.start, s.goal);
  if (s.planner.rest_to_rest) {
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(1, P);
    E.row(0).head(M) = integ.basis().EndValueFunctional();
    equalities.SetLinearEqualities(E);
  }
  Descent descent(refiner, cost, equalities, reference, *lambda, options.initial_step);
  out.before = descent.current;
  if (descent.start_outside || descent.start_too_close) {
    out.message = descent.start_outside ? kStartOutside : kStartTooClose;
    out.after = descent.current;
    out.time_ms = 1e3 * SecondsSince(t0);
    return out;
  }
  while (true) {
    // stop tests: time budget, iteration limit, step length
    const double left = options.time_budget_s - SecondsSince(t0);
    if (const char* why = StopReason(left, out.iterations, descent.step, options)) {
      out.message = why;
      break;
    }
    // the direction, a step along it back onto the equality rows, the
    // refiner's Newton from there, and the verdict on the trial
    const double norm = descent.Direction(*lambda);
    if (!(norm > 0) || !std::isfinite(norm)) {
      out.message = "the cost gradient vanishes in the null space";
      break;
    }
    ++out.iterations;
    descent.Trial(*lambda, norm, s.planner.tolerance, out.iterations, options.trial_callback);
    const RefineSummary rs = refiner.Refine(&descent.trial, left, options.trial_newton_iterations);
    out.newton_iterations += rs.solver.iterations;
    descent.Judge(rs, options, lambda, &out);
    if (descent.small >= options.patience) {
      out.message = "the cost stopped improving";
      break;
    }
  }
  out.after = descent.current;
  out.time_ms = 1e3 * SecondsSince(t0);
  return out;
}

HybridAStarOptions LengthSearchOptions(int k, bool trailers, double time_limit_s) {
  HybridAStarOptions o;
  o.reverse_cost = 1.0;
  o.switch_per_width = 0.5;
  o.heuristic_weight = k == 0 ? 1.5 : trailers ? 2.0 : 1.0;
  o.time_limit_s = std::max(time_limit_s, 1e-3);
  return o;
}

namespace {

struct StartResult {
  OptimizeStart record;
  OptimizeSummary summary;
  Eigen::VectorXd lambda;
};

// One other start (LengthSearchOptions(k)) until `deadline`: search (half of
// the time left), fit, refine, descend, into *r.
void RunOtherStart(const PathRefiner& refiner, const PathRefiner& near,
                   const Eigen::VectorXd& reference, int k, Clock::time_point deadline,
                   StartResult* r_out) {
  const auto ts = Clock::now();
  const Scenario& s = refiner.scenario();
  StartResult& r = *r_out;
  const auto left = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
  SearchSeed seed = MakeSearchSeed(
      near, LengthSearchOptions(k, refiner.model().num_trailers() > 0, 0.5 * left()));
  r.record.search_length = seed.search.length;
  // refined as the seed stage refines its search seeds, then `refiner`'s
  // own verdict (OptimizePath's precondition)
  RefineSummary rs;
  const auto refined = [&](const PathRefiner& by) {
    rs = by.Refine(&seed.lambda, std::max(left(), 1e-3));
    return rs.solver.status == SolverStatus::kConverged;
  };
  if (!seed.search.found) {
    r.record.message = "search: " + seed.search.message;
  } else if (!refined(near) || !refined(refiner)) {
    r.record.message = std::string("refinement: ") + SolverStatusName(rs.solver.status);
  } else {
    OptimizeOptions options;
    options.time_budget_s = std::max(left(), 1e-3);
    r.lambda = seed.lambda;
    r.summary = OptimizePath(refiner, s.planner.objective, reference, &r.lambda, options);
    if (r.summary.accepted == 0) {
      r.summary.end_point_error = rs.solver.end_point_error;
      r.summary.max_violation = rs.solver.max_violation;
    }
    r.record.message = r.summary.message;
    if (r.summary.message != kStartOutside && r.summary.message != kStartTooClose) {
      r.record.descended = true;
      r.record.cost = r.summary.after.cost;
      r.record.accepted = r.summary.accepted;
    }
  }
  r.record.time_ms = 1e3 * SecondsSince(ts);
}

// The other starts still to run: each thread of the stage takes the next one
// not taken (`next`) until none is left; after `deadline` a start taken is
// only recorded. A thread builds its narrow-scale refiner (the search
// seeds', kSearchSeedCollisionScale) when it takes its first start.
void RunOtherStarts(const PathRefiner& refiner, const Eigen::VectorXd& reference,
                    Clock::time_point deadline, std::atomic<int>* next,
                    std::vector<StartResult>* out) {
  std::unique_ptr<PathRefiner> near;
  for (int k = (*next)++; k < static_cast<int>(out->size()); k = (*next)++) {
    StartResult& r = (*out)[k];
    r.record.start = "length-search-" + std::to_string(k + 1);
    if (Clock::now() >= deadline) {
      r.record.message = "no time left";
      continue;
    }
    if (!near) {
      RefineOptions near_options;
      near_options.collision_scale_per_width = kSearchSeedCollisionScale;
      near = std::make_unique<PathRefiner>(refiner.scenario(), near_options);
    }
    RunOtherStart(refiner, *near, reference, k, deadline, &r);
  }
}

}  // namespace

void RunOptimizationStage(const PathRefiner& refiner, double time_left_s, Eigen::VectorXd* lambda,
                          Plan* plan) {
  const ObjectiveSettings& objective = refiner.scenario().planner.objective;
  if (plan->summary.status != SolverStatus::kConverged || !objective.enabled()) return;
  const PathIntegrator& integ = refiner.integrator();
  const int m = integ.num_inputs(), M = integ.basis().size();
  PathData data = integ.CreateData(/*sensitivity=*/false);
  integ.Integrate(refiner.scenario().start, *lambda, &data);
  plan->feasible_states = data.states.transpose();
  plan->feasible_coefficients.resize(m, M);
  for (int i = 0; i < m; ++i)
    plan->feasible_coefficients.row(i) = lambda->segment(i * M, M).transpose();
  const auto t0 = Clock::now();
  const double budget_s = std::max(std::min(objective.time_budget, time_left_s), 1e-3);
  const Eigen::VectorXd reference = *lambda;
  // the other starts on a second thread, the feasibility-only plan's descent
  // here; then this thread takes the other starts not yet taken
  const auto deadline =
      t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget_s));
  std::vector<StartResult> results(objective.restarts);
  std::atomic<int> next{0};
  std::future<void> others;
  if (objective.restarts > 0) {
    others = std::async(std::launch::async, RunOtherStarts, std::cref(refiner),
                        std::cref(reference), deadline, &next, &results);
  }
  OptimizeOptions options;
  options.time_budget_s = budget_s;
  OptimizeSummary best = OptimizePath(refiner, objective, reference, lambda, options);
  RunOtherStarts(refiner, reference, deadline, &next, &results);
  if (others.valid()) others.get();
  OptimizeStart first;
  first.start = "feasible";
  first.descended = true;
  first.message = best.message;
  first.cost = best.after.cost;
  first.accepted = best.accepted;
  first.time_ms = best.time_ms;
  std::vector<OptimizeStart> starts = {first};
  const ObjectiveTerms before = best.before;
  bool changed = best.accepted > 0;
  for (StartResult& r : results) {
    if (r.record.descended && r.record.cost < best.after.cost) {
      best = std::move(r.summary);
      best.start = r.record.start;
      *lambda = std::move(r.lambda);
      changed = true;
    }
    starts.push_back(std::move(r.record));
  }
  best.before = before;
  best.starts = std::move(starts);
  best.time_ms = 1e3 * SecondsSince(t0);
  plan->optimization = std::move(best);
  if (changed) {
    plan->summary.end_point_error = plan->optimization.end_point_error;
    plan->summary.max_violation = plan->optimization.max_violation;
  }
}

}  // namespace pathwarp
