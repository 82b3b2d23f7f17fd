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

SolverSummary NewtonSolver::Solve(Eigen::VectorXd* lambda_io) const {
  const auto t_start = std::chrono::steady_clock::now();
  const PathProblem& problem = *problem_;
  const int R = problem.num_residuals(), P = problem.num_parameters();
  if (lambda_io->size() != P) {
    throw std::invalid_argument("NewtonSolver: lambda has " + std::to_string(lambda_io->size()) +
                                " entries, expected " + std::to_string(P));
  }
  Eigen::VectorXd& lambda = *lambda_io;

  // project onto E lambda = 0 (minimum change in scaled coordinates)
  if (problem.num_linear_rows() > 0) {
    const Eigen::MatrixXd Es = problem.linear_equalities() * scale_.asDiagonal();
    const Eigen::VectorXd ls = lambda.cwiseQuotient(scale_);
    const Eigen::VectorXd mult = (Es * Es.transpose()).ldlt().solve(Es * ls);
    lambda -= scale_.cwiseProduct(Es.transpose() * mult);
  }

  // every buffer of the loop
  PathWorkspace ws = problem.CreateWorkspace();
  Eigen::VectorXd r(R), r_trial(R), y(R), f(R), tmp(R), w(R);
  Eigen::MatrixXd G(R, P), Gs(R, P), GGt(R, R);
  Eigen::VectorXd step(P), trial(P), best(P);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(R);
  SolverSummary summary;
  summary.history.reserve(options_.max_iterations + 1);

  PathMetrics metrics = problem.ResidualAndJacobian(lambda, &ws, r, G);
  const Eigen::VectorXd& scale = scale_;
  auto record = [&](int iteration, double alpha, bool damped) {
    IterationRecord rec;
    rec.iteration = iteration;
    rec.end_point_error = metrics.end_point_error;
    rec.max_violation = metrics.max_violation;
    rec.max_hard_violation = metrics.max_hard_violation;
    rec.max_hard_value = metrics.max_hard_value;
    rec.residual_norm = metrics.residual_norm;
    rec.step = alpha;
    rec.damped = damped;
    summary.history.push_back(rec);
    if (options_.callback) options_.callback(rec);
  };
  auto converged = [&]() {
    const double vt =
        options_.violation_tolerance > 0 ? options_.violation_tolerance : options_.tolerance;
    return metrics.end_point_error <= options_.tolerance && metrics.max_violation <= vt &&
           metrics.max_hard_violation <= 0 && metrics.max_hard_value <= -options_.hard_clearance;
  };
  record(0, 0.0, false);

  summary.status = SolverStatus::kMaxIterations;
  int iteration = 0;
  while (true) {
    if (!std::isfinite(metrics.residual_norm)) {
      summary.status = SolverStatus::kStalled;
      summary.message = "the residual is not finite";
      break;
    }
    if (converged()) {
      summary.status = SolverStatus::kConverged;
      summary.message = "end-point error and violation within tolerance, no overlap";
      break;
    }
    if (iteration >= options_.max_iterations) {
      summary.message = "iteration limit reached";
      break;
    }
    if (options_.time_limit_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() >
            options_.time_limit_s) {
      summary.message = "time limit reached";
      break;
    }
    ++iteration;

    // minimum-norm step in scaled coordinates: step = D Gs^T (Gs Gs^T)^+ r
    Gs.noalias() = G * scale.asDiagonal();
    GGt.setZero();
    GGt.selfadjointView<Eigen::Lower>().rankUpdate(Gs);
    GGt.triangularView<Eigen::StrictlyUpper>() = GGt.transpose();
    eig.compute(GGt);
    const Eigen::VectorXd& e = eig.eigenvalues();
    const double emax = e.maxCoeff();
    int nonzero_rows = 0;
    // a zero row with a zero residual is an inactive penalty, not a rank loss
    for (int i = 0; i < R; ++i) nonzero_rows += Gs.row(i).squaredNorm() > 0 || r[i] != 0 ? 1 : 0;
    int rank = 0;
    for (int i = 0; i < R; ++i) rank += e[i] > options_.singular_threshold * emax ? 1 : 0;
    bool rank_deficient = rank < nonzero_rows || !(emax > 0);

    // directions: the minimum-norm step (pseudo-inverse) and the damped step
    // D Gs^T (Gs Gs^T + mu I)^-1 r, mu = damping * emax (the latter alone
    // when G lost rank)
    w.noalias() = eig.eigenvectors().transpose() * r;
    auto direction = [&](bool damped_step, Eigen::VectorXd& dir) {
      const bool use_mu = damped_step || rank_deficient;
      const double mu = options_.damping * std::max(emax, 1e-300);
      for (int i = 0; i < R; ++i) {
        if (use_mu) {
          f[i] = 1.0 / (std::max(e[i], 0.0) + mu);
        } else {
          f[i] = e[i] > options_.singular_threshold * emax ? 1.0 / e[i] : 0.0;
        }
      }
      tmp = w.cwiseProduct(f);
      y.noalias() = eig.eigenvectors() * tmp;
      dir.noalias() = Gs.transpose() * y;
      dir.array() *= scale.array();
      return use_mu;
    };

    // line search, in stages until one decreases |r| enough: the step, then
    // the damped step, over the usual step lengths; then both over the short
    // fallback lengths. Within a stage the length with the largest decrease
    // wins; lengths go from long to short and the stage stops once |r| grows
    // again after a decrease (|r| along a direction is taken as unimodal).
    // With a trust region (max_step > 0) the lengths are capped so that the
    // step in the scaled coefficients is at most max_step long.
    double best_norm = std::numeric_limits<double>::infinity();
    double best_alpha = 0;
    bool damped = false;
    const double wanted = metrics.residual_norm * (1 - options_.min_relative_decrease);
    for (int stage = 0; stage < 4 && !(best_norm < wanted); ++stage) {
      const bool use_damped = direction(stage % 2 == 1, step);
      const std::vector<double>& lengths =
          stage < 2 ? options_.step_lengths : options_.fallback_step_lengths;
      const double step_norm = step.cwiseQuotient(scale).norm();
      const double alpha_max = options_.max_step > 0 && step_norm > 0
                                   ? options_.max_step / step_norm
                                   : std::numeric_limits<double>::infinity();
      double stage_best = std::numeric_limits<double>::infinity();
      double previous = -1;
      for (double length : lengths) {
        const double alpha = std::min(length, alpha_max);
        if (alpha == previous) continue;  // capped lengths coincide
        previous = alpha;
        trial = lambda - alpha * step;
        const PathMetrics mt = problem.Residual(trial, &ws, r_trial);
        if (!std::isfinite(mt.residual_norm)) continue;
        if (mt.residual_norm < stage_best) {
          stage_best = mt.residual_norm;
          if (mt.residual_norm < best_norm) {
            best_norm = mt.residual_norm;
            best_alpha = alpha;
            damped = use_damped;
            best = trial;
          }
        } else if (stage_best < metrics.residual_norm) {
          break;
        }
      }
    }
    if (!(best_norm < wanted)) best_alpha = 0;
    if (best_alpha == 0) {
      summary.status = rank_deficient ? SolverStatus::kSingular : SolverStatus::kStalled;
      summary.message = rank_deficient ? "G lost rank and the damped step did not decrease |r|"
                                       : "no step length decreased |r|";
      break;
    }
    lambda = best;
    metrics = problem.ResidualAndJacobian(lambda, &ws, r, G);
    record(iteration, best_alpha, damped);
  }

  summary.iterations = iteration;
  summary.end_point_error = metrics.end_point_error;
  summary.max_violation = metrics.max_violation;
  summary.solve_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  return summary;
}

}  // namespace pathwarp
