// The root-finding problem of the path-space method (paper eq. 7 and 11):
//   r(lambda) = [ x(1) - x_f ;  z(lambda) ;  E lambda ] = 0,
// with z_i = gamma_i sum_j g(c_i(x_j)) the exterior penalties of the path
// constraints and E lambda = 0 optional linear equalities on the
// coefficients (rest to rest). G = dr/dlambda comes from the forward
// sensitivities of the path.
#ifndef PATHWARP_PLANNER_PATH_PROBLEM_H_
#define PATHWARP_PLANNER_PATH_PROBLEM_H_

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "pathwarp/planner/path_constraint.h"
#include "pathwarp/planner/path_integrator.h"

namespace pathwarp {

struct PathMetrics {
  double end_point_error = 0;     // max_i |x_i(1) - goal_i| (headings modulo 2 pi)
  double max_violation = 0;       // max over constraint rows and path points of max(c, 0)
  double max_hard_violation = 0;  // the same over the hard rows (collision) only
  // max of c itself over the hard rows and samples (< 0: every sample clear
  // of the obstacles by at least -max_hard_value); -infinity without hard rows
  double max_hard_value = -std::numeric_limits<double>::infinity();
  double residual_norm = 0;  // |r|
};

struct PathWorkspace {
  PathData path;
  Eigen::VectorXd c;   // p: constraint values at one path point
  Eigen::MatrixXd dc;  // p x n
  Eigen::MatrixXd D;   // p x n: gamma g'(c) dc/dx at one path point
};

class PathProblem {
 public:
  // The integrator and the constraints must outlive the problem.
  PathProblem(const PathIntegrator& integrator, Eigen::VectorXd x0, Eigen::VectorXd goal,
              std::vector<const PathConstraint*> constraints = {});

  // E (q x P): E lambda = 0 is appended to the residual.
  void SetLinearEqualities(Eigen::MatrixXd E);

  const PathIntegrator& integrator() const { return *integrator_; }
  const Eigen::VectorXd& x0() const { return x0_; }
  const Eigen::VectorXd& goal() const { return goal_; }
  const std::vector<const PathConstraint*>& constraints() const { return constraints_; }
  const Eigen::MatrixXd& linear_equalities() const { return E_; }

  int num_parameters() const { return integrator_->num_parameters(); }
  int num_end_rows() const { return integrator_->num_states(); }
  int num_penalty_rows() const { return num_penalty_rows_; }
  int num_linear_rows() const { return static_cast<int>(E_.rows()); }
  int num_residuals() const { return num_end_rows() + num_penalty_rows_ + num_linear_rows(); }

  // RK4 steps of the integrator (PathIntegrator::SetExtraSamples) where the
  // penalties are evaluated too, between the path points: the exchange
  // method for the continuous-time constraints adds the times where a dense
  // check found a violation. Throws std::invalid_argument for a step out of
  // range.
  void SetExtraSamples(std::vector<int> steps);
  const std::vector<int>& extra_samples() const { return extra_steps_; }

  PathWorkspace CreateWorkspace() const;

  // r (num_residuals). Allocates nothing.
  PathMetrics Residual(const Eigen::VectorXd& lambda, PathWorkspace* ws,
                       Eigen::Ref<Eigen::VectorXd> r) const;
  // r and G = dr/dlambda (num_residuals x P). Allocates nothing.
  PathMetrics ResidualAndJacobian(const Eigen::VectorXd& lambda, PathWorkspace* ws,
                                  Eigen::Ref<Eigen::VectorXd> r,
                                  Eigen::Ref<Eigen::MatrixXd> G) const;

  // Constraint values of every row at every path point of ws->path.states
  // (p x N), for reports and figures.
  Eigen::MatrixXd ConstraintValues(const PathData& path) const;

 private:
  PathMetrics Evaluate(const Eigen::VectorXd& lambda, PathWorkspace* ws,
                       Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd>* G) const;
  // adds the penalties of one sample (state x, sensitivity S when G is not
  // null) to z and its rows of G
  void AddSample(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::MatrixXd* S,
                 PathWorkspace* ws, Eigen::Ref<Eigen::VectorXd> z, Eigen::Ref<Eigen::MatrixXd>* G,
                 PathMetrics* m) const;

  const PathIntegrator* integrator_;
  Eigen::VectorXd x0_, goal_;
  std::vector<const PathConstraint*> constraints_;
  int num_penalty_rows_ = 0;
  Eigen::MatrixXd E_;
  std::vector<int> extra_steps_;
};

// x - y with periodic components wrapped to (-pi, pi].
double WrappedDifference(const KinematicModel& model, int i, double x, double y);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PATH_PROBLEM_H_
