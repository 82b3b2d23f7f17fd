#include "pathwarp/sim/replay.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/sim/clearance_monitor.h"
#include "pathwarp/sim/collision_monitor.h"
#include "pathwarp/sim/frame_recorder.h"
#include "pathwarp/sim/ground_contact_monitor.h"
#include "pathwarp/sim/joint_limit_monitor.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/random.h"
#include "pathwarp/sim/reference_trajectory.h"
#include "pathwarp/sim/replay_ids.h"
#include "pathwarp/sim/replay_monitor.h"
#include "pathwarp/sim/slip_monitor.h"
#include "pathwarp/sim/stability_monitor.h"
#include "pathwarp/sim/tracking_monitor.h"

namespace pathwarp {
namespace {

bool Positive(const std::optional<double>& v) { return !v || (*v > 0 && std::isfinite(*v)); }

// checks that the plan belongs to the scenario
void CheckPlan(const Scenario& s, const Plan& plan, const TractorTrailerModel& model) {
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("plan does not fit the scenario: " + what);
  };
  if (plan.units != s.units) {
    fail(std::string("units ") + LengthUnitName(plan.units) + " vs " + LengthUnitName(s.units));
  }
  if (plan.coefficients.rows() != model.num_inputs()) {
    fail("expected " + std::to_string(model.num_inputs()) + " rows of coefficients, got " +
         std::to_string(plan.coefficients.rows()));
  }
  if (plan.coefficients.cols() < 1 || plan.coefficients.cols() % 2 != 1 ||
      (plan.harmonics > 0 && plan.coefficients.cols() != 2 * plan.harmonics + 1)) {
    fail("expected 2K+1 = " + std::to_string(2 * plan.harmonics + 1) +
         " columns of coefficients, got " + std::to_string(plan.coefficients.cols()));
  }
  if (!plan.coefficients.allFinite()) fail("non-finite coefficients");
  if (!plan.state_names.empty() &&
      static_cast<int>(plan.state_names.size()) != model.num_states()) {
    fail("expected " + std::to_string(model.num_states()) + " states, got " +
         std::to_string(plan.state_names.size()));
  }
  if (s.start.size() != model.num_states()) fail("scenario start has the wrong size");
  if (plan.states.rows() > 0 && plan.states.cols() == model.num_states()) {
    const Eigen::VectorXd x0 = plan.states.row(0).transpose();
    for (int i = 0; i < model.num_states(); ++i) {
      const double diff = model.IsPeriodic(i) ? WrapAngle(x0[i] - s.start[i]) : x0[i] - s.start[i];
      if (std::abs(diff) > 1e-6 * (1 + std::abs(s.start[i]))) {
        fail("the plan starts at state component " + std::to_string(i) + " = " +
             std::to_string(x0[i]) + ", the scenario at " + std::to_string(s.start[i]));
      }
    }
  }
}

// feed-forward compensation of the servos' lag, from the compiled model
struct ServoLead {
  std::vector<double> steer_rate, steer_accel;  // per wheel: c / kp, I / kp
  std::vector<double> drive_rate;               // per wheel: J / kv
};

ServoLead ComputeServoLead(const mjModel* m, const mjData* d, const ReplayIds& ids,
                           const WheelCommandMap& map) {
  ServoLead lead;
  const int n = map.num_wheels();
  lead.steer_rate.assign(n, 0);
  lead.steer_accel.assign(n, 0);
  lead.drive_rate.assign(n, 0);
  int driven = 0;
  for (int i = 0; i < n; ++i) driven += ids.drive_actuator[i] >= 0 ? 1 : 0;
  const double mass = m->body_subtreemass[ids.bodies[0]];
  for (int i = 0; i < n; ++i) {
    if (ids.steer_actuator[i] >= 0) {
      const double kp = m->actuator_gainprm[mjNGAIN * ids.steer_actuator[i]];
      const int dof = ids.steer_dof[i];
      lead.steer_rate[i] = m->dof_damping[dof] / kp;
      lead.steer_accel[i] = d->qM[m->dof_Madr[dof]] / kp;
    }
    if (ids.drive_actuator[i] >= 0) {
      const int a = ids.drive_actuator[i];
      const double kv = m->actuator_gainprm[mjNGAIN * a];
      const int dof = m->jnt_dofadr[m->actuator_trnid[2 * a]];
      const double r = map.wheels()[i].rolling_radius;
      // the wheel's own inertia and armature plus its share of the vehicle's mass
      const double inertia = d->qM[m->dof_Madr[dof]] + mass * r * r / driven;
      lead.drive_rate[i] = inertia / kv;
    }
  }
  return lead;
}

double Clamp(const mjModel* m, int actuator, double value) {
  if (!m->actuator_ctrllimited[actuator]) return value;
  return std::clamp(value, m->actuator_ctrlrange[2 * actuator],
                    m->actuator_ctrlrange[2 * actuator + 1]);
}

// a compiled model of the simulated vehicle with its ids
struct SimModel {
  Scenario scenario;  // what it was built from
  VehicleLayout layout;
  MjModelPtr model;
  std::string load_warning;
  ReplayIds ids;
  double build_s = 0;
};

// the model of `scenario` standing at `start` (scenario units), with the
// chassis masses and inertias scaled per body
SimModel BuildSimModel(const Scenario& scenario, const Eigen::VectorXd& start,
                       const WheelCommandMap& map, const std::vector<double>& mass_scale = {},
                       const std::vector<double>& inertia_scale = {}) {
  SimModel s;
  const auto begin = std::chrono::steady_clock::now();
  s.scenario = scenario;
  s.layout = MakeVehicleLayout(scenario);
  s.model = LoadModelFromString(BuildMjcf(scenario, start), {}, &s.load_warning);
  s.ids = FindReplayIds(s.model.get(), s.layout, map);
  if (!mass_scale.empty() || !inertia_scale.empty()) {
    mjModel* m = s.model.get();
    for (size_t b = 0; b < s.ids.bodies.size(); ++b) {
      const int id = s.ids.bodies[b];
      if (!mass_scale.empty()) m->body_mass[id] *= mass_scale[b];
      if (!inertia_scale.empty()) {
        for (int i = 0; i < 3; ++i) m->body_inertia[3 * id + i] *= inertia_scale[b];
      }
    }
    // the derived constants (subtree masses, inverse weights)
    MjDataPtr d = MakeData(m);
    mj_setConst(m, d.get());
  }
  s.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return s;
}

}  // namespace

namespace internal {

// everything the replays of one plan share, built once
struct ReplaySetup {
  ReplayOptions options;
  Controller controller = Controller::kTracking;
  Scenario scenario;  // nominal, with the timestep override
  VehicleLayout layout;
  std::unique_ptr<WheelCommandMap> map;
  SimModel nominal;
  ReferenceTrajectory ref;
  // reference wheel commands per step, and their time derivatives
  std::vector<WheelCommands> ref_commands;
  Eigen::MatrixXd steer_ref, steer_dot, steer_ddot, spin_dot;  // wheels x (N + 1)
  Eigen::VectorXd goal;                                        // SI
  ServoLead lead;                                              // from the nominal model
  // feedback gains (tracking); the open-loop comparison needs none
  std::unique_ptr<TrackingController> lqr;
  int steps_per_control = 1;
};

}  // namespace internal

namespace {

using Setup = internal::ReplaySetup;

void MakeSetup(const Scenario& scenario, const Plan& plan, const ReplayOptions& options,
               Setup* setup) {
  Setup& s = *setup;
  s.options = options;
  s.scenario = scenario;
  if (options.timestep) s.scenario.simulation.timestep = *options.timestep;
  s.controller = options.controller.value_or(scenario.simulation.controller);
  const double dt = s.scenario.simulation.timestep;

  s.layout = MakeVehicleLayout(s.scenario);
  s.map = std::make_unique<WheelCommandMap>(s.layout);
  CheckPlan(s.scenario, plan, s.map->model());
  s.nominal = BuildSimModel(s.scenario, s.scenario.start, *s.map);
  {
    const mjModel* m = s.nominal.model.get();
    MjDataPtr d = MakeData(m);
    mj_resetDataKeyframe(m, d.get(), mj_name2id(m, mjOBJ_KEY, s.layout.start_key.c_str()));
    mj_forward(m, d.get());
    s.lead = ComputeServoLead(m, d.get(), s.nominal.ids, *s.map);
  }

  const double mpu = s.layout.meters_per_unit;
  s.ref =
      MakeScenarioReference(*s.map, StateToSi(s.scenario.start, mpu),
                            CoefficientsToSi(plan.coefficients, mpu), s.scenario.simulation, dt);
  if (s.scenario.goal.size() == s.scenario.start.size()) s.goal = StateToSi(s.scenario.goal, mpu);

  // reference wheel commands and their derivatives (central differences)
  const int N = s.ref.num_steps(), W = s.map->num_wheels();
  WheelCommandData data = s.map->CreateData();
  s.ref_commands.resize(N + 1);
  Eigen::MatrixXd spin(W, N + 1);
  s.steer_ref.resize(W, N + 1);
  for (int k = 0; k <= N; ++k) {
    s.map->Compute(s.ref.states.col(k), s.ref.inputs.col(k), &data, &s.ref_commands[k]);
    for (int i = 0; i < W; ++i) {
      s.steer_ref(i, k) = s.ref_commands[k].steer_angle[i];
      spin(i, k) = s.ref_commands[k].spin_rate[i];
    }
  }
  const auto derivative = [N, dt](const Eigen::MatrixXd& f) {
    Eigen::MatrixXd df = Eigen::MatrixXd::Zero(f.rows(), f.cols());
    for (int k = 1; k < N; ++k) df.col(k) = (f.col(k + 1) - f.col(k - 1)) / (2 * dt);
    return df;
  };
  s.steer_dot = derivative(s.steer_ref);
  s.steer_ddot = derivative(s.steer_dot);
  s.spin_dot = derivative(spin);

  if (s.controller == Controller::kTracking) {
    s.steps_per_control = std::max(1, static_cast<int>(std::lround(options.control_period / dt)));
    s.lqr = std::make_unique<TrackingController>(s.map->model(), s.ref, s.steps_per_control,
                                                 options.weights);
  }
}

// the simulated model for a model error
SimModel PerturbedModel(const Setup& s, const ModelError& e) {
  const TractorTrailerModel& model = s.map->model();
  std::vector<int> headings;
  for (int b = 0; b < model.num_bodies(); ++b) headings.push_back(model.heading_index(b));
  return BuildSimModel(SimulatedScenario(s.scenario, e), SimulatedStart(s.scenario, headings, e),
                       *s.map, e.mass_scale, e.inertia_scale);
}

// the actuators as the model error has them: steering calibration and a
// delay line of whole control vectors
class Actuators {
 public:
  Actuators(const mjModel* m, const mjData* d, const ReplayIds& ids, const WheelCommandMap& map,
            const ModelError* e)
      : nu_(m->nu) {
    if (!e) return;
    bias_ = e->steering_bias;
    gain_ = 1 + e->steering_gain_error;
    for (size_t i = 0; i < ids.steer_actuator.size(); ++i) {
      if (ids.steer_actuator[i] >= 0 && map.wheels()[i].body == 0) {
        tractor_steer_.push_back(ids.steer_actuator[i]);
      }
    }
    const int delay = static_cast<int>(std::lround(e->actuator_delay_s / m->opt.timestep));
    slots_ = delay + 1;
    line_.resize(static_cast<size_t>(slots_) * nu_);
    for (int k = 0; k < slots_; ++k) std::copy(d->ctrl, d->ctrl + nu_, line_.begin() + k * nu_);
  }

  // d->ctrl holds this step's commands; replaces them by what reaches the actuators
  void Apply(const mjModel* m, mjData* d, int step) {
    for (int a : tractor_steer_) d->ctrl[a] = Clamp(m, a, gain_ * d->ctrl[a] + bias_);
    if (slots_ <= 1) return;
    std::copy(d->ctrl, d->ctrl + nu_, line_.begin() + (step % slots_) * nu_);
    const auto oldest = line_.begin() + ((step + 1) % slots_) * nu_;
    std::copy(oldest, oldest + nu_, d->ctrl);
  }

 private:
  int nu_;
  double bias_ = 0, gain_ = 1;
  std::vector<int> tractor_steer_;
  int slots_ = 1;
  std::vector<double> line_;  // slots_ x nu_
};

// one replay with the given controller of the simulated model `sim`
ReplayReport Run(const Setup& s, const SimModel& sim, Controller controller,
                 const ModelError* error, ReplayRecording* recording) {
  const ReplayOptions& options = s.options;
  const mjModel* m = sim.model.get();
  MjDataPtr data = MakeData(m);
  mjData* d = data.get();
  const ReplayIds& ids = sim.ids;
  const WheelCommandMap& map = *s.map;
  const TractorTrailerModel& model = map.model();
  const ReferenceTrajectory& ref = s.ref;
  const double dt = m->opt.timestep;
  const int n = model.num_states(), nu = model.num_inputs(), W = map.num_wheels();
  const int num_bodies = model.num_bodies();
  const int N = ref.num_steps();
  const bool tracking = controller == Controller::kTracking;
  const ServoLead& lead = s.lead;

  ReplayReport r;
  r.controller = ControllerName(controller);
  r.timestep_s = dt;
  r.plan_duration_s = ref.duration;
  r.schedule = ref.scheduled ? "time-optimal" : "constant";
  r.model_build_s = sim.build_s;
  if (tracking) r.control_period_s = s.steps_per_control * dt;

  const int key = mj_name2id(m, mjOBJ_KEY, s.layout.start_key.c_str());
  mj_resetDataKeyframe(m, d, key);
  mj_forward(m, d);
  Actuators actuators(m, d, ids, map, error);

  const int steps_before = static_cast<int>(std::lround(options.settle_before_s / dt));
  const int steps_after = static_cast<int>(std::lround(options.settle_after_s / dt));
  const int total = steps_before + N + steps_after;

  // the monitors, in the order of the report's checks
  const SimulationSettings& settings = s.scenario.simulation;
  const ReplayContext context{m, &ids, &map, &ref, &sim.scenario, &sim.layout, dt};
  TrackingMonitor tracking_monitor(
      context,
      {options.max_position_error.value_or(settings.max_position_error),
       options.max_heading_error_deg.value_or(settings.max_heading_error_deg),
       options.max_final_position_error.value_or(settings.max_final_position_error)},
      s.goal);
  StabilityMonitor stability(context, sim.load_warning, options.divergence_distance,
                             &tracking_monitor);
  CollisionMonitor collision(context);
  JointLimitMonitor joint_limits(context, s.steer_ref);
  SlipMonitor slip(context, options.max_slip.value_or(settings.max_slip));
  GroundContactMonitor ground_contact(context);
  ClearanceMonitor clearance(context);
  std::vector<ReplayMonitor*> monitors = {
      &stability, &collision, &joint_limits, &tracking_monitor, &slip, &ground_contact, &clearance};
  std::unique_ptr<FrameRecorder> recorder;
  if (recording && options.record_fps > 0) {
    recorder = std::make_unique<FrameRecorder>(context, options.record_fps, &tracking_monitor,
                                               &slip, recording);
    monitors.push_back(recorder.get());
  } else if (recording) {
    recording->fps = options.record_fps;
    recording->frames.clear();
  }

  // commands
  Eigen::VectorXd phi_c(n);  // commanded steering states (only steering components used)
  phi_c = ref.states.col(0);
  Eigen::VectorXd x_fb(n), x_cmd(n), u(nu), e(n), du(nu);
  WheelCommandData wdata = map.CreateData();
  WheelCommands commands;
  std::vector<int> steer_states = {TractorTrailerModel::kSteering};
  std::vector<int> steer_inputs = {1};
  for (int k = 1; k <= model.num_trailers(); ++k) {
    if (model.trailer_steering_index(k) >= 0) {
      steer_states.push_back(model.trailer_steering_index(k));
      steer_inputs.push_back(model.trailer_steering_input(k));
    }
  }
  // feedback noise (m, rad)
  Random noise(error ? error->noise_seed : 0);
  const double position_noise =
      error ? error->feedback_position_noise * s.layout.meters_per_unit : 0;
  const double heading_noise = error ? error->feedback_heading_noise : 0;

  // the bicycle angle at which the inner front wheel reaches its joint range
  // (tan phi = L tan delta / (L + b tan delta), the inverse of AckermannWheelAngles)
  const double range = ids.steer_range[ids.front_left];
  const double phi_max = std::atan2(s.layout.tractor.wheelbase * std::sin(range),
                                    s.layout.tractor.wheelbase * std::cos(range) +
                                        0.5 * s.layout.tractor.track * std::sin(range));
  std::vector<double> heading(num_bodies);
  ReplayStep now;
  now.d = d;
  now.heading = &heading;
  now.commands = &commands;

  // optional profile: clock readings between the loop's phases
  using Clock = std::chrono::steady_clock;
  const bool profile = options.profile;
  ReplayProfile prof;
  Clock::time_point t0, t1, t2, t3, t4;
  const auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };

  const auto wall_start = Clock::now();
  int step = 0;
  for (; step < total; ++step) {
    const int i_plan = step - steps_before;  // reference step of this time
    const int k = std::clamp(i_plan, 0, N);
    const double t = i_plan * dt;
    if (profile) t0 = Clock::now();
    mj_step1(m, d);
    if (profile) t1 = Clock::now();
    for (int b = 0; b < num_bodies; ++b) {
      const mjtNum* R = d->xmat + 9 * ids.bodies[b];
      heading[b] = std::atan2(R[3], R[0]);
    }

    // ---- commands for this step
    const bool moving = i_plan >= 0 && i_plan < N;
    x_cmd = ref.states.col(k);
    u.setZero();
    if (moving) {
      u = ref.inputs.col(k);
      if (tracking) {
        x_fb = x_cmd;
        x_fb[0] = d->site_xpos[3 * ids.axle_sites[0]];
        x_fb[1] = d->site_xpos[3 * ids.axle_sites[0] + 1];
        for (int b = 0; b < num_bodies; ++b) x_fb[model.heading_index(b)] = heading[b];
        if (position_noise > 0) {
          x_fb[0] += noise.Normal(0, position_noise);
          x_fb[1] += noise.Normal(0, position_noise);
        }
        if (heading_noise > 0) {
          for (int b = 0; b < num_bodies; ++b) {
            x_fb[model.heading_index(b)] += noise.Normal(0, heading_noise);
          }
        }
        for (int si : steer_states) x_fb[si] = phi_c[si];
        s.lqr->Feedback(k, x_fb, &e, &du);
        if (options.feedback_filter) options.feedback_filter(k, x_fb, *s.lqr, &du);
        u += du;
      }
    }
    if (tracking) {
      for (int si : steer_states) x_cmd[si] = phi_c[si];
    }
    map.Compute(x_cmd, u, &wdata, &commands);
    if (options.command_filter) options.command_filter(t, &commands);
    for (int i = 0; i < W; ++i) {
      if (ids.steer_actuator[i] >= 0) {
        double ctrl = commands.steer_angle[i];
        if (moving)
          ctrl += lead.steer_rate[i] * s.steer_dot(i, k) + lead.steer_accel[i] * s.steer_ddot(i, k);
        d->ctrl[ids.steer_actuator[i]] = Clamp(m, ids.steer_actuator[i], ctrl);
      }
      if (ids.drive_actuator[i] >= 0) {
        double ctrl = commands.spin_rate[i];
        if (moving) ctrl += lead.drive_rate[i] * s.spin_dot(i, k);
        d->ctrl[ids.drive_actuator[i]] = Clamp(m, ids.drive_actuator[i], ctrl);
      }
    }
    actuators.Apply(m, d, step);
    // the steering states integrate the steering-rate inputs
    if (moving) {
      for (size_t j = 0; j < steer_states.size(); ++j) {
        phi_c[steer_states[j]] = tracking ? phi_c[steer_states[j]] + dt * u[steer_inputs[j]]
                                          : ref.states(steer_states[j], k + 1);
      }
      // no wind-up beyond what the front steering joints can do
      if (tracking) {
        phi_c[TractorTrailerModel::kSteering] =
            std::clamp(phi_c[TractorTrailerModel::kSteering], -phi_max, phi_max);
      }
    }

    // ---- measure the state at time t
    if (profile) t2 = Clock::now();
    now.step = step;
    now.k = k;
    now.t = t;
    for (ReplayMonitor* monitor : monitors) monitor->Measure(now);
    if (profile) {
      t3 = Clock::now();
      prof.contacts += d->ncon;
    }

    mj_step2(m, d);
    if (profile) {
      t4 = Clock::now();
      prof.step1_s += seconds(t0, t1);
      prof.commands_s += seconds(t1, t2);
      prof.monitors_s += seconds(t2, t3);
      prof.step2_s += seconds(t3, t4);
      prof.solver_iterations += d->solver_iter;
    }
    // instabilities stop the replay
    const bool unstable = stability.Unstable(d, t);
    if (profile) prof.monitors_s += seconds(t4, Clock::now());
    if (unstable) {
      ++step;
      break;
    }
  }
  r.wall_time_s = seconds(wall_start, Clock::now());
  if (profile) {
    prof.steps = step;
    prof.loop_s = r.wall_time_s;
    prof.mujoco_collision_s = d->timer[mjTIMER_POS_COLLISION].duration;
    prof.mujoco_constraint_s = d->timer[mjTIMER_CONSTRAINT].duration;
    r.profile = prof;
  }
  r.completed = step == total && stability.instabilities() == 0;
  r.duration_s = step * dt;
  r.realtime_factor = r.wall_time_s > 0 ? r.duration_s / r.wall_time_s : 0;

  // ---- the final pose, and each monitor's part of the report
  mj_forward(m, d);
  ReplayStep end;
  end.d = d;
  end.step = step;
  end.k = std::clamp(step - steps_before, 0, N);
  end.t = (step - steps_before) * dt;
  end.heading = &heading;
  for (ReplayMonitor* monitor : monitors) monitor->Report(end, &r);
  r.feasible = true;
  for (const ReplayCheck& c : r.checks) r.feasible = r.feasible && c.passed;
  return r;
}

// the planned traces and goal for the renderer
void FillRecording(const Setup& setup, const ReplayReport& report, ReplayRecording* recording) {
  const TractorTrailerModel& model = setup.map->model();
  const ReferenceTrajectory& ref = setup.ref;
  const int stride = std::max(1, ref.num_steps() / 1000);
  recording->planned_axle_traces.assign(model.num_bodies(), {});
  recording->goal_axles.clear();
  for (int b = 0; b < model.num_bodies(); ++b) {
    Eigen::Vector2d p;
    double heading = 0;
    for (int k = 0; k <= ref.num_steps(); k += stride) {
      model.BodyPose(ref.states.col(k), b, &p, &heading);
      recording->planned_axle_traces[b].push_back(p);
    }
    if (ref.num_steps() % stride != 0) {
      model.BodyPose(ref.states.col(ref.num_steps()), b, &p, &heading);
      recording->planned_axle_traces[b].push_back(p);
    }
    if (setup.goal.size() == model.num_states()) {
      model.BodyPose(setup.goal, b, &p, &heading);
      recording->goal_axles.emplace_back(p.x(), p.y(), heading);
    }
  }
  recording->verdict = report.Verdict();
}

}  // namespace

bool ReplayOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!Positive(timestep)) return fail("timestep: expected > 0");
  if (!(control_period > 0) || !std::isfinite(control_period)) {
    return fail("control_period: expected > 0");
  }
  std::string weights_error;
  if (!weights.IsValid(&weights_error)) return fail("weights." + weights_error);
  if (!(settle_before_s >= 0) || !std::isfinite(settle_before_s)) {
    return fail("settle_before_s: expected >= 0");
  }
  if (!(settle_after_s >= 0) || !std::isfinite(settle_after_s)) {
    return fail("settle_after_s: expected >= 0");
  }
  if (!Positive(max_position_error)) return fail("max_position_error: expected > 0");
  if (!Positive(max_heading_error_deg)) return fail("max_heading_error_deg: expected > 0");
  if (!Positive(max_slip)) return fail("max_slip: expected > 0");
  if (!Positive(max_final_position_error)) return fail("max_final_position_error: expected > 0");
  if (!(divergence_distance > 0)) return fail("divergence_distance: expected > 0");
  if (!(record_fps > 0) || !std::isfinite(record_fps)) return fail("record_fps: expected > 0");
  if (error) error->clear();
  return true;
}

std::vector<const ReplayCheck*> ReplayReport::FailedChecks() const {
  std::vector<const ReplayCheck*> failed;
  for (const ReplayCheck& c : checks) {
    if (!c.passed) failed.push_back(&c);
  }
  return failed;
}

std::string ReplayReport::Verdict() const {
  if (feasible) return "feasible";
  std::string text = "infeasible:";
  for (const ReplayCheck* c : FailedChecks()) text += " " + c->name;
  return text;
}

Replayer::Replayer(const Scenario& scenario, const Plan& plan, const ReplayOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("ReplayOptions: " + error);
  setup_ = std::make_unique<internal::ReplaySetup>();
  MakeSetup(scenario, plan, options, setup_.get());
}

Replayer::~Replayer() = default;

Controller Replayer::controller() const { return setup_->controller; }

ReplayReport Replayer::Run(const ModelError* error, ReplayRecording* recording) const {
  const Setup& s = *setup_;
  std::unique_ptr<SimModel> perturbed;
  if (error) {
    std::string problem;
    if (!error->IsValid(s.map->model().num_bodies(), &problem)) {
      throw std::invalid_argument("ModelError: " + problem);
    }
    perturbed = std::make_unique<SimModel>(PerturbedModel(s, *error));
  }
  const SimModel& sim = perturbed ? *perturbed : s.nominal;
  ReplayReport report = pathwarp::Run(s, sim, s.controller, error, recording);
  if (s.controller == Controller::kTracking && s.options.compare_open_loop) {
    const ReplayReport open = pathwarp::Run(s, sim, Controller::kOpenLoop, error, nullptr);
    report.open_loop = OpenLoopFigures{open.feasible, open.tracking, open.slip};
  }
  if (recording) FillRecording(s, report, recording);
  return report;
}

ReplayReport Replay(const Scenario& scenario, const Plan& plan, const ReplayOptions& options,
                    ReplayRecording* recording) {
  return Replayer(scenario, plan, options).Run(nullptr, recording);
}

}  // namespace pathwarp
