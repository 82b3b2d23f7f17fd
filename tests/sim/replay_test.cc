#include "pathwarp/sim/replay.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/wheel_commands.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/scenario_loader.h"
#include "sim/mujoco_fixture.h"
#include "sim/test_plans.h"

namespace pathwarp {
namespace {

using ReplayTest = ::pathwarp::testing::MuJoCoTest;

std::string ScenarioPath(const std::string& name) {
  return std::string(PATHWARP_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

// a rest-to-rest plan: speed a (1 - cos 2 pi t), steering rate c sin 2 pi t
Plan SmoothPlan(const Scenario& s, double a, double c) {
  Plan p = testing::TwoHarmonicPlan(s);
  p.coefficients(0, 0) = a;
  p.coefficients(0, 1) = -a;
  p.coefficients(1, 2) = c;
  return p;
}

void Print(const std::string& what, const ReplayReport& r) {
  std::printf(
      "[%s] %s: T %.2f s, position error max %.2f mm (rms %.2f), final %.2f mm, heading max "
      "%.3f deg, final %.4f deg, hitch max %.3f deg, slip lateral %.2f mm/s longitudinal %.2f "
      "mm/s (cross-check %.2g), steering %.1f deg (commanded wheel %.1f, range %.1f), "
      "collisions %d, %.0fx real time\n",
      what.c_str(), r.Verdict().c_str(), r.plan_duration_s, 1e3 * r.tracking.max_position_error_m,
      1e3 * r.tracking.rms_position_error_m, 1e3 * r.tracking.final_position_error_m,
      r.tracking.max_heading_error_deg, r.tracking.final_heading_error_deg,
      r.tracking.max_hitch_error_deg, 1e3 * r.slip.max_lateral_mps,
      1e3 * r.slip.max_longitudinal_mps, r.slip.max_cross_check_difference_mps,
      r.limits.max_steering_deg, r.limits.max_commanded_wheel_steer_deg, r.limits.steer_range_deg,
      r.collisions.count, r.realtime_factor);
  if (r.open_loop) {
    std::printf(
        "    open loop: position error max %.2f mm, final %.2f mm, heading final %.4f deg\n",
        1e3 * r.open_loop->tracking.max_position_error_m,
        1e3 * r.open_loop->tracking.final_position_error_m,
        r.open_loop->tracking.final_heading_error_deg);
  }
  for (const ReplayCheck* c : r.FailedChecks()) {
    std::printf("    failed %s: %g > %g %s\n", c->name.c_str(), c->value, c->threshold,
                c->message.c_str());
  }
}

const ReplayCheck* FindCheck(const ReplayReport& r, const std::string& name) {
  for (const ReplayCheck& c : r.checks) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

// The tracking controller's errors are at most `factor` times those of the
// open loop on the same plan (ReplayReport::open_loop): the maximum and the
// final position error, and the final heading error when the open loop has
// one (a straight run ends on its heading either way).
void ExpectTracksBetterThanOpenLoop(const ReplayReport& r, double factor = 0.3) {
  ASSERT_TRUE(r.open_loop);
  const TrackingFigures& open = r.open_loop->tracking;
  EXPECT_LE(r.tracking.max_position_error_m, factor * open.max_position_error_m)
      << "open loop " << open.max_position_error_m;
  EXPECT_LE(r.tracking.final_position_error_m, factor * open.final_position_error_m)
      << "open loop " << open.final_position_error_m;
  if (open.final_heading_error_deg > 1e-3) {
    EXPECT_LE(r.tracking.final_heading_error_deg, factor * open.final_heading_error_deg)
        << "open loop " << open.final_heading_error_deg;
  }
}

// a steerable-trailer version of the paper's vehicle
Scenario SteerableTrailerVehicle() {
  Scenario s = testing::PaperVehicle();
  s.vehicle.trailers[0].steerable = true;
  s.start = Eigen::VectorXd::Zero(s.vehicle.num_states());
  s.goal = s.start;
  return s;
}

// ---------------------------------------------------------------- commands

TEST(WheelCommands, InnerAndOuterWheelsOfAKnownTurn) {
  const Scenario s = testing::PaperVehicle();
  const VehicleLayout layout = MakeVehicleLayout(s);
  const WheelCommandMap map(layout);
  WheelCommandData data = map.CreateData();
  WheelCommands c;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(map.model().num_states());
  const double phi = 20 * kPi / 180, u1 = 0.5;  // left turn, 0.5 m/s at the front axle
  x[2] = phi;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(map.model().num_inputs());
  u[0] = u1;
  map.Compute(x, u, &data, &c);
  ASSERT_EQ(map.num_wheels(), 6);
  const double L = 26.5 * 0.0254, b = 9 * 0.0254;
  const double R = L / std::tan(phi), yaw_rate = u1 * std::sin(phi) / L;
  // front: each wheel's normal through the centre (0, R); speed = yaw rate x distance
  EXPECT_NEAR(c.steer_angle[0], std::atan(L / (R - b)), 1e-12);
  EXPECT_NEAR(c.steer_angle[1], std::atan(L / (R + b)), 1e-12);
  const auto [left, right] = AckermannWheelAngles(L, 2 * b, phi);
  EXPECT_NEAR(c.steer_angle[0], left, 1e-12);
  EXPECT_NEAR(c.steer_angle[1], right, 1e-12);
  EXPECT_GT(c.steer_angle[0], c.steer_angle[1]);  // inner wheel turns more
  const double r = map.wheels()[0].rolling_radius;
  EXPECT_NEAR(r, 4 * 0.0254 - layout.wheel_sink, 1e-12);
  EXPECT_NEAR(c.spin_rate[0] * r, yaw_rate * std::hypot(L, R - b), 1e-12);
  EXPECT_NEAR(c.spin_rate[1] * r, yaw_rate * std::hypot(L, R + b), 1e-12);
  EXPECT_LT(c.spin_rate[0], c.spin_rate[1]);  // inner wheel rolls slower
  // rear wheels: straight, at yaw rate x (R -+ b)
  EXPECT_EQ(c.steer_angle[2], 0);
  EXPECT_NEAR(c.spin_rate[2] * r, yaw_rate * (R - b), 1e-12);
  EXPECT_NEAR(c.spin_rate[3] * r, yaw_rate * (R + b), 1e-12);
  // reversing mirrors the speeds, not the angles
  u[0] = -u1;
  WheelCommands back;
  map.Compute(x, u, &data, &back);
  EXPECT_NEAR(back.spin_rate[0], -c.spin_rate[0], 1e-12);
  EXPECT_EQ(back.steer_angle[0], c.steer_angle[0]);
  // the bicycle angle back from the wheel angles
  EXPECT_NEAR(map.BicycleAngle(c.steer_angle[0], c.steer_angle[1]), phi, 1e-12);
}

TEST(WheelCommands, SteerableTrailerWheelsShareOneCentre) {
  const Scenario s = SteerableTrailerVehicle();
  const VehicleLayout layout = MakeVehicleLayout(s);
  const WheelCommandMap map(layout);
  WheelCommandData data = map.CreateData();
  WheelCommands c;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(map.model().num_states());
  x[2] = 0.1;   // steering
  x[4] = -0.2;  // trailer heading
  x[5] = 0.3;   // trailer wheel angle alpha
  Eigen::VectorXd u = Eigen::VectorXd::Zero(map.model().num_inputs());
  u[0] = 1;
  map.Compute(x, u, &data, &c);
  // both trailer wheels' normals meet the normal of the axle midpoint's
  // velocity e(theta + alpha) at one point: the trailer's centre of rotation
  const double b = layout.trailers[0].track / 2;
  const double tl = std::tan(c.steer_angle[4]), tr = std::tan(c.steer_angle[5]),
               tm = std::tan(x[5]);
  // normal of a wheel at (0, y) with angle d meets the axle line (x = 0)... in
  // the trailer frame the normal through (0, y) is y + s (-sin d, cos d); all
  // three normals through one point: x_c = -s sin d and y_c = y + s cos d
  // give y_c = y - x_c / tan d for each
  const double x_c = (b - (-b)) / (1 / tl - 1 / tr);  // from the two wheels
  EXPECT_NEAR(b - x_c / tl, 0 - x_c / tm, 1e-9);
  EXPECT_GT(c.steer_angle[4], 0);
  EXPECT_GT(c.steer_angle[5], 0);
  // alpha = 0 and a straight vehicle: straight trailer wheels
  map.Compute(Eigen::VectorXd::Zero(map.model().num_states()), u, &data, &c);
  EXPECT_NEAR(c.steer_angle[4], 0, 1e-15);
  EXPECT_NEAR(c.steer_angle[5], 0, 1e-15);
}

// ---------------------------------------------------------------- replays

TEST_F(ReplayTest, StraightLineTracksClosely) {
  const Scenario s = testing::PaperVehicle();
  const ReplayReport r = Replay(s, SmoothPlan(s, 60, 0));
  Print("straight", r);
  EXPECT_TRUE(r.feasible) << r.Verdict();
  EXPECT_TRUE(r.completed);
  // measured: 0.08 mm tracked, 1.16 mm open loop
  ExpectTracksBetterThanOpenLoop(r);
  EXPECT_LT(r.tracking.final_heading_error_deg, 0.01);
  EXPECT_LT(r.slip.max_lateral_mps, 1e-3);
  EXPECT_LT(r.slip.max_longitudinal_mps, 1e-3);
  EXPECT_EQ(r.collisions.count, 0);
  // the duration puts the faster driven wheel at max_speed: peak speed 2a/T
  EXPECT_NEAR(r.plan_duration_s, 2 * 60 * 0.0254 / s.simulation.max_speed, 0.003);
  ASSERT_EQ(r.checks.size(), 9u);  // no trailer steering, hitch unlimited
}

TEST_F(ReplayTest, GentleTurnTracksClosely) {
  const Scenario s = testing::PaperVehicle();
  ReplayRecording rec;
  const ReplayReport r = Replay(s, SmoothPlan(s, 100, 0.6), {}, &rec);
  Print("turn", r);
  EXPECT_TRUE(r.feasible) << r.Verdict();
  // measured: 0.41 mm tracked, 1.75 mm open loop; final heading 0.0054 deg, 0.027
  ExpectTracksBetterThanOpenLoop(r);
  EXPECT_LT(r.tracking.max_hitch_error_deg, 0.1);
  EXPECT_LT(std::max(r.slip.max_lateral_mps, r.slip.max_longitudinal_mps), 2e-3);
  EXPECT_NEAR(r.limits.max_steering_deg, 0.6 / kPi * 180 / kPi, 0.5);
  // the two slip measurements agree; the slip is not zero
  EXPECT_GT(r.slip.max_lateral_mps, 1e-5);
  EXPECT_LT(r.slip.max_cross_check_difference_mps, 1e-9);
  // the recording: frames at 30 fps over the whole replay, traces, goal
  EXPECT_NEAR(rec.frames.size(), r.duration_s * 30, 2);
  EXPECT_EQ(rec.planned_axle_traces.size(), 2u);
  EXPECT_EQ(rec.goal_axles.size(), 2u);
  EXPECT_EQ(rec.verdict, "feasible");
  ASSERT_FALSE(rec.frames.empty());
  EXPECT_EQ(rec.frames[0].axles.size(), 2u);
}

TEST_F(ReplayTest, SteeringRateFeedbackAndOpenLoopRun) {
  const Scenario s = SteerableTrailerVehicle();
  Plan plan = SmoothPlan(s, 100, 0.4);
  plan.coefficients(2, 2) = -0.5;  // the trailer's wheels steer too
  ReplayOptions opt;
  opt.controller = Controller::kOpenLoop;
  const ReplayReport open = Replay(s, plan, opt);
  Print("steerable trailer, open loop", open);
  EXPECT_FALSE(open.open_loop);
  EXPECT_EQ(open.controller, "open-loop");
  EXPECT_TRUE(open.feasible) << open.Verdict();
  const ReplayReport r = Replay(s, plan);
  Print("steerable trailer", r);
  EXPECT_TRUE(r.feasible) << r.Verdict();
  // the open-loop replay is the one the tracking replay compares with
  ASSERT_TRUE(r.open_loop);
  EXPECT_DOUBLE_EQ(r.open_loop->tracking.max_position_error_m, open.tracking.max_position_error_m);
  EXPECT_DOUBLE_EQ(r.open_loop->tracking.final_position_error_m,
                   open.tracking.final_position_error_m);
  // without feedback the steerable trailer drifts by millimetres (measured
  // 1.90 mm); with it, 0.26 mm
  EXPECT_GT(open.tracking.max_position_error_m, 1e-3);
  ExpectTracksBetterThanOpenLoop(r);
  EXPECT_LT(std::max(r.slip.max_lateral_mps, r.slip.max_longitudinal_mps), 5e-3);
  EXPECT_NE(FindCheck(r, "trailer_steering_range"), nullptr);
}

// a wheel steered against its plan, or driven at the wrong speed, slips
TEST_F(ReplayTest, InconsistentCommandsAreCaughtBySlip) {
  const Scenario s = SteerableTrailerVehicle();
  const Plan plan = SmoothPlan(s, 100, 0.4);
  const ReplayReport good = Replay(s, plan);
  ASSERT_TRUE(good.feasible) << good.Verdict();

  ReplayOptions against;
  against.compare_open_loop = false;
  // trailer left wheel: steered 5 deg against its planned angle
  against.command_filter = [](double, WheelCommands* c) {
    c->steer_angle[4] = -c->steer_angle[4] - 5 * kPi / 180;
  };
  const ReplayReport r = Replay(s, plan, against);
  Print("trailer wheel against its plan", r);
  const ReplayCheck* slip = FindCheck(r, "max_slip");
  ASSERT_NE(slip, nullptr);
  EXPECT_FALSE(slip->passed);
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.slip.worst_wheel, "trailer1_left_wheel");
  EXPECT_GT(r.slip.max_lateral_mps, 10 * good.slip.max_lateral_mps);

  // tractor front left wheel held straight through the turn
  ReplayOptions straight;
  straight.compare_open_loop = false;
  straight.command_filter = [](double, WheelCommands* c) { c->steer_angle[0] = 0; };
  const ReplayReport f = Replay(s, plan, straight);
  Print("front left wheel held straight", f);
  EXPECT_FALSE(FindCheck(f, "max_slip")->passed);
  EXPECT_GT(f.slip.max_lateral_mps, 0.02);
}

TEST_F(ReplayTest, PlanMustFitTheScenario) {
  const Scenario s = testing::PaperVehicle();
  Plan plan = SmoothPlan(s, 60, 0);
  plan.units = LengthUnit::kMeter;
  EXPECT_THROW(Replay(s, plan), std::invalid_argument);
  plan = SmoothPlan(s, 60, 0);
  plan.coefficients.conservativeResize(3, 5);
  EXPECT_THROW(Replay(s, plan), std::invalid_argument);
  plan = SmoothPlan(s, 60, 0);
  plan.states = Eigen::MatrixXd::Zero(2, 5);
  plan.states(0, 0) = 10;  // starts elsewhere
  EXPECT_THROW(Replay(s, plan), std::invalid_argument);
  ReplayOptions opt;
  opt.timestep = -1;
  EXPECT_THROW(Replay(s, SmoothPlan(s, 60, 0), opt), std::invalid_argument);
}

// ---------------------------------------------------------------- the paper's three cases

// the unconstrained plan asks the steering joints (a 30 deg linkage,
// vehicle.tractor.max_steering) for more than their range
TEST_F(ReplayTest, DockFreeIsInfeasibleOnSteering) {
  Scenario s;
  const Plan plan = PlanScenarioFile(ScenarioPath("tt-dock-free"), &s);
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  warnings_.clear();
  const ReplayReport r = Replay(s, plan);
  warnings_.clear();  // a diverging replay may raise MuJoCo warnings: reported, not a test failure
  Print("dock-free in the dock world", r);
  EXPECT_FALSE(r.feasible);
  const ReplayCheck* steering = FindCheck(r, "steering_range");
  ASSERT_NE(steering, nullptr);
  EXPECT_FALSE(steering->passed);
  EXPECT_GT(steering->value, steering->threshold);
  EXPECT_NE(r.Verdict().find("steering_range"), std::string::npos);
}

// the limits-only plan ignores the dock (collision_points: 0), which stays in
// the MuJoCo world
TEST_F(ReplayTest, DockLimitsCollidesWithTheDock) {
  Scenario s;
  const Plan plan = PlanScenarioFile(ScenarioPath("tt-dock-limits"), &s);
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  ASSERT_FALSE(s.obstacles.empty());
  const ReplayReport r = Replay(s, plan);
  warnings_.clear();
  Print("dock-limits in the dock world", r);
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(FindCheck(r, "steering_range")->passed);
  const ReplayCheck* collision = FindCheck(r, "collision");
  EXPECT_FALSE(collision->passed);
  EXPECT_GT(r.collisions.count, 0);
  ASSERT_FALSE(r.collisions.pairs.empty());
  EXPECT_EQ(r.collisions.pairs[0].obstacle_geom.rfind("obstacle0_part", 0), 0u);
  EXPECT_TRUE(r.collisions.first_time_s.has_value());
}

TEST_F(ReplayTest, DockCollisionIsFeasibleAndTracksClosely) {
  Scenario s;
  const Plan plan = PlanScenarioFile(ScenarioPath("tt-dock-collision"), &s);
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged) << plan.summary.message;
  const ReplayReport r = Replay(s, plan);
  Print("dock-collision", r);
  EXPECT_TRUE(r.feasible) << r.Verdict();
  EXPECT_EQ(r.collisions.count, 0);
  // measured: 0.32 mm (final 0.17) tracked, 2.10 mm (final 1.67) open loop
  ExpectTracksBetterThanOpenLoop(r);
  EXPECT_LT(std::max(r.slip.max_lateral_mps, r.slip.max_longitudinal_mps), 2e-3);
}

// tracking beats open loop on the docking plan that is feasible for the joints
TEST_F(ReplayTest, TrackingBeatsOpenLoopOnTheDocking) {
  Scenario s;
  const Plan plan = PlanScenarioFile(ScenarioPath("tt-dock-limits"), &s);
  s.obstacles.clear();  // the tracking figures, without the dock in the way
  const ReplayReport r = Replay(s, plan);
  Print("dock-limits without the dock", r);
  EXPECT_TRUE(r.feasible) << r.Verdict();
  // measured: 0.90 mm (final 0.10) tracked, 4.38 mm (final 3.05) open loop
  ExpectTracksBetterThanOpenLoop(r);
}

// halving the step changes neither the verdict nor the figures by more than
// 15 % (measured: max error 0.90 and 1.01 mm, final 0.10 and 0.11 mm, slip
// 0.76 mm/s both)
TEST_F(ReplayTest, HalvingTheTimestepKeepsVerdictAndFigures) {
  Scenario s;
  const Plan plan = PlanScenarioFile(ScenarioPath("tt-dock-limits"), &s);
  s.obstacles.clear();
  ReplayOptions opt;
  opt.compare_open_loop = false;
  opt.timestep = 0.002;
  const ReplayReport a = Replay(s, plan, opt);
  opt.timestep = 0.001;
  const ReplayReport b = Replay(s, plan, opt);
  Print("2 ms", a);
  Print("1 ms", b);
  EXPECT_EQ(a.Verdict(), b.Verdict());
  const auto expect_within = [](double x, double y, double relative, const char* what) {
    EXPECT_LE(std::abs(x - y), relative * std::max(std::abs(x), std::abs(y)))
        << what << ": " << x << " at 2 ms, " << y << " at 1 ms";
  };
  expect_within(a.tracking.max_position_error_m, b.tracking.max_position_error_m, 0.15,
                "max position error");
  expect_within(a.tracking.final_position_error_m, b.tracking.final_position_error_m, 0.15,
                "final position error");
  expect_within(a.slip.max_lateral_mps, b.slip.max_lateral_mps, 0.15, "lateral slip");
  expect_within(a.limits.max_steering_deg, b.limits.max_steering_deg, 0.01, "steering");
}

}  // namespace
}  // namespace pathwarp
