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
#include "pathwarp/sim/reference_trajectory.h"
#include "pathwarp/sim/replay_ids.h"
#include "pathwarp/sim/replay_monitor.h"
#include "pathwarp/sim/slip_monitor.h"
#include "pathwarp/sim/stability_monitor.h"
#include "pathwarp/sim/tracking_monitor.h"
#include "replay_commands.h"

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

// The replay's monitors, in the order of the report's checks.
class Monitors {
 public:
  Monitors(const Setup& s, const SimModel& sim, const ReplayContext& context,
           ReplayRecording* recording)
      : tracking_(context, TrackingLimits(s), s.goal),
        stability_(context, sim.load_warning, s.options.divergence_distance, &tracking_),
        collision_(context),
        joint_limits_(context, s.steer_ref),
        slip_(context, s.options.max_slip.value_or(s.scenario.simulation.max_slip)),
        ground_contact_(context),
        clearance_(context) {
    all_ = {&stability_, &collision_,      &joint_limits_, &tracking_,
            &slip_,      &ground_contact_, &clearance_};
    if (recording && s.options.record_fps > 0) {
      recorder_ = std::make_unique<FrameRecorder>(context, s.options.record_fps, &tracking_, &slip_,
                                                  recording);
      all_.push_back(recorder_.get());
    } else if (recording) {
      recording->fps = s.options.record_fps;
      recording->frames.clear();
    }
  }

  Monitors(const Monitors&) = delete;  // the monitors hold pointers to each other
  Monitors& operator=(const Monitors&) = delete;

  void Measure(const ReplayStep& now) {
    for (ReplayMonitor* monitor : all_) monitor->Measure(now);
  }
  void Report(const ReplayStep& end, ReplayReport* r) {
    for (ReplayMonitor* monitor : all_) monitor->Report(end, r);
  }
  // an instability (MuJoCo warning, divergence) stops the replay
  bool Unstable(const mjData* d, double t) { return stability_.Unstable(d, t); }
  int instabilities() const { return stability_.instabilities(); }

 private:
  static TrackingThresholds TrackingLimits(const Setup& s) {
    const ReplayOptions& o = s.options;
    const SimulationSettings& settings = s.scenario.simulation;
    return {o.max_position_error.value_or(settings.max_position_error),
            o.max_heading_error_deg.value_or(settings.max_heading_error_deg),
            o.max_final_position_error.value_or(settings.max_final_position_error)};
  }

  TrackingMonitor tracking_;
  StabilityMonitor stability_;
  CollisionMonitor collision_;
  JointLimitMonitor joint_limits_;
  SlipMonitor slip_;
  GroundContactMonitor ground_contact_;
  ClearanceMonitor clearance_;
  std::unique_ptr<FrameRecorder> recorder_;
  std::vector<ReplayMonitor*> all_;
};

// Optional clock readings between the loop's stages (ReplayOptions::profile).
class StageClock {
 public:
  enum Stage { kBegin, kStep1, kCommands, kMonitors, kStep2 };
  explicit StageClock(bool on) : on_(on) {}
  void Mark(Stage stage) {
    if (on_) t_[stage] = Clock::now();
  }
  // the contacts of this step, as the monitors saw them (before mj_step2)
  void CountContacts(const mjData* d) {
    if (on_) profile_.contacts += d->ncon;
  }
  // after the step's stability check
  void EndStep(const mjData* d) {
    if (!on_) return;
    const Clock::time_point end = Clock::now();
    profile_.step1_s += Seconds(t_[kBegin], t_[kStep1]);
    profile_.commands_s += Seconds(t_[kStep1], t_[kCommands]);
    profile_.monitors_s += Seconds(t_[kCommands], t_[kMonitors]) + Seconds(t_[kStep2], end);
    profile_.step2_s += Seconds(t_[kMonitors], t_[kStep2]);
    profile_.solver_iterations += d->solver_iter;
  }
  // the profile into the report, when on
  void Finish(int steps, const mjData* d, ReplayReport* r) {
    if (!on_) return;
    profile_.steps = steps;
    profile_.loop_s = r->wall_time_s;
    profile_.mujoco_collision_s = d->timer[mjTIMER_POS_COLLISION].duration;
    profile_.mujoco_constraint_s = d->timer[mjTIMER_CONSTRAINT].duration;
    r->profile = profile_;
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double Seconds(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  }
  bool on_;
  Clock::time_point t_[5];
  ReplayProfile profile_;
};

// the measured heading of every body (rad), tractor first
void MeasureHeadings(const mjData* d, const ReplayIds& ids, std::vector<double>* heading) {
  for (size_t b = 0; b < heading->size(); ++b) {
    const mjtNum* R = d->xmat + 9 * ids.bodies[b];
    (*heading)[b] = std::atan2(R[3], R[0]);
  }
}

// what the command stage reads from the setup
CommandReference MakeCommandReference(const Setup& s, Controller controller) {
  CommandReference c;
  c.map = s.map.get();
  c.ref = &s.ref;
  c.lqr = controller == Controller::kTracking ? s.lqr.get() : nullptr;
  c.steer_dot = &s.steer_dot;
  c.steer_ddot = &s.steer_ddot;
  c.spin_dot = &s.spin_dot;
  c.lead = &s.lead;
  c.options = &s.options;
  c.meters_per_unit = s.layout.meters_per_unit;
  c.tractor_wheelbase = s.layout.tractor.wheelbase;
  c.tractor_track = s.layout.tractor.track;
  return c;
}

// the report's figures of the run itself
void DescribeRun(const Setup& s, const SimModel& sim, Controller controller, ReplayReport* r) {
  const double dt = sim.model->opt.timestep;
  r->controller = ControllerName(controller);
  r->timestep_s = dt;
  r->plan_duration_s = s.ref.duration;
  r->schedule = s.ref.scheduled ? "time-optimal" : "constant";
  r->model_build_s = sim.build_s;
  if (controller == Controller::kTracking) r->control_period_s = s.steps_per_control * dt;
}

// one replay with the given controller of the simulated model `sim`
ReplayReport Run(const Setup& s, const SimModel& sim, Controller controller,
                 const ModelError* error, ReplayRecording* recording) {
  const mjModel* m = sim.model.get();
  MjDataPtr data = MakeData(m);
  mjData* d = data.get();
  const double dt = m->opt.timestep;
  const int N = s.ref.num_steps();
  ReplayReport r;
  DescribeRun(s, sim, controller, &r);

  // the start pose, the stages and the length of the run
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, s.layout.start_key.c_str()));
  mj_forward(m, d);
  CommandStage commands(MakeCommandReference(s, controller), m, d, sim.ids, error);
  const ReplayContext context{m, &sim.ids, s.map.get(), &s.ref, &sim.scenario, &sim.layout, dt};
  Monitors monitors(s, sim, context, recording);
  StageClock clock(s.options.profile);
  const int steps_before = static_cast<int>(std::lround(s.options.settle_before_s / dt));
  const int steps_after = static_cast<int>(std::lround(s.options.settle_after_s / dt));
  const int total = steps_before + N + steps_after;
  std::vector<double> heading(s.map->model().num_bodies());
  ReplayStep now;
  now.d = d;
  now.heading = &heading;
  now.commands = &commands.commands();

  const auto wall_start = std::chrono::steady_clock::now();
  int step = 0;
  for (; step < total; ++step) {
    const int i_plan = step - steps_before;  // reference step of this time
    now.step = step;
    now.k = std::clamp(i_plan, 0, N);
    now.t = i_plan * dt;
    clock.Mark(StageClock::kBegin);
    mj_step1(m, d);  // positions, contacts, constraint velocities
    clock.Mark(StageClock::kStep1);
    MeasureHeadings(d, sim.ids, &heading);
    commands.Apply(step, i_plan, now.k, now.t, heading, d);  // into d->ctrl
    clock.Mark(StageClock::kCommands);
    monitors.Measure(now);  // the state at time t
    clock.Mark(StageClock::kMonitors);
    clock.CountContacts(d);
    mj_step2(m, d);  // actuation, constraint forces, integration
    clock.Mark(StageClock::kStep2);
    const bool unstable = monitors.Unstable(d, now.t);
    clock.EndStep(d);
    if (unstable) {
      ++step;
      break;
    }
  }
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  clock.Finish(step, d, &r);
  r.completed = step == total && monitors.instabilities() == 0;
  r.duration_s = step * dt;
  r.realtime_factor = r.wall_time_s > 0 ? r.duration_s / r.wall_time_s : 0;

  // the final pose, and each monitor's part of the report
  mj_forward(m, d);
  ReplayStep end;
  end.d = d;
  end.step = step;
  end.k = std::clamp(step - steps_before, 0, N);
  end.t = (step - steps_before) * dt;
  end.heading = &heading;
  monitors.Report(end, &r);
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
