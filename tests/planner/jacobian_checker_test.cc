#include "pathwarp/planner/jacobian_checker.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pathwarp {
namespace {

Eigen::VectorXd F(const Eigen::VectorXd& x) {
  Eigen::VectorXd y(2);
  y << std::sin(x[0]) * x[1], x[0] * x[0] + std::exp(x[1]);
  return y;
}

Eigen::MatrixXd TrueJacobian(const Eigen::VectorXd& x) {
  Eigen::MatrixXd J(2, 2);
  J << std::cos(x[0]) * x[1], std::sin(x[0]), 2 * x[0], std::exp(x[1]);
  return J;
}

TEST(JacobianChecker, AcceptsTheCorrectJacobian) {
  const Eigen::Vector2d x(0.3, -1.2);
  const JacobianCheckResult r = CheckJacobian(F, x, TrueJacobian(x));
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.max_error, 1e-8);
}

TEST(JacobianChecker, CatchesAWrongEntryAndNamesIt) {
  const Eigen::Vector2d x(0.3, -1.2);
  Eigen::MatrixXd J = TrueJacobian(x);
  J(1, 0) *= 1.001;  // a small mistake
  const JacobianCheckResult r = CheckJacobian(F, x, J);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.worst_row, 1);
  EXPECT_EQ(r.worst_col, 0);
  EXPECT_NE(r.message.find("J(1, 0)"), std::string::npos) << r.message;
}

TEST(JacobianChecker, CatchesASignError) {
  const Eigen::Vector2d x(0.3, -1.2);
  Eigen::MatrixXd J = TrueJacobian(x);
  J(0, 1) = -J(0, 1);
  EXPECT_FALSE(CheckJacobian(F, x, J).ok);
}

TEST(JacobianChecker, RejectsAWrongShape) {
  const Eigen::Vector2d x(0.3, -1.2);
  const JacobianCheckResult r = CheckJacobian(F, x, Eigen::MatrixXd::Zero(3, 2));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("expected 2 x 2"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace pathwarp
