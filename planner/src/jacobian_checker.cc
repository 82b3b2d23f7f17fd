#include "pathwarp/planner/jacobian_checker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace pathwarp {

JacobianCheckResult CheckJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& fn,
                                  const Eigen::VectorXd& x, const Eigen::MatrixXd& analytic,
                                  const JacobianCheckOptions& options) {
  JacobianCheckResult result;
  const Eigen::VectorXd y0 = fn(x);
  if (analytic.rows() != y0.size() || analytic.cols() != x.size()) {
    std::ostringstream s;
    s << "analytic Jacobian is " << analytic.rows() << " x " << analytic.cols() << ", expected "
      << y0.size() << " x " << x.size();
    result.ok = false;
    result.message = s.str();
    return result;
  }
  result.numeric_jacobian.resize(y0.size(), x.size());
  Eigen::VectorXd xp = x;
  for (int j = 0; j < x.size(); ++j) {
    const double h = options.step * std::max(1.0, std::abs(x[j]));
    xp[j] = x[j] + h;
    const Eigen::VectorXd yp = fn(xp);
    xp[j] = x[j] - h;
    const Eigen::VectorXd ym = fn(xp);
    xp[j] = x[j];
    result.numeric_jacobian.col(j) = (yp - ym) / (2 * h);
  }
  for (int i = 0; i < analytic.rows(); ++i) {
    for (int j = 0; j < analytic.cols(); ++j) {
      const double a = analytic(i, j), n = result.numeric_jacobian(i, j);
      double err = std::abs(a - n) / std::max(1.0, std::abs(n));
      if (!std::isfinite(err)) err = std::numeric_limits<double>::infinity();
      if (err > result.max_error || result.worst_row < 0) {
        result.max_error = err;
        result.worst_row = i;
        result.worst_col = j;
        result.analytic = a;
        result.numeric = n;
      }
    }
  }
  result.ok = result.max_error <= options.tolerance;
  std::ostringstream s;
  s << "J(" << result.worst_row << ", " << result.worst_col << "): analytic " << result.analytic
    << ", numeric " << result.numeric << ", error " << result.max_error
    << (result.ok ? " <= " : " > ") << "tolerance " << options.tolerance;
  result.message = s.str();
  return result;
}

}  // namespace pathwarp
