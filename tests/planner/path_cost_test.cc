// PathCost (path_cost.h): the terms measure the path, and the analytic
// gradient of every term matches central finite differences.
#include "pathwarp/planner/path_cost.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pathwarp/planner/jacobian_checker.h"
#include "planner/optimizer_fixtures.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

using testing::AllTerms;
using testing::GuessWithNoise;
using testing::PaperDockFree;

void CheckGradient(const Scenario& s, const ObjectiveSettings& w) {
  const TractorTrailerModel model(s.vehicle);
  const PathIntegrator integ(model, s.planner.harmonics, s.planner.path_points, 2);
  const Eigen::VectorXd lambda0 = GuessWithNoise(s, integ, 1.0);
  const PathCost cost(model, integ, w, s.start, lambda0);
  PathCostWorkspace ws = cost.CreateWorkspace();
  // away from the normalizing plan, so that no term sits at a special point
  const Eigen::VectorXd lambda = GuessWithNoise(s, integ, 0.5);
  Eigen::VectorXd g;
  const ObjectiveTerms t = cost.Evaluate(lambda, &ws, &g);
  EXPECT_GT(t.cost, 0);
  ASSERT_GT(g.norm(), 1e-6);  // a gradient worth checking
  // J / |g|, so that the checker's absolute tolerance (1e-5 for entries below
  // 1) is relative to the gradient's size
  const double unit = 1 / g.norm();
  auto fn = [&](const Eigen::VectorXd& x) {
    PathCostWorkspace w2 = cost.CreateWorkspace();
    return Eigen::VectorXd::Constant(1, unit * cost.Evaluate(x, &w2).cost);
  };
  JacobianCheckOptions o;
  o.step = 1e-6;
  o.tolerance = 1e-5;
  const JacobianCheckResult r = CheckJacobian(fn, lambda, unit * g.transpose(), o);
  EXPECT_TRUE(r.ok) << r.message;
}

TEST(PathCostTest, GradientMatchesFiniteDifferencesTermByTerm) {
  const Scenario s = PaperDockFree();
  const ObjectiveSettings all = AllTerms();
  for (int k = 0; k < 6; ++k) {
    ObjectiveSettings w;
    double* terms[] = {&w.length,         &w.trailer_length,  &w.cusps,
                       &w.cusp_sharpness, &w.steering_effort, &w.peak_steering_rate};
    const double* weights[] = {&all.length,         &all.trailer_length,  &all.cusps,
                               &all.cusp_sharpness, &all.steering_effort, &all.peak_steering_rate};
    *terms[k] = *weights[k];
    SCOPED_TRACE("term " + std::to_string(k));
    CheckGradient(s, w);
  }
}

TEST(PathCostTest, GradientMatchesFiniteDifferencesWithASteerableTrailer) {
  Scenario s = PaperDockFree();
  s.vehicle.trailers[0].steerable = true;  // a third input, a sixth state
  s.start = Eigen::VectorXd::Zero(6);
  s.goal.conservativeResize(6);
  s.goal[5] = 0;
  s.planner.harmonics = 8;
  CheckGradient(s, AllTerms());
}

TEST(PathCostTest, TermsMeasureThePath) {
  // a straight drive forward then back: length 2 d, one cusp (plus the
  // rest-to-rest ends' constant 1), no steering
  Scenario s = PaperDockFree();
  s.vehicle.trailers.clear();
  s.start = Eigen::VectorXd::Zero(4);
  s.goal = Eigen::VectorXd::Zero(4);
  const TractorTrailerModel model(s.vehicle);
  const PathIntegrator integ(model, 1, 401, 2);
  const int M = integ.basis().size();
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(2 * M);
  lambda[2] = 100;  // u1 = 100 sin 2 pi t: forward 100 / pi, then back
  const PathCost cost(model, integ, AllTerms(), s.start, lambda);
  PathCostWorkspace ws = cost.CreateWorkspace();
  const ObjectiveTerms t = cost.Evaluate(lambda, &ws);
  // exact for a straight polygon, but for rho's eps (1e-6 wheelbase) per interval
  EXPECT_NEAR(t.length, 2 * 100 / M_PI, 400 * 1e-6 * 26.5 + 1e-9);
  EXPECT_NEAR(t.trailer_length, t.length, 1e-12);  // no trailer: the tractor's
  EXPECT_NEAR(t.cusps, 2.0, 0.15);                 // 0 -> 1 -> -1 -> 0: 1 + 1 cusp
  EXPECT_NEAR(t.cusp_sharpness, 0, 1e-12);
  EXPECT_NEAR(t.steering_effort, 0, 1e-12);
  EXPECT_LT(t.peak_steering_rate, 1e-2);
}

}  // namespace
}  // namespace pathwarp
