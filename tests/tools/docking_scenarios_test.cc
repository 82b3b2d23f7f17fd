// The committed docking scenarios plan as the issues require: end-point
// error and dense max violation within 0.01; the unconstrained case within
// 10 iterations, and its coefficients, integrated by an independent
// implementation of the model, reach the goal.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/plan_io.h"
#include "pathwarp/tools/scenario_loader.h"
#include "planner/paper_model.h"

namespace pathwarp {
namespace {

// A time limit no run reaches: these tests check the method, never the clock
// (the sanitizer build runs them 20 times slower; timing is in benchmarks).
constexpr double kTestTimeLimitS = 600;

std::string Path(const std::string& name) {
  return std::string(PATHWARP_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

class DockingScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(DockingScenario, ConvergesWithinTolerance) {
  Scenario s;
  const Plan plan = PlanScenarioFile(Path(GetParam()), &s);
  EXPECT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  EXPECT_LE(plan.summary.end_point_error, 0.01);
  EXPECT_LE(plan.summary.max_violation, 0.01);
  EXPECT_EQ(plan.scenario, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Paper, DockingScenario,
                         ::testing::Values("tt-dock-free", "tt-dock-limits", "tt-dock-collision",
                                           "stt-dock-limits", "stt-dock-collision",
                                           "car-parallel-park", "tt2-turn", "tt-dock-mesh"));

// Issue 10, item 5: the steerable-trailer docking converges whatever +-10 %
// of its guess's speed, every time (the planner is deterministic), and the
// plan keeps the obstacles at a distance in the exact dense check.
TEST(DockingScenario, SteerableTrailerGuessSpeedPerturbedTenPercentConverges) {
  for (const double factor : {0.9, 1.1}) {
    Scenario s = LoadScenario(Path("stt-dock-collision"));
    ASSERT_FALSE(s.planner.initial_guess.segments.empty());
    for (GuessSegment& g : s.planner.initial_guess.segments) g.speed *= factor;
    s.planner.time_limit = kTestTimeLimitS;
    const Plan plan = PlanScenario(s);
    EXPECT_EQ(plan.summary.status, SolverStatus::kConverged)
        << "speed x" << factor << ": " << plan.summary.message;
    const DenseCheckResult d =
        DenseCheck(s, TractorTrailerModel(s.vehicle), StackedCoefficients(plan.coefficients), 10);
    EXPECT_EQ(d.max_penetration, 0) << "speed x" << factor << ": " << d.worst;
  }
}

// Independent integration of the paper's closed-form one-trailer model
// (paper-notes section 5) from the coefficients in plan.json.
TEST(DockingScenario, FreePlanJsonReachesTheGoalUnderAnIndependentIntegration) {
  Scenario s;
  const Plan planned = PlanScenarioFile(Path("tt-dock-free"), &s);
  EXPECT_LE(planned.summary.iterations, 10);
  const std::string file = ::testing::TempDir() + "/tt-dock-free-plan.json";  // round trip
  WritePlanJson(planned, file);
  const Plan plan = ReadPlanJson(file);
  const Eigen::VectorXd x = testing::IntegratePaperModel(
      plan.coefficients, s.start, s.vehicle.tractor.wheelbase, s.vehicle.trailers[0].hitch_offset,
      s.vehicle.trailers[0].length, 20000);
  for (int i = 0; i < 5; ++i) {
    double e = x[i] - s.goal[i];
    if (i >= 3) e = WrapAngle(e);
    EXPECT_LE(std::abs(e), 0.01) << plan.state_names[i];
  }
}

}  // namespace
}  // namespace pathwarp
