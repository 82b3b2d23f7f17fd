// The clearance monitor against distances worked out by hand on the paper's
// vehicle standing at its start (tractor body from x = -11 to 37 in, 22 in
// wide; trailer body from x = -59.25 to -12.25 in).
#include "pathwarp/sim/clearance_monitor.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <string>
#include <vector>

#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/replay_ids.h"
#include "pathwarp/sim/wheel_commands.h"
#include "pathwarp/tools/scenario_loader.h"
#include "sim/mujoco_fixture.h"

namespace pathwarp {
namespace {

constexpr double kInch = 0.0254;

using ClearanceMonitorTest = ::pathwarp::testing::MuJoCoTest;

// the monitor's figures for the vehicle at its start among `obstacles` (inches)
ClearanceFigures MeasureAtStart(const std::vector<Polygon>& obstacles) {
  Scenario s = LoadScenario(std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-free.yaml");
  s.obstacles = obstacles;
  const VehicleLayout layout = MakeVehicleLayout(s);
  const WheelCommandMap map(layout);
  const MjModelPtr model = LoadModelFromString(BuildMjcf(s));
  const mjModel* m = model.get();
  MjDataPtr data = MakeData(m);
  mj_resetDataKeyframe(m, data.get(), mj_name2id(m, mjOBJ_KEY, "start"));
  mj_forward(m, data.get());
  const ReplayIds ids = FindReplayIds(m, layout, map);
  ReplayContext context;
  context.m = m;
  context.ids = &ids;
  context.map = &map;
  context.scenario = &s;
  context.layout = &layout;
  context.dt = m->opt.timestep;
  ClearanceMonitor monitor(context);
  std::vector<double> heading(ids.bodies.size());
  for (size_t b = 0; b < ids.bodies.size(); ++b) {
    const mjtNum* R = data->xmat + 9 * ids.bodies[b];
    heading[b] = std::atan2(R[3], R[0]);
  }
  ReplayStep step;
  step.d = data.get();
  step.heading = &heading;
  step.t = 0.25;
  monitor.Measure(step);
  ReplayReport report;
  monitor.Report(step, &report);
  EXPECT_TRUE(report.checks.empty());  // a figure, not a check
  return report.clearance;
}

TEST_F(ClearanceMonitorTest, WallAheadOfTheTractor) {
  const ClearanceFigures f = MeasureAtStart({{{50, -100}, {60, -100}, {60, 100}, {50, 100}}});
  ASSERT_TRUE(f.min_m);
  EXPECT_NEAR(*f.min_m, (50 - 37) * kInch, 1e-6);
  EXPECT_EQ(f.body, "tractor");
  EXPECT_EQ(f.obstacle, 0);
  EXPECT_DOUBLE_EQ(f.time_s, 0.25);
}

TEST_F(ClearanceMonitorTest, ClosestOfSeveralObstaclesAndBodies) {
  // a post 5 in behind the trailer's rear edge, a wall 20 in beside the tractor
  const ClearanceFigures f = MeasureAtStart({
      {{-10, 31}, {30, 31}, {30, 40}, {-10, 40}},
      {{-70, -1}, {-64.25, -1}, {-64.25, 1}, {-70, 1}},
  });
  ASSERT_TRUE(f.min_m);
  EXPECT_NEAR(*f.min_m, 5 * kInch, 1e-6);
  EXPECT_EQ(f.body, "trailer1");
  EXPECT_EQ(f.obstacle, 1);
}

TEST_F(ClearanceMonitorTest, CornerToCornerDistance) {
  // an obstacle whose nearest feature is its corner (40, 21) against the
  // tractor's front-left corner (37, 11): sqrt(3^2 + 10^2) in
  const ClearanceFigures f = MeasureAtStart({{{40, 21}, {50, 21}, {50, 30}, {40, 30}}});
  ASSERT_TRUE(f.min_m);
  EXPECT_NEAR(*f.min_m, std::hypot(3, 10) * kInch, 1e-6);
}

TEST_F(ClearanceMonitorTest, OverlapIsZero) {
  const ClearanceFigures f = MeasureAtStart({{{30, -5}, {45, -5}, {45, 5}, {30, 5}}});
  ASSERT_TRUE(f.min_m);
  EXPECT_EQ(*f.min_m, 0);
}

TEST_F(ClearanceMonitorTest, NoObstaclesNoFigure) {
  const ClearanceFigures f = MeasureAtStart({});
  EXPECT_FALSE(f.min_m);
  EXPECT_EQ(f.obstacle, -1);
}

}  // namespace
}  // namespace pathwarp
