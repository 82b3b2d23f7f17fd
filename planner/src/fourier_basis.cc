#include "pathwarp/planner/fourier_basis.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pathwarp {

FourierBasis::FourierBasis(int harmonics) : harmonics_(harmonics) {
  if (harmonics < 0) throw std::invalid_argument("harmonics must be >= 0");
}

void FourierBasis::Evaluate(double t, Eigen::Ref<Eigen::VectorXd> phi) const {
  const double a = 2 * std::numbers::pi * t;
  const double c1 = std::cos(a), s1 = std::sin(a);
  phi[0] = 1;
  double c = 1, s = 0;
  for (int k = 1; k <= harmonics_; ++k) {
    // cos((k)a), sin((k)a) from (k-1)a by angle addition
    const double cn = c * c1 - s * s1;
    const double sn = s * c1 + c * s1;
    c = cn;
    s = sn;
    phi[2 * k - 1] = c;
    phi[2 * k] = s;
  }
}

Eigen::VectorXd FourierBasis::ProjectPiecewiseConstant(const std::vector<double>& breaks,
                                                       const std::vector<double>& values) const {
  if (breaks.size() != values.size()) throw std::invalid_argument("breaks and values differ");
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(size());
  double t0 = 0;
  for (size_t i = 0; i < breaks.size(); ++i) {
    const double t1 = breaks[i], v = values[i];
    lambda[0] += v * (t1 - t0);
    for (int k = 1; k <= harmonics_; ++k) {
      const double w = 2 * std::numbers::pi * k;
      // 2 * integral of cos(w t) and sin(w t) over (t0, t1]
      lambda[2 * k - 1] += 2 * v * (std::sin(w * t1) - std::sin(w * t0)) / w;
      lambda[2 * k] += 2 * v * (std::cos(w * t0) - std::cos(w * t1)) / w;
    }
    t0 = t1;
  }
  return lambda;
}

Eigen::RowVectorXd FourierBasis::EndValueFunctional() const {
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(size());
  c[0] = 1;
  for (int k = 1; k <= harmonics_; ++k) c[2 * k - 1] = 1;
  return c;
}

}  // namespace pathwarp
