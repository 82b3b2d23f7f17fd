// PathProblem with extra penalty samples between the path points (the
// exchange method of the continuous-time constraints, path_refiner.h): the
// analytic Jacobian against central differences, and the samples' effect.
#include "pathwarp/planner/path_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pathwarp/planner/jacobian_checker.h"
#include "pathwarp/planner/path_constraint.h"
#include "pathwarp/planner/path_integrator.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

class PathProblemExtraSamples : public ::testing::Test {
 protected:
  PathProblemExtraSamples()
      : model_(26.5, {{12.25, 39, false}}),
        integrator_(model_, 4, 11, 10),
        // a tight steering bound so that the random path violates it
        limits_({{"steering", {{TractorTrailerModel::kSteering, 1.0}}, 0.05}}, 1.0) {
    start_ = Eigen::VectorXd::Zero(model_.num_states());
    goal_ = start_;
    goal_[0] = 60;
    std::srand(5);
    lambda_ = 0.3 * Eigen::VectorXd::Random(integrator_.num_parameters());
    lambda_[0] = 80;  // the speed's mean
  }

  TractorTrailerModel model_;
  PathIntegrator integrator_;
  StateBoundConstraint limits_;
  Eigen::VectorXd start_, goal_, lambda_;
};

TEST_F(PathProblemExtraSamples, JacobianMatchesCentralDifferences) {
  PathProblem problem(integrator_, start_, goal_, {&limits_});
  problem.SetExtraSamples({3, 17, 55, 99});
  const int rows = problem.num_residuals();
  PathWorkspace ws = problem.CreateWorkspace();
  Eigen::VectorXd r(rows);
  Eigen::MatrixXd G(rows, integrator_.num_parameters());
  const PathMetrics m = problem.ResidualAndJacobian(lambda_, &ws, r, G);
  ASSERT_GT(m.max_violation, 0.05) << "the test path must violate the bound";
  auto fn = [&](const Eigen::VectorXd& lam) {
    PathWorkspace w = problem.CreateWorkspace();
    Eigen::VectorXd out(rows);
    problem.Residual(lam, &w, out);
    return out;
  };
  JacobianCheckOptions opt;
  opt.step = 1e-6;
  opt.tolerance = 1e-5;
  const JacobianCheckResult c = CheckJacobian(fn, lambda_, G, opt);
  EXPECT_TRUE(c.ok) << c.message;
}

TEST_F(PathProblemExtraSamples, SamplesAddPenaltyBetweenThePathPoints) {
  PathProblem plain(integrator_, start_, goal_, {&limits_});
  PathProblem sampled(integrator_, start_, goal_, {&limits_});
  std::vector<int> all;
  for (int k = 1; k <= 100; ++k)
    if (k % 10 != 0) all.push_back(k);  // every step that is not a path point
  sampled.SetExtraSamples(all);
  EXPECT_EQ(sampled.extra_samples().size(), all.size());
  EXPECT_EQ(sampled.num_residuals(), plain.num_residuals());
  PathWorkspace wa = plain.CreateWorkspace(), wb = sampled.CreateWorkspace();
  Eigen::VectorXd ra(plain.num_residuals()), rb(sampled.num_residuals());
  plain.Residual(lambda_, &wa, ra);
  sampled.Residual(lambda_, &wb, rb);
  // the end-point rows agree; the penalty row grows with the added samples
  const int e = plain.num_end_rows();
  EXPECT_EQ((ra.head(e) - rb.head(e)).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(rb.tail(rb.size() - e).squaredNorm(), ra.tail(ra.size() - e).squaredNorm());
}

TEST_F(PathProblemExtraSamples, OutOfRangeStepsAreRejected) {
  PathProblem problem(integrator_, start_, goal_, {&limits_});
  EXPECT_THROW(problem.SetExtraSamples({0}), std::invalid_argument);
  EXPECT_THROW(problem.SetExtraSamples({101}), std::invalid_argument);
  problem.SetExtraSamples({7, 7, 3});
  EXPECT_EQ(problem.extra_samples(), (std::vector<int>{3, 7}));
}

// The recorded extra states equal the states of a plain integration with as
// many path points as RK4 steps (same steps, same arithmetic), and their
// sensitivities match central differences.
TEST(PathIntegratorExtraSamples, StatesAndSensitivities) {
  const TractorTrailerModel model(26.5, {{12.25, 39, false}, {-5.0, 30, true}});
  const PathIntegrator in(model, 4, 6, 4);
  PathData d = in.CreateData();
  in.SetExtraSamples({1, 6, 13, 19}, &d);
  std::srand(3);
  Eigen::VectorXd lambda = 0.5 * Eigen::VectorXd::Random(in.num_parameters());
  lambda[0] = 50;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(model.num_states());
  in.IntegrateWithSensitivity(x0, lambda, &d);
  ASSERT_EQ(d.extra_states.cols(), 4);
  const PathIntegrator fine(model, 4, 21, 1);
  PathData f = fine.CreateData(false);
  fine.Integrate(x0, lambda, &f);
  const int steps[] = {1, 6, 13, 19};
  for (int e = 0; e < 4; ++e) {
    EXPECT_NEAR((d.extra_states.col(e) - f.states.col(steps[e])).cwiseAbs().maxCoeff(), 0.0, 1e-9)
        << "step " << steps[e];
    EXPECT_DOUBLE_EQ(in.step_time(steps[e]), fine.path_time(steps[e]));
    auto fn = [&](const Eigen::VectorXd& lam) {
      PathData g = in.CreateData(false);
      in.SetExtraSamples({1, 6, 13, 19}, &g);
      in.Integrate(x0, lam, &g);
      return Eigen::VectorXd(g.extra_states.col(e));
    };
    JacobianCheckOptions opt;
    opt.tolerance = 1e-6;
    const JacobianCheckResult r = CheckJacobian(fn, lambda, d.extra_sensitivity[e], opt);
    EXPECT_TRUE(r.ok) << "step " << steps[e] << ": " << r.message;
  }
}

}  // namespace
}  // namespace pathwarp
