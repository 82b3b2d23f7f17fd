// The replay's measurements (replay.h), one monitor per concern: each is fed
// every simulator step and, at the end, writes its part of the report (its
// figures and its checks). Adding a metric means adding a monitor; the loop
// that steps MuJoCo and applies the commands does not change.
//
// Monitors read the simulation, never write it. Their order in the replay
// (replay.cc) is the order of the checks in the report.
#ifndef PATHWARP_SIM_REPLAY_MONITOR_H_
#define PATHWARP_SIM_REPLAY_MONITOR_H_

#include <mujoco/mujoco.h>

#include <vector>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/reference_trajectory.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/sim/replay_ids.h"
#include "pathwarp/sim/wheel_commands.h"

namespace pathwarp {

// What stays fixed during one replay. Everything must outlive the monitors.
struct ReplayContext {
  const mjModel* m = nullptr;            // the simulated model
  const ReplayIds* ids = nullptr;        // ids in m
  const WheelCommandMap* map = nullptr;  // the controller's (nominal) vehicle
  const ReferenceTrajectory* ref = nullptr;
  const Scenario* scenario = nullptr;     // the simulated scenario (file units)
  const VehicleLayout* layout = nullptr;  // its SI layout
  double dt = 0;                          // simulator step (s)
};

// One simulator step as the monitors see it: after mj_step1 (positions,
// contacts and constraint velocities current), with the wheel commands the
// controller asks for at this step.
struct ReplayStep {
  const mjData* d = nullptr;
  int step = 0;  // steps since the replay began
  int k = 0;     // reference column of this time (clamped to [0, N])
  double t = 0;  // s since the plan started (negative in the first settle)
  const std::vector<double>* heading = nullptr;  // measured heading per body (rad), tractor first
  const WheelCommands* commands = nullptr;       // asked for (before any actuator error)
};

class ReplayMonitor {
 public:
  virtual ~ReplayMonitor() = default;
  // once per simulator step
  virtual void Measure(const ReplayStep& step) = 0;
  // once after the last step, with the final state (after mj_forward; its
  // `commands` is null): writes this monitor's figures and checks
  virtual void Report(const ReplayStep& final_state, ReplayReport* report) = 0;
};

// Appends {name, value, threshold, value <= threshold, message}.
void AddCheck(ReplayReport* report, const std::string& name, double value, double threshold,
              const std::string& message = "");

}  // namespace pathwarp

#endif  // PATHWARP_SIM_REPLAY_MONITOR_H_
