// Physics replay of a plan in MuJoCo: the scenario's vehicle model
// (mjcf_builder.h) starts at rest at the plan's start, is driven by per-wheel
// commands (wheel_commands.h) from the plan, optionally with feedback
// (tracking_controller.h), and is measured at every step against the plan.
//
// Timeline (simulated seconds): settle_before_s at rest, the plan's duration
// T (reference_trajectory.h: the faster driven wheel peaks at the scenario's
// simulation.max_speed), then settle_after_s at rest with the wheels held
// still and the steering held; final errors are measured at the very end.
//
// Every check in the report is a measured fact with its threshold; the plan
// is feasible when all checks pass. MuJoCo warnings, non-finite states and
// divergence stop the replay and fail the "simulation_stable" check.
#ifndef PATHWARP_SIM_REPLAY_H_
#define PATHWARP_SIM_REPLAY_H_

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/model_error.h"
#include "pathwarp/sim/recording.h"
#include "pathwarp/sim/tracking_controller.h"
#include "pathwarp/sim/wheel_commands.h"

namespace pathwarp {

struct ReplayOptions {
  // tracking (feed-forward + time-varying LQR) or open-loop (feed-forward
  // only); unset: the scenario's simulation.controller.
  std::optional<Controller> controller;
  // simulator step (s); unset: the scenario's simulation.timestep
  std::optional<double> timestep;
  // feedback period (s), rounded to a whole number of steps (at least one)
  double control_period = 0.01;
  LqrWeights weights;
  double settle_before_s = 0.2;  // at rest before the plan starts
  double settle_after_s = 0.5;   // at rest after it ends

  // thresholds; unset: the scenario's simulation settings
  std::optional<double> max_position_error;        // m, any axle, any time
  std::optional<double> max_heading_error_deg;     // any body's heading and the final heading
  std::optional<double> max_slip;                  // m/s, lateral or longitudinal, any wheel
  std::optional<double> max_final_position_error;  // m, tractor rear axle at the end
  // any axle farther than this from the plan (m) stops the replay as diverged
  double divergence_distance = 2.0;

  // also replay open loop and report its figures (tracking only)
  bool compare_open_loop = true;
  // frames per second of the recording (when one is passed to Replay)
  double record_fps = 30;
  // fill ReplayReport::profile (benchmarks): where the stepping loop's wall
  // time goes. MuJoCo's own timers need mjcb_time set by the caller.
  bool profile = false;

  // For tests: called with the time since the plan started (s; negative in
  // the first settle) and the wheel commands (WheelCommandMap order) just
  // before they are applied, to make them deliberately inconsistent.
  std::function<void(double, WheelCommands*)> command_filter;
  // For tests (the regression suite's mutation tests, docs/testing.md):
  // called at every feedback step of the "tracking" controller with the
  // reference step k, the state x it measured and the controller, after
  // du = -K e was computed, to change du deliberately (weaker gains, an
  // error left unwrapped).
  std::function<void(int k, const Eigen::VectorXd& x, const TrackingController& lqr,
                     Eigen::VectorXd* du)>
      feedback_filter;

  // True when usable; otherwise false and, when `error` is not null, a
  // message naming the first bad field.
  bool IsValid(std::string* error = nullptr) const;
};

// One pass/fail check: the measured value against its threshold (same units).
struct ReplayCheck {
  std::string name;
  double value = 0;
  double threshold = 0;
  bool passed = false;
  std::string message;  // what was measured and why it failed; may be empty
};

// A collision between a vehicle geom and an obstacle geom.
struct CollisionPair {
  std::string vehicle_geom;
  std::string obstacle_geom;
  double first_time_s = 0;  // since the plan started
  double max_penetration_m = 0;
};

// Tracking figures (SI, angles in degrees).
struct TrackingFigures {
  double max_position_error_m = 0;  // tractor rear-axle midpoint
  double rms_position_error_m = 0;
  double max_heading_error_deg = 0;  // tractor heading
  double max_hitch_error_deg = 0;    // any hitch angle theta_{k-1} - theta_k
  double max_trailer_heading_error_deg = 0;
  double final_position_error_m = 0;  // tractor rear axle at the end vs the plan's end
  double final_heading_error_deg = 0;
  // per body (tractor first): max and final axle position error
  std::vector<double> max_axle_position_error_m;
  std::vector<double> final_axle_position_error_m;
  std::vector<double> final_body_heading_error_deg;
  // tractor rear axle and heading at the end vs the scenario's goal
  double goal_position_error_m = 0;
  double goal_heading_error_deg = 0;
};

struct SlipFigures {
  double max_lateral_mps = 0;  // any wheel, any ground contact, any time
  double max_longitudinal_mps = 0;
  std::string worst_wheel;  // wheel (body name) with the largest slip
  // per wheel (WheelCommandMap order): max of lateral and longitudinal
  std::vector<std::string> wheels;
  std::vector<double> max_slip_mps;
  std::vector<double> off_ground_s;  // time without ground contact
  // largest |constraint-velocity slip - body-velocity slip| seen (m/s):
  // the two measurements' agreement
  double max_cross_check_difference_mps = 0;
};

struct CollisionFigures {
  int count = 0;  // contact episodes: a pair coming into contact
  int steps_in_contact = 0;
  std::optional<double> first_time_s;  // since the plan started
  double max_penetration_m = 0;
  std::vector<CollisionPair> pairs;
  // vehicle geoms other than wheels touching the ground
  int ground_contact_steps = 0;
  std::vector<std::string> ground_contact_geoms;
};

struct LimitFigures {
  double max_steering_deg = 0;               // bicycle angle from the front steering joints
  double max_jackknife_deg = 0;              // any hitch joint
  double max_wheel_steer_deg = 0;            // any steering joint (measured)
  double max_commanded_wheel_steer_deg = 0;  // any steered wheel (asked for)
  double steer_range_deg = 0;                // tractor steering joints' range
  std::optional<double> hitch_range_deg;     // unset: unlimited
  double steer_limit_active_s = 0;           // time with a steering joint on its limit
  double hitch_limit_active_s = 0;
  std::string worst_steer_joint;  // joint of the largest commanded angle
};

// Distance from the simulated body outlines (the scenario's body rectangles
// at the simulated poses) to the obstacle polygons, smallest over the run.
struct ClearanceFigures {
  std::optional<double> min_m;  // 0 when a body overlaps an obstacle; unset without obstacles
  std::string body;             // "tractor", "trailer1", ...: the closest body
  int obstacle = -1;            // index into the scenario's obstacles
  double time_s = 0;            // since the plan started
};

// The open-loop figures reported next to a tracking replay.
struct OpenLoopFigures {
  bool feasible = false;
  TrackingFigures tracking;
  SlipFigures slip;
};

// Where one replay's stepping loop spends its time (ReplayOptions::profile).
// The mujoco_* timers are MuJoCo's (mjData::timer, s), filled only when the
// caller has set mjcb_time; the others are measured by the replay.
struct ReplayProfile {
  int steps = 0;
  double loop_s = 0;      // the whole stepping loop (= ReplayReport::wall_time_s)
  double step1_s = 0;     // mj_step1: positions, collision, velocities
  double step2_s = 0;     // mj_step2: actuation, constraint solver, integration
  double commands_s = 0;  // feedback, wheel commands, actuator errors
  double monitors_s = 0;  // every monitor's Measure and the stability test
  double mujoco_collision_s = 0, mujoco_constraint_s = 0;  // mjTIMER_POS_COLLISION, _CONSTRAINT
  long long solver_iterations = 0;                         // summed over the steps
  long long contacts = 0;                                  // summed over the steps
};

struct ReplayReport {
  std::string controller;
  double duration_s = 0;       // simulated, settles included
  double plan_duration_s = 0;  // T
  // how real time maps to the plan's normalized time: "constant" (one scale,
  // peak driven-wheel speed at max_speed) or "time-optimal" (time_schedule.h)
  std::string schedule = "constant";
  double timestep_s = 0;
  double control_period_s = 0;  // tracking only
  double realtime_factor = 0;   // simulated time / wall time of the stepping loop
  double wall_time_s = 0;
  double model_build_s = 0;  // MJCF generation + compilation
  bool completed = false;    // ran to the end (false: stopped by an instability)
  bool feasible = false;     // all checks passed
  TrackingFigures tracking;
  SlipFigures slip;
  CollisionFigures collisions;
  LimitFigures limits;
  ClearanceFigures clearance;
  std::vector<ReplayCheck> checks;
  std::string warnings;  // DescribeWarnings and other instabilities; "" when none
  std::optional<OpenLoopFigures> open_loop;
  std::optional<ReplayProfile> profile;  // with ReplayOptions::profile

  // "feasible" or "infeasible: <failed check names>"
  std::string Verdict() const;
  // the failed checks
  std::vector<const ReplayCheck*> FailedChecks() const;
};

// Replays `plan` of `scenario` (the plan's states and inputs in the
// scenario's units and normalized time). Fills `recording`, when not null,
// with frames at options.record_fps, the planned axle traces, the goal axles
// and the verdict. Throws std::invalid_argument for invalid options, a plan
// that does not fit the scenario (names, sizes, start state) or an unusable
// vehicle; std::runtime_error when MuJoCo cannot load the model.
ReplayReport Replay(const Scenario& scenario, const Plan& plan, const ReplayOptions& options = {},
                    ReplayRecording* recording = nullptr);

namespace internal {
struct ReplaySetup;  // replay.cc
}  // namespace internal

// The same prepared once for many replays of one plan (validation): the
// nominal model, the reference, its wheel commands and the controller's
// gains are built by the constructor (which throws like Replay); Run may
// then be called concurrently from several threads.
class Replayer {
 public:
  Replayer(const Scenario& scenario, const Plan& plan, const ReplayOptions& options = {});
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  // One replay as Replay does it, of the nominal model when `error` is null,
  // otherwise of a model built with `error` (model_error.h; throws
  // std::invalid_argument when it is not valid for the vehicle).
  ReplayReport Run(const ModelError* error = nullptr, ReplayRecording* recording = nullptr) const;

  // the controller used
  Controller controller() const;

 private:
  std::unique_ptr<internal::ReplaySetup> setup_;
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_REPLAY_H_
