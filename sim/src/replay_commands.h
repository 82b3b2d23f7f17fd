// The replay's command stage (replay.cc): what the vehicle is asked to do at
// one simulator step. The reference inputs of the plan, the TV-LQR feedback on
// the measured pose (tracking controller), the wheel commands of the nominal
// vehicle with the servos' lag led, and the actuators as a model error has
// them (steering calibration, delay). Private to pathwarp_sim.
#ifndef PATHWARP_SIM_SRC_REPLAY_COMMANDS_H_
#define PATHWARP_SIM_SRC_REPLAY_COMMANDS_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

#include "pathwarp/sim/model_error.h"
#include "pathwarp/sim/random.h"
#include "pathwarp/sim/reference_trajectory.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/sim/replay_ids.h"
#include "pathwarp/sim/tracking_controller.h"
#include "pathwarp/sim/wheel_commands.h"

namespace pathwarp {

// Feed-forward compensation of the servos' lag, from the compiled model.
struct ServoLead {
  std::vector<double> steer_rate, steer_accel;  // per wheel: c / kp, I / kp
  std::vector<double> drive_rate;               // per wheel: J / kv
};

// `d` at the start pose after mj_forward (its mass matrix is read).
ServoLead ComputeServoLead(const mjModel* m, const mjData* d, const ReplayIds& ids,
                           const WheelCommandMap& map);

// What the command stage reads from the replay's setup; all of it must
// outlive the stage.
struct CommandReference {
  const WheelCommandMap* map = nullptr;  // the controller's (nominal) vehicle
  const ReferenceTrajectory* ref = nullptr;
  const TrackingController* lqr = nullptr;  // null: open loop
  // reference wheel angles' first and second and spin rates' first time
  // derivatives, wheels x (N + 1)
  const Eigen::MatrixXd* steer_dot = nullptr;
  const Eigen::MatrixXd* steer_ddot = nullptr;
  const Eigen::MatrixXd* spin_dot = nullptr;
  const ServoLead* lead = nullptr;                  // of the nominal model
  const ReplayOptions* options = nullptr;           // the test-only filters
  double meters_per_unit = 1;                       // of the feedback noise's units
  double tractor_wheelbase = 0, tractor_track = 0;  // SI
};

// The actuators as the model error has them: steering calibration of the
// tractor's wheels and a delay line of whole control vectors.
class Actuators {
 public:
  // `error` null: ideal actuators. `d` holds the start's controls.
  Actuators(const mjModel* m, const mjData* d, const ReplayIds& ids, const WheelCommandMap& map,
            const ModelError* error);
  // d->ctrl holds this step's commands; replaces them by what reaches the
  // actuators at `step`
  void Apply(const mjModel* m, mjData* d, int step);

 private:
  int nu_;
  double bias_ = 0, gain_ = 1;
  std::vector<int> tractor_steer_;
  int slots_ = 1;
  std::vector<double> line_;  // slots_ x nu_
};

// The commands of every step of one replay. Allocates in its constructor
// and in the first Apply only (the wheel commands' vectors).
class CommandStage {
 public:
  // `m` the simulated model, `ids` its ids; `d` at the start (after
  // mj_forward); `error` null for the nominal model. Everything must outlive
  // the stage.
  CommandStage(const CommandReference& reference, const mjModel* m, const mjData* d,
               const ReplayIds& ids, const ModelError* error);

  // Writes d->ctrl for the step `step` of the replay, at plan step `i_plan`
  // (negative in the first settle, N and beyond in the last), reference
  // column k = clamp(i_plan, 0, N), time t = i_plan dt; `heading` the
  // measured heading of each body (rad), after mj_step1.
  void Apply(int step, int i_plan, int k, double t, const std::vector<double>& heading, mjData* d);

  // the wheel commands of the last Apply, before the actuators' error
  const WheelCommands& commands() const { return commands_; }

 private:
  // the measured state fed back: pose and headings, with the noise of the
  // model error; steering states as commanded
  void MeasuredState(const mjData* d, const std::vector<double>& heading);
  // reference inputs plus the feedback into u_, and the state to command into x_cmd_
  void Inputs(bool moving, int k, const mjData* d, const std::vector<double>& heading);
  // wheel commands with the servos' lead into d->ctrl, clamped to the ranges
  void WriteControls(bool moving, int k, mjData* d) const;
  // the commanded steering states integrate the steering-rate inputs
  void AdvanceSteering(bool moving, int k);

  CommandReference ref_;
  const mjModel* m_;
  const ReplayIds* ids_;
  bool tracking_;
  Actuators actuators_;
  double dt_;
  std::vector<int> steer_states_, steer_inputs_;  // steering states and their rate inputs
  double phi_max_;  // bicycle angle at which the inner front wheel meets its joint range
  Random noise_;
  double position_noise_ = 0, heading_noise_ = 0;  // m, rad
  Eigen::VectorXd phi_c_;  // commanded steering states (only steering components used)
  Eigen::VectorXd x_fb_, x_cmd_, u_, e_, du_;
  WheelCommandData wdata_;
  WheelCommands commands_;
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_SRC_REPLAY_COMMANDS_H_
