// Central finite-difference check of an analytic Jacobian (in the spirit of
// Ceres' GradientChecker): reports the worst entry so that a failing test
// says where the analytic derivative is wrong.
#ifndef PATHWARP_PLANNER_JACOBIAN_CHECKER_H_
#define PATHWARP_PLANNER_JACOBIAN_CHECKER_H_

#include <Eigen/Core>
#include <functional>
#include <string>

namespace pathwarp {

struct JacobianCheckOptions {
  // perturbation h_j = step * max(1, |x_j|)
  double step = 1e-6;
  // an entry passes when |analytic - numeric| <= tolerance * max(1, |numeric|)
  double tolerance = 1e-5;
};

struct JacobianCheckResult {
  bool ok = true;
  double max_error = 0;  // worst |analytic - numeric| / max(1, |numeric|)
  int worst_row = -1, worst_col = -1;
  double analytic = 0, numeric = 0;  // at the worst entry
  Eigen::MatrixXd numeric_jacobian;
  std::string message;  // "J(2, 3): analytic 1.5, numeric 1.25, error 0.25 > tolerance 1e-05"
};

// y = fn(x) (rows); `analytic` is dy/dx at x (rows x x.size()).
JacobianCheckResult CheckJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& fn,
                                  const Eigen::VectorXd& x, const Eigen::MatrixXd& analytic,
                                  const JacobianCheckOptions& options = {});

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_JACOBIAN_CHECKER_H_
