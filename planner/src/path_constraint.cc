#include "pathwarp/planner/path_constraint.h"

#include <cmath>
#include <stdexcept>

namespace pathwarp {

double ExteriorPenalty(double c, double* dg) {
  if (!(c > 0)) {
    if (dg) *dg = 0;
    return 0;
  }
  const double e = std::exp(-c);
  if (dg) *dg = 2 * (1 - e) * e;
  return (1 - e) * (1 - e);
}

StateBoundConstraint::StateBoundConstraint(std::vector<Row> rows, double weight, double margin)
    : rows_(std::move(rows)), weight_(weight), margin_(margin) {
  if (!(margin >= 0)) throw std::invalid_argument("state bound margin must be >= 0");
  for (const Row& r : rows_) {
    if (!(r.bound > 0)) throw std::invalid_argument("state bound must be positive: " + r.name);
  }
}

void StateBoundConstraint::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::Ref<Eigen::VectorXd> c,
                                    Eigen::Ref<Eigen::MatrixXd> dc_dx, bool jacobian) const {
  for (int r = 0; r < num_rows(); ++r) {
    double v = 0;
    for (const auto& [i, a] : rows_[r].terms) v += a * x[i];
    const double sign = v >= 0 ? 1.0 : -1.0;
    c[r] = std::abs(v) - rows_[r].bound;
    if (jacobian) {
      dc_dx.row(r).setZero();
      for (const auto& [i, a] : rows_[r].terms) dc_dx(r, i) += sign * a;
    }
  }
}

}  // namespace pathwarp
