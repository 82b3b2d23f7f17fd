#include "pathwarp/planner/plan_scenario.h"

#include <gtest/gtest.h>

#include <cmath>

#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

// An independent integration of the paper's closed-form one-trailer model
// (paper-notes section 5, written out here rather than through the recursion
// of TractorTrailerModel), fine fixed-step RK4 on the plan's coefficients.
Eigen::VectorXd IntegratePaperModel(const Plan& plan, double L, double d, double l, int steps) {
  const int M = static_cast<int>(plan.coefficients.cols());
  auto inputs = [&](double t) {
    Eigen::Vector2d u = Eigen::Vector2d::Zero();
    for (int i = 0; i < 2; ++i) {
      double v = plan.coefficients(i, 0);
      for (int k = 1; 2 * k < M; ++k) {
        v += plan.coefficients(i, 2 * k - 1) * std::cos(2 * M_PI * k * t) +
             plan.coefficients(i, 2 * k) * std::sin(2 * M_PI * k * t);
      }
      u[i] = v;
    }
    return u;
  };
  auto f = [&](double t, const Eigen::VectorXd& x) {
    const Eigen::Vector2d u = inputs(t);
    const double c3 = std::cos(x[2]), s3 = std::sin(x[2]), c4 = std::cos(x[3]), s4 = std::sin(x[3]);
    const double c5 = std::cos(x[4]), s5 = std::sin(x[4]);
    Eigen::VectorXd dx(5);
    dx << u[0] * c3 * c4, u[0] * c3 * s4, u[1], u[0] * s3 / L,
        ((c3 * s4 - (d / L) * s3 * c4) * c5 - (c3 * c4 + (d / L) * s3 * s4) * s5) * u[0] / l;
    return dx;
  };
  Eigen::VectorXd x = plan.states.row(0).transpose();
  const double h = 1.0 / steps;
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const Eigen::VectorXd k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1),
                          k3 = f(t + h / 2, x + h / 2 * k2), k4 = f(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

TEST(PlanScenario, PaperDockingUnconstrainedConverges) {
  const Scenario s = testing::PaperDockFree();
  const Plan plan = PlanScenario(s);
  for (const IterationRecord& r : plan.summary.history) {
    std::printf("iter %d err %.6g viol %.3g |r| %.6g step %.3g%s\n", r.iteration, r.end_point_error,
                r.max_violation, r.residual_norm, r.step, r.damped ? " damped" : "");
  }
  EXPECT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  EXPECT_LE(plan.summary.iterations, 10);
  EXPECT_LE(plan.summary.end_point_error, 0.01);

  // independent integration reaches the goal too
  const Eigen::VectorXd xf = IntegratePaperModel(plan, 26.5, 12.25, 39, 20000);
  for (int i = 0; i < 5; ++i) {
    double d = xf[i] - s.goal[i];
    if (i >= 3) d = std::remainder(d, 2 * M_PI);
    EXPECT_LE(std::abs(d), 0.01) << "state " << i << " " << plan.state_names[i];
  }
  // rest to rest: speed zero at both ends
  EXPECT_NEAR(plan.inputs(0, 0), 0.0, 1e-6);
  EXPECT_NEAR(plan.inputs(plan.inputs.rows() - 1, 0), 0.0, 1e-6);
}

}  // namespace
}  // namespace pathwarp

namespace pathwarp {
namespace {

TEST(PlanScenario, StartInsideAnObstacleIsAClearError) {
  Scenario s = testing::PaperDockFree();
  s.obstacles = {{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}};
  try {
    PlanScenario(s);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("start: infeasible"), std::string::npos) << e.what();
  }
}

TEST(PlanScenario, GoalBeyondTheSteeringLimitIsAClearError) {
  Scenario s = testing::PaperDockFree();
  s.limits.steering = testing::Deg(30);
  s.goal[2] = testing::Deg(40);
  try {
    PlanScenario(s);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("goal: infeasible: steering"), std::string::npos)
        << e.what();
  }
}

TEST(PlanScenario, SelfIntersectingObstacleIsAClearError) {
  Scenario s = testing::PaperDockFree();
  s.obstacles = {{{100, 100}, {120, 120}, {120, 100}, {100, 120}}};  // bow tie
  try {
    PlanScenario(s);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("obstacles[0]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pathwarp
