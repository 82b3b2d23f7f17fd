#include "pathwarp/planner/solver.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/is_valid.h"

namespace pathwarp {

const char* SolverStatusName(SolverStatus status) {
  switch (status) {
    case SolverStatus::kConverged:
      return "converged";
    case SolverStatus::kMaxIterations:
      return "max_iterations";
    case SolverStatus::kStalled:
      return "stalled";
    case SolverStatus::kSingular:
      return "singular";
    case SolverStatus::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

bool SolverOptions::IsValid(std::string* error) const {
  if (!(tolerance > 0)) {
    return Invalid(error, "tolerance: expected a positive number, got " + FormatNumber(tolerance));
  }
  if (max_iterations < 0) {
    return Invalid(error, "max_iterations: expected >= 0, got " + std::to_string(max_iterations));
  }
  if (step_lengths.empty()) return Invalid(error, "step_lengths: expected at least one, got none");
  for (double a : step_lengths) {
    if (!(a > 0) || !std::isfinite(a)) {
      return Invalid(error,
                     "step_lengths: expected positive finite numbers, got " + FormatNumber(a));
    }
  }
  if (!(singular_threshold > 0 && singular_threshold < 1)) {
    return Invalid(error,
                   "singular_threshold: expected (0, 1), got " + FormatNumber(singular_threshold));
  }
  if (!(damping > 0)) {
    return Invalid(error, "damping: expected a positive number, got " + FormatNumber(damping));
  }
  if (!(max_step >= 0)) {
    return Invalid(error, "max_step: expected >= 0, got " + FormatNumber(max_step));
  }
  if (!(hard_clearance >= 0) || !std::isfinite(hard_clearance)) {
    return Invalid(error, "hard_clearance: expected a finite number >= 0, got " +
                              FormatNumber(hard_clearance));
  }
  if (!(time_limit_s >= 0) || !std::isfinite(time_limit_s)) {
    return Invalid(
        error, "time_limit_s: expected a finite number >= 0, got " + FormatNumber(time_limit_s));
  }
  if (!(min_relative_decrease >= 0 && min_relative_decrease < 1)) {
    return Invalid(error, "min_relative_decrease: expected [0, 1), got " +
                              FormatNumber(min_relative_decrease));
  }
  return true;
}

NewtonSolver::NewtonSolver(const PathProblem& problem, SolverOptions options)
    : problem_(&problem), options_(std::move(options)) {
  if (std::string e; !options_.IsValid(&e)) {
    throw std::invalid_argument("SolverOptions: " + e);
  }
  const Eigen::VectorXd s = problem.integrator().model().InputScale();
  const int M = problem.integrator().basis().size();
  scale_.resize(problem.num_parameters());
  for (int i = 0; i < s.size(); ++i) scale_.segment(i * M, M).setConstant(s[i]);
}

namespace {

// G G^T in scaled coordinates, its eigen-decomposition and the rank test
struct Spectrum {
  double emax = 0;
  bool rank_deficient = false;
};

Spectrum Decompose(const Eigen::VectorXd& scale, const SolverOptions& options,
                   SolverWorkspace* ws) {
  const int R = ws->num_residuals;
  ws->Gs.noalias() = ws->G * scale.asDiagonal();
  ws->GGt.setZero();
  ws->GGt.selfadjointView<Eigen::Lower>().rankUpdate(ws->Gs);
  ws->GGt.triangularView<Eigen::StrictlyUpper>() = ws->GGt.transpose();
  ws->eig.compute(ws->GGt);
  const Eigen::VectorXd& e = ws->eig.eigenvalues();
  Spectrum sp;
  sp.emax = e.maxCoeff();
  int nonzero_rows = 0;
  // a zero row with a zero residual is an inactive penalty, not a rank loss
  for (int i = 0; i < R; ++i) {
    nonzero_rows += ws->Gs.row(i).squaredNorm() > 0 || ws->r[i] != 0 ? 1 : 0;
  }
  int rank = 0;
  for (int i = 0; i < R; ++i) rank += e[i] > options.singular_threshold * sp.emax ? 1 : 0;
  sp.rank_deficient = rank < nonzero_rows || !(sp.emax > 0);
  // the residual in the eigenvector basis, shared by both directions
  ws->w.noalias() = ws->eig.eigenvectors().transpose() * ws->r;
  return sp;
}

// The direction into ws->step: the minimum-norm step D Gs^T (Gs Gs^T)^+ r
// (pseudo-inverse), or the damped step D Gs^T (Gs Gs^T + mu I)^-1 r with
// mu = damping * emax when `damped_step` or when G lost rank. Returns
// whether the damped form was used.
bool Direction(const Eigen::VectorXd& scale, const SolverOptions& options, const Spectrum& sp,
               bool damped_step, SolverWorkspace* ws) {
  const Eigen::VectorXd& e = ws->eig.eigenvalues();
  const bool use_mu = damped_step || sp.rank_deficient;
  const double mu = options.damping * std::max(sp.emax, 1e-300);
  for (int i = 0; i < ws->num_residuals; ++i) {
    if (use_mu) {
      ws->f[i] = 1.0 / (std::max(e[i], 0.0) + mu);
    } else {
      ws->f[i] = e[i] > options.singular_threshold * sp.emax ? 1.0 / e[i] : 0.0;
    }
  }
  ws->tmp = ws->w.cwiseProduct(ws->f);
  ws->y.noalias() = ws->eig.eigenvectors() * ws->tmp;
  ws->step.noalias() = ws->Gs.transpose() * ws->y;
  ws->step.array() *= scale.array();
  return use_mu;
}

struct LineSearchResult {
  double norm = std::numeric_limits<double>::infinity();  // |r| at the best trial
  double alpha = 0;                                       // its step length; 0: none
  bool damped = false;                                    // along the damped direction
  int trials = 0;                                         // residuals evaluated
};

// In stages until one decreases |r| enough: the step, then the damped step,
// over the usual step lengths; then both over the short fallback lengths.
// Within a stage the length with the largest decrease wins; lengths go from
// long to short and the stage stops once |r| grows again after a decrease
// (|r| along a direction is taken as unimodal). With a trust region
// (max_step > 0) the lengths are capped so that the step in the scaled
// coefficients is at most max_step long. The best trial point is left in
// ws->best.
LineSearchResult LineSearch(const PathProblem& problem, const Eigen::VectorXd& scale,
                            const SolverOptions& options, const Spectrum& sp,
                            const Eigen::VectorXd& lambda, double residual_norm,
                            SolverWorkspace* ws) {
  LineSearchResult best;
  const double wanted = residual_norm * (1 - options.min_relative_decrease);
  for (int stage = 0; stage < 4 && !(best.norm < wanted); ++stage) {
    const bool use_damped = Direction(scale, options, sp, stage % 2 == 1, ws);
    const std::vector<double>& lengths =
        stage < 2 ? options.step_lengths : options.fallback_step_lengths;
    const double step_norm = ws->step.cwiseQuotient(scale).norm();
    const double alpha_max = options.max_step > 0 && step_norm > 0
                                 ? options.max_step / step_norm
                                 : std::numeric_limits<double>::infinity();
    double stage_best = std::numeric_limits<double>::infinity();
    double previous = -1;
    for (double length : lengths) {
      const double alpha = std::min(length, alpha_max);
      if (alpha == previous) continue;  // capped lengths coincide
      previous = alpha;
      ws->trial = lambda - alpha * ws->step;
      const PathMetrics mt = problem.Residual(ws->trial, &ws->path, ws->r_trial);
      ++best.trials;
      if (!std::isfinite(mt.residual_norm)) continue;
      if (mt.residual_norm < stage_best) {
        stage_best = mt.residual_norm;
        if (mt.residual_norm < best.norm) {
          best.norm = mt.residual_norm;
          best.alpha = alpha;
          best.damped = use_damped;
          ws->best = ws->trial;
        }
      } else if (stage_best < residual_norm) {
        break;
      }
    }
  }
  if (!(best.norm < wanted)) best.alpha = 0;
  return best;
}

// throws std::invalid_argument unless lambda (P) and the workspace fit `problem`
void CheckSizes(const PathProblem& problem, const Eigen::VectorXd& lambda,
                const SolverWorkspace& ws) {
  const int P = problem.num_parameters();
  if (lambda.size() != P) {
    throw std::invalid_argument("NewtonSolver: lambda has " + std::to_string(lambda.size()) +
                                " entries, expected " + std::to_string(P));
  }
  if (ws.num_residuals != problem.num_residuals() || ws.num_parameters != P) {
    throw std::invalid_argument(
        "NewtonSolver: the workspace was made for " + std::to_string(ws.num_residuals) +
        " residuals and " + std::to_string(ws.num_parameters) + " parameters, expected " +
        std::to_string(problem.num_residuals()) + " and " + std::to_string(P));
  }
}

// projects *lambda onto E lambda = 0 (minimum change in scaled coordinates)
void ProjectOntoLinearEqualities(const PathProblem& problem, const Eigen::VectorXd& scale,
                                 Eigen::VectorXd* lambda) {
  if (problem.num_linear_rows() == 0) return;
  const Eigen::MatrixXd Es = problem.linear_equalities() * scale.asDiagonal();
  const Eigen::VectorXd ls = lambda->cwiseQuotient(scale);
  const Eigen::VectorXd mult = (Es * Es.transpose()).ldlt().solve(Es * ls);
  *lambda -= scale.cwiseProduct(Es.transpose() * mult);
}

// appends the record of `iteration` (at `metrics`, after a step of length
// alpha, found among `trials` trial points) to summary->history and hands it
// to the callback
void Record(const PathMetrics& metrics, int iteration, double alpha, bool damped, int trials,
            const SolverOptions& options, SolverSummary* summary) {
  IterationRecord rec;
  rec.iteration = iteration;
  rec.end_point_error = metrics.end_point_error;
  rec.max_violation = metrics.max_violation;
  rec.max_hard_violation = metrics.max_hard_violation;
  rec.max_hard_value = metrics.max_hard_value;
  rec.residual_norm = metrics.residual_norm;
  rec.step = alpha;
  rec.damped = damped;
  rec.trials = trials;
  summary->history.push_back(rec);
  if (options.callback) options.callback(rec);
}

bool Converged(const PathMetrics& metrics, const SolverOptions& options) {
  const double vt =
      options.violation_tolerance > 0 ? options.violation_tolerance : options.tolerance;
  return metrics.end_point_error <= options.tolerance && metrics.max_violation <= vt &&
         metrics.max_hard_violation <= 0 && metrics.max_hard_value <= -options.hard_clearance;
}

// The stop tests before an iteration: not finite, converged, iteration
// limit, time limit. True when one holds, with its status and message in
// *summary.
bool Stops(const PathMetrics& metrics, int iteration, std::chrono::steady_clock::time_point t_start,
           const SolverOptions& options, SolverSummary* summary) {
  if (!std::isfinite(metrics.residual_norm)) {
    summary->status = SolverStatus::kStalled;
    summary->message = "the residual is not finite";
    return true;
  }
  if (Converged(metrics, options)) {
    summary->status = SolverStatus::kConverged;
    summary->message = "end-point error and violation within tolerance, no overlap";
    return true;
  }
  if (iteration >= options.max_iterations) {
    summary->message = "iteration limit reached";
    return true;
  }
  if (options.time_limit_s > 0 &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() >
          options.time_limit_s) {
    summary->message = "time limit reached";
    return true;
  }
  return false;
}

}  // namespace

SolverWorkspace::SolverWorkspace(const PathProblem& problem)
    : num_residuals(problem.num_residuals()),
      num_parameters(problem.num_parameters()),
      path(problem.CreateWorkspace()) {
  const int R = num_residuals, P = num_parameters;
  r.resize(R);
  r_trial.resize(R);
  G.resize(R, P);
  Gs.resize(R, P);
  GGt.resize(R, R);
  eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R);
  w.resize(R);
  f.resize(R);
  tmp.resize(R);
  y.resize(R);
  step.resize(P);
  trial.resize(P);
  best.resize(P);
}

SolverSummary NewtonSolver::Solve(Eigen::VectorXd* lambda) const {
  SolverWorkspace workspace(*problem_);
  return Solve(lambda, &workspace);
}

SolverSummary NewtonSolver::Solve(Eigen::VectorXd* lambda_io, SolverWorkspace* ws) const {
  const auto t_start = std::chrono::steady_clock::now();
  const PathProblem& problem = *problem_;
  CheckSizes(problem, *lambda_io, *ws);
  Eigen::VectorXd& lambda = *lambda_io;
  ProjectOntoLinearEqualities(problem, scale_, &lambda);

  SolverSummary summary;
  summary.history.reserve(options_.max_iterations + 1);
  PathMetrics metrics = problem.ResidualAndJacobian(lambda, &ws->path, ws->r, ws->G);
  Record(metrics, 0, 0.0, false, 0, options_, &summary);

  summary.status = SolverStatus::kMaxIterations;
  int iteration = 0;
  while (true) {
    // stop tests: not finite, converged, iteration limit, time limit
    if (Stops(metrics, iteration, t_start, options_, &summary)) break;
    ++iteration;

    // the step: decomposition of G G^T, then the line search over directions
    const Spectrum sp = Decompose(scale_, options_, ws);
    const LineSearchResult step =
        LineSearch(problem, scale_, options_, sp, lambda, metrics.residual_norm, ws);
    if (step.alpha == 0) {
      summary.status = sp.rank_deficient ? SolverStatus::kSingular : SolverStatus::kStalled;
      summary.message = sp.rank_deficient ? "G lost rank and the damped step did not decrease |r|"
                                          : "no step length decreased |r|";
      break;
    }
    lambda = ws->best;
    metrics = problem.ResidualAndJacobian(lambda, &ws->path, ws->r, ws->G);
    Record(metrics, iteration, step.alpha, step.damped, step.trials, options_, &summary);
  }

  summary.iterations = iteration;
  summary.end_point_error = metrics.end_point_error;
  summary.max_violation = metrics.max_violation;
  summary.solve_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  return summary;
}

}  // namespace pathwarp
