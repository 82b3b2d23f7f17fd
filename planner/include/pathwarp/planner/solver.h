// Newton-Raphson in path space (Divelbiss & Wen 1997, eq. 8 and 11): the
// coefficients lambda are updated by the minimum-norm step
//   lambda <- lambda - alpha * pinv(G) * r,
// where r stacks the end-point residual and the constraint penalties and
// G = dr/dlambda; alpha maximizes the decrease of |r| over a fixed set of
// candidate step lengths (optionally capped by a trust region).
#ifndef PATHWARP_PLANNER_SOLVER_H_
#define PATHWARP_PLANNER_SOLVER_H_

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <functional>
#include <string>
#include <vector>

#include "pathwarp/planner/path_problem.h"

namespace pathwarp {

enum class SolverStatus {
  kConverged,      // end-point error and max violation within tolerance, no overlap
  kMaxIterations,  // iteration limit reached
  kStalled,        // no step length decreased the residual
  kSingular,       // G lost rank and the damped step did not help
  kInfeasible,     // no path can exist (start or goal infeasible), or no seed was found
};

// "converged", "max_iterations", "stalled", "singular", "infeasible"
const char* SolverStatusName(SolverStatus status);

struct IterationRecord {
  int iteration = 0;
  double end_point_error = 0;     // max |x(1) - goal| over state components
  double max_violation = 0;       // largest constraint excursion at the path points
  double residual_norm = 0;       // |r|
  double step = 0;                // alpha of the step that led here (0 for iteration 0)
  bool damped = false;            // the step used the damped fallback
  double max_hard_violation = 0;  // max_violation over the hard (collision) rows only
  double max_hard_value = 0;      // max of c over the hard rows (-inf without)
  int trials = 0;                 // residuals the line search evaluated for the step (0 at 0)
};

struct SolverSummary {
  SolverStatus status = SolverStatus::kMaxIterations;
  std::string message;
  int iterations = 0;
  double solve_time_ms = 0;
  double end_point_error = 0;
  double max_violation = 0;
  std::vector<IterationRecord> history;  // iteration 0 is the initial guess
};

struct SolverOptions {
  double tolerance = 0.01;  // on end-point error and max violation
  // on max violation at the path points, when positive (default: tolerance);
  // a tighter value leaves room for excursions between the path points
  double violation_tolerance = 0;
  // hard rows (collision) must be at most -hard_clearance at every sample
  // (>= 0: a clearance the solution keeps; 0: no overlap)
  double hard_clearance = 0;
  int max_iterations = 100;
  // candidate step lengths of the line search (long to short); the best one
  // is taken. When neither the step nor the damped step decreases |r| over
  // these, the fallback lengths are tried.
  std::vector<double> step_lengths = {2.0, 1.4, 1.0, 0.7, 0.5, 0.35, 0.25, 0.125, 0.0625, 0.03125};
  std::vector<double> fallback_step_lengths = {1.0 / 64, 1.0 / 128, 1.0 / 256, 1.0 / 1024};
  // G G^T is treated as rank-deficient when its smallest eigenvalue is below
  // singular_threshold times its largest; the step is then damped by
  // damping times the largest eigenvalue.
  double singular_threshold = 1e-12;
  double damping = 1e-6;
  // trust region on the step: when positive, the step lengths are capped so
  // that the step in the scaled coefficients lambda_i / s_i (see
  // NewtonSolver) is at most this long. Far from a solution the min-norm
  // step of a poor linearization can be huge (small singular values of G);
  // capping its length keeps the iterates near the Newton flow, where the
  // penalties of newly violated constraints can act before the path has
  // moved far into the infeasible region. 0: no cap.
  double max_step = 0;
  // iterations without relative residual decrease above this are "stalled"
  double min_relative_decrease = 1e-6;
  // wall-clock budget of one Solve, seconds (0: none); when it runs out the
  // status is kMaxIterations with the message "time limit reached"
  double time_limit_s = 0;
  // called after every iteration (never allocates on our side)
  std::function<void(const IterationRecord&)> callback;

  // true when every field is in range; otherwise false, with "key: expected
  // X, got Y" in *error when not null (pathwarp/planner/is_valid.h).
  bool IsValid(std::string* error = nullptr) const;
};

// Newton-Raphson with the minimum-norm step on a PathProblem.
//
// Input scaling: the step is the minimum-norm step in the scaled coefficients
// lambda_i / s_i with s = model.InputScale() (speed by a body length, angle
// rates by 1), so that the step is not dominated by whichever input has the
// larger numbers (paper-notes section 7).
//
// Rank loss: the pseudo-inverse of G G^T treats exactly-zero rows (inactive
// penalties) as absent; when the remaining rows are rank-deficient, the step
// uses the damped form G^T (G G^T + mu I)^-1 r and the record says so.
// Every buffer of NewtonSolver::Solve, for one problem's sizes (R residuals,
// P parameters), made once and reused by every solve of that problem (like
// Pinocchio's Data beside its Model). Not shared between threads.
struct SolverWorkspace {
  explicit SolverWorkspace(const PathProblem& problem);

  int num_residuals = 0;       // R
  int num_parameters = 0;      // P
  PathWorkspace path;          // the problem's own scratch (integration, sensitivities)
  Eigen::VectorXd r, r_trial;  // R: residual at the iterate and at a trial point
  Eigen::MatrixXd G, Gs, GGt;  // R x P Jacobian, scaled; R x R Gs Gs^T
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;  // of GGt
  Eigen::VectorXd w, f, tmp, y;                        // R: the step's spectral factors
  Eigen::VectorXd step, trial, best;                   // P: direction, trial point, best trial
};

class NewtonSolver {
 public:
  // Throws std::invalid_argument when options.IsValid() fails.
  NewtonSolver(const PathProblem& problem, SolverOptions options);

  // Solves from the coefficients in *lambda (P) and leaves the last iterate
  // there. Before the first iteration *lambda is projected onto the linear
  // equalities of the problem (rest to rest). All buffers are allocated
  // before the first iteration; the iteration loop allocates nothing.
  SolverSummary Solve(Eigen::VectorXd* lambda) const;

  // The same with the caller's buffers: `workspace` was made for this
  // solver's problem (std::invalid_argument otherwise); the result does not
  // depend on what earlier solves left in it.
  SolverSummary Solve(Eigen::VectorXd* lambda, SolverWorkspace* workspace) const;

  const Eigen::VectorXd& parameter_scale() const { return scale_; }

 private:
  const PathProblem* problem_;
  SolverOptions options_;
  Eigen::VectorXd scale_;  // P: per-coefficient scale
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_SOLVER_H_
