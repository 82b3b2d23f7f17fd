// The replay under the time-optimal schedule (simulation.max_acceleration):
// the reference respects the limits, and the replay follows it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/reference_trajectory.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/sim/wheel_commands.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/scenario_loader.h"
#include "sim/mujoco_fixture.h"
#include "sim/test_plans.h"

namespace pathwarp {
namespace {

using ReplayScheduleTest = ::pathwarp::testing::MuJoCoTest;

// forward and back (a cusp at t = 1/2): speed a sin 2 pi t, steering rate
// c cos 2 pi t
Plan ForwardBackPlan(const Scenario& s, double a, double c) {
  Plan p = testing::TwoHarmonicPlan(s);
  p.coefficients(0, 2) = a;
  p.coefficients(1, 1) = c;
  return p;
}

TEST_F(ReplayScheduleTest, ReferenceRespectsTheLimits) {
  Scenario s = testing::PaperVehicle();
  const VehicleLayout layout = MakeVehicleLayout(s);
  const WheelCommandMap map(layout);
  const double mpu = layout.meters_per_unit;
  const Plan plan = ForwardBackPlan(s, 150, 1.0);
  const ScheduleLimits limits{0.5, 0.3, 0.4};
  const double dt = s.simulation.timestep;
  const ReferenceTrajectory ref = MakeScheduledReference(
      map, StateToSi(s.start, mpu), CoefficientsToSi(plan.coefficients, mpu), limits, dt);
  EXPECT_TRUE(ref.scheduled);
  WheelCommandData data = map.CreateData();
  WheelCommands c;
  double peak = 0, peak_steering = 0, peak_acceleration = 0, previous = 0;
  for (int k = 0; k <= ref.num_steps(); ++k) {
    map.Compute(ref.states.col(k), ref.inputs.col(k), &data, &c);
    double v = 0;  // the fastest driven wheel's signed ground speed
    for (int i = 0; i < map.num_wheels(); ++i) {
      if (map.wheels()[i].layout->drive_actuator.empty()) continue;
      const double w = c.spin_rate[i] * map.wheels()[i].rolling_radius;
      if (std::abs(w) > std::abs(v)) v = w;
    }
    peak = std::max(peak, std::abs(v));
    peak_steering = std::max(peak_steering, std::abs(ref.inputs(1, k)));
    if (k > 0) peak_acceleration = std::max(peak_acceleration, std::abs(v - previous) / dt);
    previous = v;
  }
  const ReferenceTrajectory constant = MakeReferenceTrajectory(
      map, StateToSi(s.start, mpu), CoefficientsToSi(plan.coefficients, mpu), limits.max_speed, dt);
  std::printf("schedule %.2f s (peak %.3f m/s, %.3f m/s^2, %.3f rad/s), constant scale %.2f s\n",
              ref.duration, peak, peak_acceleration, peak_steering, constant.duration);
  EXPECT_LE(peak, limits.max_speed * 1.001);
  EXPECT_LE(peak_steering, limits.max_steering_rate * 1.001);
  EXPECT_LE(peak_acceleration, limits.max_acceleration * 1.05);
  // the limits bind somewhere (else the schedule could be faster)
  EXPECT_GT(std::max({peak / limits.max_speed, peak_steering / limits.max_steering_rate,
                      peak_acceleration / limits.max_acceleration}),
            0.95);
  // the reference ends where the plan does: at rest at the plan's end state
  EXPECT_NEAR(ref.inputs(0, ref.num_steps()), 0, 1e-9);
  EXPECT_LT(
      (ref.states.col(ref.num_steps()) - constant.states.col(constant.num_steps())).head(2).norm(),
      1e-4);
}

TEST_F(ReplayScheduleTest, ReplayUsesTheSchedule) {
  Scenario s = testing::PaperVehicle();
  const Plan plan = ForwardBackPlan(s, 100, 0.5);
  const ReplayReport constant = Replay(s, plan);
  EXPECT_EQ(constant.schedule, "constant");
  s.simulation.max_acceleration = 0.3;
  s.simulation.max_steering_rate = 0.5;
  const ReplayReport scheduled = Replay(s, plan);
  EXPECT_EQ(scheduled.schedule, "time-optimal");
  const VehicleLayout layout = MakeVehicleLayout(s);
  const WheelCommandMap map(layout);
  const double mpu = layout.meters_per_unit;
  const ReferenceTrajectory ref =
      MakeScenarioReference(map, StateToSi(s.start, mpu), CoefficientsToSi(plan.coefficients, mpu),
                            s.simulation, s.simulation.timestep);
  EXPECT_DOUBLE_EQ(scheduled.plan_duration_s, ref.duration);
  EXPECT_NE(scheduled.plan_duration_s, constant.plan_duration_s);
  std::printf("replay: constant %.2f s, time-optimal %.2f s (%s)\n", constant.plan_duration_s,
              scheduled.plan_duration_s, scheduled.Verdict().c_str());
  EXPECT_TRUE(scheduled.feasible) << scheduled.Verdict();
  EXPECT_TRUE(constant.feasible) << constant.Verdict();
}

// Issue 14's promise end to end: the docking plan optimized with --optimize's
// weights replays feasible in MuJoCo on the time-optimal schedule, which is
// shorter than the constant scale at the same peak speed, and so does the
// feasibility-only plan. One start and a budget no run reaches, so that the
// descent ends on its own criteria and the plan does not depend on the
// machine's speed.
TEST_F(ReplayScheduleTest, OptimizedDockingReplaysFeasibleOnTheSchedule) {
  Scenario s;
  const Plan plan = PlanScenarioFile(
      std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-collision.yaml", &s, [](Scenario* sc) {
        EnableObjective(&sc->planner.objective);
        sc->planner.objective.restarts = 0;
        sc->planner.time_limit = sc->planner.objective.time_budget = 600;
      });
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  ASSERT_TRUE(plan.optimization.ran);
  EXPECT_NE(plan.optimization.message, "time budget reached");
  EXPECT_LE(plan.optimization.after.cost, plan.optimization.before.cost);
  const ReplayReport constant = Replay(s, plan);
  s.simulation.max_acceleration = s.simulation.max_speed / 1.0;
  s.simulation.max_steering_rate = 1.0;
  const ReplayReport scheduled = Replay(s, plan);
  std::printf("optimized docking: length %.1f -> %.1f, constant %.2f s, time-optimal %.2f s (%s)\n",
              plan.optimization.before.length, plan.optimization.after.length,
              constant.plan_duration_s, scheduled.plan_duration_s, scheduled.Verdict().c_str());
  EXPECT_EQ(scheduled.schedule, "time-optimal");
  EXPECT_TRUE(scheduled.feasible) << scheduled.Verdict();
  EXPECT_TRUE(constant.feasible) << constant.Verdict();
  EXPECT_LT(scheduled.plan_duration_s, constant.plan_duration_s);
  // the feasibility-only plan the stage started from
  Plan feasible = plan;
  feasible.coefficients = plan.feasible_coefficients;
  feasible.states = plan.feasible_states;
  const ReplayReport before = Replay(s, feasible);
  EXPECT_TRUE(before.feasible) << before.Verdict();
}

}  // namespace
}  // namespace pathwarp
