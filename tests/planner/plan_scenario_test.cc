#include "pathwarp/planner/plan_scenario.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pathwarp/planner/math_util.h"
#include "planner/paper_model.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

// the replay's controller: named once, parsed once at the edge
TEST(Controller, NamesRoundTripAndUnknownNamesAreRefused) {
  for (const Controller c : {Controller::kTracking, Controller::kOpenLoop}) {
    Controller parsed = c == Controller::kTracking ? Controller::kOpenLoop : Controller::kTracking;
    ASSERT_TRUE(ParseController(ControllerName(c), &parsed)) << ControllerName(c);
    EXPECT_EQ(parsed, c);
  }
  EXPECT_STREQ(ControllerName(Controller::kOpenLoop), "open-loop");
  Controller untouched = Controller::kOpenLoop;
  EXPECT_FALSE(ParseController("pid", &untouched));
  EXPECT_FALSE(ParseController("Tracking", &untouched));
  EXPECT_EQ(untouched, Controller::kOpenLoop);
}

TEST(PlanScenario, PaperDockingUnconstrainedConverges) {
  const Scenario s = testing::PaperDockFree();
  const Plan plan = PlanScenario(s);
  EXPECT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  EXPECT_LE(plan.summary.iterations, 10);
  EXPECT_LE(plan.summary.end_point_error, 0.01);

  // independent integration reaches the goal too
  const Eigen::VectorXd xf =
      testing::IntegratePaperModel(plan.coefficients, s.start, 26.5, 12.25, 39, 20000);
  for (int i = 0; i < 5; ++i) {
    double d = xf[i] - s.goal[i];
    if (i >= 3) d = WrapAngle(d);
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

// An impossible problem is a planning outcome (status infeasible, exit 2 in
// the CLI), not an input error: one line saying what is wrong, nothing searched.
TEST(PlanScenario, StartInsideAnObstacleIsInfeasible) {
  Scenario s = testing::PaperDockFree();
  s.obstacles = {{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}};
  const Plan plan = PlanScenario(s);
  EXPECT_EQ(plan.summary.status, SolverStatus::kInfeasible);
  EXPECT_NE(plan.summary.message.find("start: infeasible"), std::string::npos)
      << plan.summary.message;
  EXPECT_EQ(plan.summary.message.find('\n'), std::string::npos);
  EXPECT_TRUE(plan.attempts.empty());
}

TEST(PlanScenario, GoalBeyondTheSteeringLimitIsInfeasible) {
  Scenario s = testing::PaperDockFree();
  s.limits.steering = testing::Deg(30);
  s.goal[2] = testing::Deg(40);
  const Plan plan = PlanScenario(s);
  EXPECT_EQ(plan.summary.status, SolverStatus::kInfeasible);
  EXPECT_NE(plan.summary.message.find("goal: infeasible: steering"), std::string::npos)
      << plan.summary.message;
  EXPECT_TRUE(plan.attempts.empty());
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
