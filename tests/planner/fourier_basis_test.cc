#include "pathwarp/planner/fourier_basis.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pathwarp {
namespace {

TEST(FourierBasis, MatchesDirectEvaluation) {
  const FourierBasis basis(20);
  ASSERT_EQ(basis.size(), 41);
  Eigen::VectorXd phi(41);
  for (double t : {0.0, 0.1234, 0.5, 0.987, 1.0}) {
    basis.Evaluate(t, phi);
    EXPECT_EQ(phi[0], 1.0);
    for (int k = 1; k <= 20; ++k) {
      EXPECT_NEAR(phi[2 * k - 1], std::cos(2 * M_PI * k * t), 1e-12) << "k " << k << " t " << t;
      EXPECT_NEAR(phi[2 * k], std::sin(2 * M_PI * k * t), 1e-12) << "k " << k << " t " << t;
    }
  }
}

TEST(FourierBasis, ProjectsPiecewiseConstantLikeQuadrature) {
  const FourierBasis basis(6);
  const std::vector<double> breaks = {0.333, 0.667, 1.0}, values = {150, -150, 150};
  const Eigen::VectorXd lambda = basis.ProjectPiecewiseConstant(breaks, values);
  // midpoint quadrature of the projection integrals
  const int n = 200000;
  Eigen::VectorXd ref = Eigen::VectorXd::Zero(basis.size()), phi(basis.size());
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) / n;
    const double u = t <= 0.333 ? 150 : (t <= 0.667 ? -150 : 150);
    basis.Evaluate(t, phi);
    phi.tail(basis.size() - 1) *= 2;  // 2 int u cos, 2 int u sin
    ref += u * phi / n;
  }
  EXPECT_LT((lambda - ref).cwiseAbs().maxCoeff(), 1e-2);
  EXPECT_NEAR(lambda[0], 150 * (0.333 + 0.333) - 150 * 0.334, 1e-9);
}

TEST(FourierBasis, EndValueFunctionalGivesUAtZeroAndOne) {
  const FourierBasis basis(5);
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(basis.size(), -2, 3), phi(basis.size());
  basis.Evaluate(0.0, phi);
  EXPECT_NEAR(basis.EndValueFunctional().dot(lambda), phi.dot(lambda), 1e-12);
  basis.Evaluate(1.0, phi);
  EXPECT_NEAR(basis.EndValueFunctional().dot(lambda), phi.dot(lambda), 1e-9);
}

TEST(FourierBasis, RejectsNegativeHarmonics) {
  EXPECT_THROW(FourierBasis(-1), std::invalid_argument);
}

}  // namespace
}  // namespace pathwarp
