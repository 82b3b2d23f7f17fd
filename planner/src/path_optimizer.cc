#include "pathwarp/planner/path_optimizer.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/elapsed.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/path_envelope.h"
#include "pathwarp/planner/path_problem.h"

namespace pathwarp {
namespace {

// the null-space step's own projection onto the equality rows: at most this
// many Newton steps, until the end-point error is this share of the tolerance
constexpr int kEqualityNewtonSteps = 4;
constexpr double kEqualityShare = 0.01;
// L-BFGS pairs kept
constexpr int kMemory = 6;
// how many blocking directions the descent keeps clear of
constexpr int kMaxBlocking = 8;
// dense samples per path-point interval of the clearance certificate a trial
// must keep (Descent::ClearanceOf): four times the refiner's, so that the
// certificate's lower bound between samples, (c_j + c_j+1 - motion) / 2, is
// within an eighth of the refiner's per-sample motion of the true clearance
constexpr int kClearanceFactor = 40;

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
  const auto t0 = SteadyClock::now();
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
    out.message = descent.start_outside ? kOptimizeStartOutside : kOptimizeStartTooClose;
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

}  // namespace pathwarp
