// Fault injection (model_error.h): the paper's docking plan (tt-dock-collision)
// replayed with one deliberate fault of the simulated vehicle, and the check
// that should catch it. Each fault is also replayed without the fault in the
// same conditions, where the same check passes, so that it is the fault that
// trips the check.
//
// What the tracking controller absorbs is stated too: a 3 deg steering bias and
// a 5 % wheel radius error are corrected by its feedback (its errors stay far
// below the thresholds), so they are caught where the plan is driven by its
// feed-forward alone (the open-loop controller); friction 0.2 holds the
// vehicle at the scenario's 0.5 m/s and lets it slide at 1 m/s.
#include "pathwarp/sim/model_error.h"

#include <gtest/gtest.h>

#include <string>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/tools/plan_chain.h"

namespace pathwarp {
namespace {

struct Docking {
  Scenario scenario;
  Plan plan;
};

const Docking& GetDocking() {
  static const Docking d = [] {
    Docking d;
    d.plan = PlanScenarioFile(
        std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-collision.yaml", &d.scenario);
    return d;
  }();
  return d;
}

const ReplayCheck& Check(const ReplayReport& r, const std::string& name) {
  for (const ReplayCheck& c : r.checks) {
    if (c.name == name) return c;
  }
  static const ReplayCheck missing{};
  ADD_FAILURE() << "no check " << name;
  return missing;
}

// replays of the docking plan with `controller` at `max_speed` (m/s), with
// and without `fault`
struct FaultReplay {
  ReplayReport nominal, faulty;
};

FaultReplay ReplayFault(const ModelError& fault, Controller controller, double max_speed = 0.5) {
  const Docking& d = GetDocking();
  Scenario s = d.scenario;
  s.simulation.max_speed = max_speed;
  ReplayOptions o;
  o.controller = controller;
  o.compare_open_loop = false;
  const Replayer replayer(s, d.plan, o);
  const ModelError none;
  return {replayer.Run(&none), replayer.Run(&fault)};
}

void ExpectCaughtBy(const FaultReplay& r, const std::string& check) {
  const ReplayCheck& ok = Check(r.nominal, check);
  const ReplayCheck& bad = Check(r.faulty, check);
  EXPECT_TRUE(ok.passed) << check << " without the fault: " << ok.value << " > " << ok.threshold;
  EXPECT_FALSE(bad.passed) << check << " with the fault: " << bad.value << " <= " << bad.threshold;
  EXPECT_FALSE(r.faulty.feasible);
}

TEST(FaultInjection, SteeringBiasOf3DegIsCaughtByMaxHeadingError) {
  ModelError fault;
  fault.steering_bias = 3 * kRadPerDeg;
  ExpectCaughtBy(ReplayFault(fault, Controller::kOpenLoop), "max_heading_error");
  // the tracking controller's feedback corrects it
  const FaultReplay tracking = ReplayFault(fault, Controller::kTracking);
  EXPECT_TRUE(tracking.faulty.feasible) << tracking.faulty.Verdict();
  EXPECT_LT(Check(tracking.faulty, "max_heading_error").value,
            0.5 * Check(tracking.faulty, "max_heading_error").threshold);
}

TEST(FaultInjection, WheelRadius5PercentOffIsCaughtByFinalPositionError) {
  for (double error : {0.05, -0.05}) {
    SCOPED_TRACE(error);
    ModelError fault;
    fault.wheel_radius_error = {error, error};
    ExpectCaughtBy(ReplayFault(fault, Controller::kOpenLoop), "final_position_error");
    const FaultReplay tracking = ReplayFault(fault, Controller::kTracking);
    EXPECT_TRUE(tracking.faulty.feasible) << tracking.faulty.Verdict();
  }
}

TEST(FaultInjection, Friction02IsCaughtByMaxSlip) {
  ModelError fault;
  fault.friction = 0.2;
  ExpectCaughtBy(ReplayFault(fault, Controller::kTracking, 1.0), "max_slip");
  // at the scenario's own 0.5 m/s the tyres hold
  const FaultReplay slow = ReplayFault(fault, Controller::kTracking, 0.5);
  EXPECT_TRUE(Check(slow.faulty, "max_slip").passed) << Check(slow.faulty, "max_slip").value;
}

TEST(FaultInjection, ActuatorDelayOf150msIsCaughtBySimulationStable) {
  ModelError fault;
  fault.actuator_delay_s = 0.150;
  const FaultReplay r = ReplayFault(fault, Controller::kTracking);
  ExpectCaughtBy(r, "simulation_stable");
  // the tracking loop with the delay oscillates away from the plan
  EXPECT_NE(r.faulty.warnings.find("diverged"), std::string::npos) << r.faulty.warnings;
  EXPECT_FALSE(Check(r.faulty, "max_position_error").passed);
}

TEST(ModelError, IsValidNamesTheField) {
  std::string error;
  ModelError e;
  EXPECT_TRUE(e.IsValid(2, &error)) << error;
  e.mass_scale = {1.0};
  EXPECT_FALSE(e.IsValid(2, &error));
  EXPECT_NE(error.find("mass_scale"), std::string::npos) << error;
  e = {};
  e.friction = -0.1;
  EXPECT_FALSE(e.IsValid(2, &error));
  EXPECT_NE(error.find("friction"), std::string::npos) << error;
  e = {};
  e.actuator_delay_s = -1;
  EXPECT_FALSE(e.IsValid(2, &error));
  EXPECT_NE(error.find("actuator_delay_s"), std::string::npos) << error;
  e = {};
  e.wheel_radius_error = {0, -1};
  EXPECT_FALSE(e.IsValid(2, &error));
  EXPECT_NE(error.find("wheel_radius_error"), std::string::npos) << error;
}

TEST(ModelError, ReplayerRefusesAnInvalidError) {
  const Docking& d = GetDocking();
  ReplayOptions o;
  o.compare_open_loop = false;
  const Replayer replayer(d.scenario, d.plan, o);
  ModelError e;
  e.hitch_offset_error = {0.1, 0.2};  // one trailer
  EXPECT_THROW(replayer.Run(&e), std::invalid_argument);
}

}  // namespace
}  // namespace pathwarp
