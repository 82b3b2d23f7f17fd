// Truncated Fourier basis on normalized time t in [0, 1] (paper eq. 9):
// phi(t) = [1, cos 2 pi t, sin 2 pi t, ..., cos 2 pi K t, sin 2 pi K t].
#ifndef PATHWARP_PLANNER_FOURIER_BASIS_H_
#define PATHWARP_PLANNER_FOURIER_BASIS_H_

#include <Eigen/Core>
#include <vector>

namespace pathwarp {

class FourierBasis {
 public:
  // K >= 0 harmonics: 2K + 1 terms.
  explicit FourierBasis(int harmonics);

  int harmonics() const { return harmonics_; }
  int size() const { return 2 * harmonics_ + 1; }  // M

  // phi(t) into `phi` (M, preallocated). Uses the angle-addition recurrence:
  // two trigonometric calls per evaluation.
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> phi) const;

  // Coefficients (M) of the L2 projection of a piecewise-constant function
  // that equals values[i] on (breaks[i-1], breaks[i]] (breaks[-1] = 0,
  // breaks.back() = 1).
  Eigen::VectorXd ProjectPiecewiseConstant(const std::vector<double>& breaks,
                                           const std::vector<double>& values) const;

  // Row vector c (M) with c . lambda = u(0) = u(1) (the basis is periodic).
  Eigen::RowVectorXd EndValueFunctional() const;

 private:
  int harmonics_;
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_FOURIER_BASIS_H_
