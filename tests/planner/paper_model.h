// An independent integration of the paper's closed-form one-trailer model
// (paper-notes section 5), written out here rather than through the
// recursion of TractorTrailerModel: fine fixed-step RK4 on a plan's Fourier
// coefficients. Tests use it to check that plan.json reaches the goal.
#ifndef PATHWARP_TESTS_PLANNER_PAPER_MODEL_H_
#define PATHWARP_TESTS_PLANNER_PAPER_MODEL_H_

#include <Eigen/Core>
#include <cmath>

namespace pathwarp::testing {

// coefficients: 2 x M (speed, steering rate); returns x(1) from x0.
inline Eigen::VectorXd IntegratePaperModel(const Eigen::MatrixXd& coefficients,
                                           const Eigen::VectorXd& x0, double L, double d, double l,
                                           int steps) {
  const int M = static_cast<int>(coefficients.cols());
  auto input = [&](int i, double t) {
    double v = coefficients(i, 0);
    for (int k = 1; 2 * k < M; ++k) {
      v += coefficients(i, 2 * k - 1) * std::cos(2 * M_PI * k * t) +
           coefficients(i, 2 * k) * std::sin(2 * M_PI * k * t);
    }
    return v;
  };
  auto f = [&](double t, const Eigen::VectorXd& x) {
    const double u1 = input(0, t), u2 = input(1, t);
    const double c3 = std::cos(x[2]), s3 = std::sin(x[2]), c4 = std::cos(x[3]), s4 = std::sin(x[3]);
    const double c5 = std::cos(x[4]), s5 = std::sin(x[4]);
    Eigen::VectorXd dx(5);
    dx << u1 * c3 * c4, u1 * c3 * s4, u2, u1 * s3 / L,
        ((c3 * s4 - (d / L) * s3 * c4) * c5 - (c3 * c4 + (d / L) * s3 * s4) * s5) * u1 / l;
    return dx;
  };
  Eigen::VectorXd x = x0;
  const double h = 1.0 / steps;
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const Eigen::VectorXd k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1),
                          k3 = f(t + h / 2, x + h / 2 * k2), k4 = f(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_PLANNER_PAPER_MODEL_H_
