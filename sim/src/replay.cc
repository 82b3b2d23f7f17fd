#include "pathwarp/sim/replay.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/sim/contact_slip.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/reference_trajectory.h"

namespace pathwarp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180 / kPi;

double Wrap(double a) { return std::remainder(a, 2 * kPi); }

bool Positive(const std::optional<double>& v) { return !v || (*v > 0 && std::isfinite(*v)); }

// MuJoCo ids of everything the replay reads or drives
struct ModelIds {
  std::vector<int> bodies;      // tractor, trailers
  std::vector<int> axle_sites;  // same order
  std::vector<int> hitch_qpos;  // per trailer
  std::vector<double> hitch_range;
  // per wheel (WheelCommandMap order)
  std::vector<int> wheel_body, wheel_geom, steer_qpos, steer_dof, steer_joint, steer_actuator,
      drive_actuator;
  std::vector<double> steer_range;
  int front_left = -1, front_right = -1;  // wheel indices of the front wheels
  int ground = -1;
  // per geom: -1 other, -2 obstacle, -3 ground, >= 0: wheel index; -4 other vehicle geom
  std::vector<int> geom_role;
  std::vector<char> steer_joint_flag, hitch_joint_flag;  // per joint
};

constexpr int kOther = -1, kObstacle = -2, kGround = -3, kVehicle = -4;

ModelIds FindIds(const mjModel* m, const VehicleLayout& layout, const WheelCommandMap& map) {
  ModelIds ids;
  std::vector<const BodyLayout*> bodies = {&layout.tractor};
  for (const BodyLayout& b : layout.trailers) bodies.push_back(&b);
  for (const BodyLayout* b : bodies) {
    ids.bodies.push_back(RequireId(m, mjOBJ_BODY, b->body));
    ids.axle_sites.push_back(RequireId(m, mjOBJ_SITE, b->axle_site));
    if (!b->hitch_joint.empty()) {
      const int j = RequireId(m, mjOBJ_JOINT, b->hitch_joint);
      ids.hitch_qpos.push_back(m->jnt_qposadr[j]);
      ids.hitch_range.push_back(b->hitch_range);
    }
  }
  ids.steer_joint_flag.assign(m->njnt, 0);
  ids.hitch_joint_flag.assign(m->njnt, 0);
  for (const BodyLayout& b : layout.trailers) {
    ids.hitch_joint_flag[RequireId(m, mjOBJ_JOINT, b.hitch_joint)] = 1;
  }
  ids.ground = RequireId(m, mjOBJ_GEOM, layout.ground_geom);
  ids.geom_role.assign(m->ngeom, kOther);
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != 0) ids.geom_role[g] = kVehicle;
  }
  ids.geom_role[ids.ground] = kGround;
  for (const auto& parts : layout.obstacle_geoms) {
    for (const std::string& name : parts) ids.geom_role[RequireId(m, mjOBJ_GEOM, name)] = kObstacle;
  }
  for (int i = 0; i < map.num_wheels(); ++i) {
    const WheelCommandMap::Wheel& w = map.wheels()[i];
    ids.wheel_body.push_back(RequireId(m, mjOBJ_BODY, w.layout->body));
    const int geom = RequireId(m, mjOBJ_GEOM, w.layout->body);
    ids.wheel_geom.push_back(geom);
    ids.geom_role[geom] = i;
    if (w.layout->steer_joint.empty()) {
      ids.steer_qpos.push_back(-1);
      ids.steer_dof.push_back(-1);
      ids.steer_joint.push_back(-1);
      ids.steer_actuator.push_back(-1);
      ids.steer_range.push_back(0);
    } else {
      const int j = RequireId(m, mjOBJ_JOINT, w.layout->steer_joint);
      ids.steer_joint_flag[j] = 1;
      ids.steer_joint.push_back(j);
      ids.steer_qpos.push_back(m->jnt_qposadr[j]);
      ids.steer_dof.push_back(m->jnt_dofadr[j]);
      ids.steer_actuator.push_back(RequireId(m, mjOBJ_ACTUATOR, w.layout->steer_actuator));
      ids.steer_range.push_back(m->jnt_range[2 * j + 1]);
    }
    ids.drive_actuator.push_back(w.layout->drive_actuator.empty()
                                     ? -1
                                     : RequireId(m, mjOBJ_ACTUATOR, w.layout->drive_actuator));
    if (w.body == 0 && !w.layout->steer_joint.empty()) {
      (w.layout->left ? ids.front_left : ids.front_right) = i;
    }
  }
  if (ids.front_left < 0 || ids.front_right < 0) {
    throw std::invalid_argument("replay: the model has no steered front wheels");
  }
  return ids;
}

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
      const double diff = model.IsPeriodic(i) ? Wrap(x0[i] - s.start[i]) : x0[i] - s.start[i];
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

ServoLead ComputeServoLead(const mjModel* m, const mjData* d, const ModelIds& ids,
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

// everything one run needs, built once and shared by the tracking and
// open-loop runs
struct Setup {
  Scenario scenario;  // with the timestep override
  VehicleLayout layout;
  std::unique_ptr<WheelCommandMap> map;
  MjModelPtr model;
  std::string load_warning;
  ReferenceTrajectory ref;
  // reference wheel commands per step, and their time derivatives
  std::vector<WheelCommands> ref_commands;
  Eigen::MatrixXd steer_ref, steer_dot, steer_ddot, spin_dot;  // wheels x (N + 1)
  ModelIds ids;
  double model_build_s = 0;
  Eigen::VectorXd goal;  // SI
};

Setup MakeSetup(const Scenario& scenario, const Plan& plan, const ReplayOptions& options) {
  Setup s;
  s.scenario = scenario;
  if (options.timestep) s.scenario.simulation.timestep = *options.timestep;
  const double dt = s.scenario.simulation.timestep;

  const auto start = std::chrono::steady_clock::now();
  s.layout = MakeVehicleLayout(s.scenario);
  s.map = std::make_unique<WheelCommandMap>(s.layout);
  CheckPlan(s.scenario, plan, s.map->model());
  s.model = LoadModelFromString(BuildMjcf(s.scenario), {}, &s.load_warning);
  s.model_build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.ids = FindIds(s.model.get(), s.layout, *s.map);

  const double mpu = s.layout.meters_per_unit;
  s.ref = MakeReferenceTrajectory(*s.map, StateToSi(s.scenario.start, mpu),
                                  CoefficientsToSi(plan.coefficients, mpu),
                                  s.scenario.simulation.max_speed, dt);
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
  return s;
}

// per-pair collision bookkeeping
struct PairState {
  int index = 0;  // into CollisionFigures::pairs
  bool in_contact = false;
  bool seen_this_step = false;
};

// one replay with the given controller
ReplayReport Run(const Setup& s, const ReplayOptions& options, const std::string& controller,
                 ReplayRecording* recording) {
  const mjModel* m = s.model.get();
  MjDataPtr data = MakeData(m);
  mjData* d = data.get();
  const ModelIds& ids = s.ids;
  const WheelCommandMap& map = *s.map;
  const TractorTrailerModel& model = map.model();
  const ReferenceTrajectory& ref = s.ref;
  const double dt = m->opt.timestep;
  const int n = model.num_states(), nu = model.num_inputs(), W = map.num_wheels();
  const int num_bodies = model.num_bodies();
  const int N = ref.num_steps();
  const bool tracking = controller == "tracking";

  ReplayReport r;
  r.controller = controller;
  r.timestep_s = dt;
  r.plan_duration_s = ref.duration;
  r.model_build_s = s.model_build_s;
  if (!s.load_warning.empty()) r.warnings = "MuJoCo compiler: " + s.load_warning;

  std::unique_ptr<TrackingController> lqr;
  int steps_per_control = 1;
  if (tracking) {
    steps_per_control = std::max(1, static_cast<int>(std::lround(options.control_period / dt)));
    lqr = std::make_unique<TrackingController>(model, ref, steps_per_control, options.weights);
    r.control_period_s = steps_per_control * dt;
  }

  const int key = mj_name2id(m, mjOBJ_KEY, s.layout.start_key.c_str());
  mj_resetDataKeyframe(m, d, key);
  mj_forward(m, d);
  const ServoLead lead = ComputeServoLead(m, d, ids, map);

  const int steps_before = static_cast<int>(std::lround(options.settle_before_s / dt));
  const int steps_after = static_cast<int>(std::lround(options.settle_after_s / dt));
  const int total = steps_before + N + steps_after;

  // figures
  TrackingFigures& tf = r.tracking;
  tf.max_axle_position_error_m.assign(num_bodies, 0);
  SlipFigures& sf = r.slip;
  for (int i = 0; i < W; ++i) sf.wheels.push_back(map.wheels()[i].layout->body);
  sf.max_slip_mps.assign(W, 0);
  sf.off_ground_s.assign(W, 0);
  CollisionFigures& cf = r.collisions;
  LimitFigures& lf = r.limits;
  lf.steer_range_deg = ids.steer_range[ids.front_left] * kDeg;
  if (!ids.hitch_range.empty() && ids.hitch_range[0] > 0)
    lf.hitch_range_deg = ids.hitch_range[0] * kDeg;
  std::map<std::pair<int, int>, PairState> pairs;
  std::vector<char> ground_geom_seen(m->ngeom, 0);
  std::vector<char> wheel_on_ground(W, 0);
  std::vector<double> max_commanded(W, 0);
  double sum_sq_error = 0;
  int error_samples = 0;
  int instabilities = 0;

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

  // the bicycle angle at which the inner front wheel reaches its joint range
  // (tan phi = L tan delta / (L + b tan delta), the inverse of AckermannWheelAngles)
  const double range = ids.steer_range[ids.front_left];
  const double phi_max = std::atan2(s.layout.tractor.wheelbase * std::sin(range),
                                    s.layout.tractor.wheelbase * std::cos(range) +
                                        0.5 * s.layout.tractor.track * std::sin(range));
  std::vector<double> heading(num_bodies);
  double next_frame = 0;
  const bool record = recording != nullptr && options.record_fps > 0;
  if (recording) {
    recording->fps = options.record_fps;
    recording->frames.clear();
  }

  const auto wall_start = std::chrono::steady_clock::now();
  int step = 0;
  for (; step < total; ++step) {
    const int i_plan = step - steps_before;  // reference step of this time
    const int k = std::clamp(i_plan, 0, N);
    const double t = i_plan * dt;
    mj_step1(m, d);

    // ---- measure the state at time t
    Eigen::Vector2d p_ref, p_meas;
    double heading_ref = 0;
    double max_axle = 0;
    for (int b = 0; b < num_bodies; ++b) {
      const mjtNum* R = d->xmat + 9 * ids.bodies[b];
      heading[b] = std::atan2(R[3], R[0]);
      model.BodyPose(ref.states.col(k), b, &p_ref, &heading_ref);
      p_meas = Eigen::Vector2d(d->site_xpos[3 * ids.axle_sites[b]],
                               d->site_xpos[3 * ids.axle_sites[b] + 1]);
      const double err = (p_meas - p_ref).norm();
      tf.max_axle_position_error_m[b] = std::max(tf.max_axle_position_error_m[b], err);
      max_axle = std::max(max_axle, err);
      const double heading_err = std::abs(Wrap(heading[b] - heading_ref)) * kDeg;
      if (b == 0) {
        tf.max_position_error_m = std::max(tf.max_position_error_m, err);
        sum_sq_error += err * err;
        ++error_samples;
        tf.max_heading_error_deg = std::max(tf.max_heading_error_deg, heading_err);
        if (record && step * dt >= next_frame - 1e-9) {
          RecordedFrame frame;
          frame.time_s = step * dt;
          frame.qpos.assign(d->qpos, d->qpos + m->nq);
          frame.position_error_m = err;
          for (int a : ids.axle_sites) {
            frame.axles.emplace_back(d->site_xpos[3 * a], d->site_xpos[3 * a + 1]);
          }
          recording->frames.push_back(std::move(frame));
          next_frame += 1.0 / options.record_fps;
        }
      } else {
        tf.max_trailer_heading_error_deg = std::max(tf.max_trailer_heading_error_deg, heading_err);
        // hitch joint: theta_k - theta_{k-1}
        const double hitch = d->qpos[ids.hitch_qpos[b - 1]];
        const double hitch_ref =
            ref.states(model.heading_index(b), k) - ref.states(model.heading_index(b - 1), k);
        tf.max_hitch_error_deg =
            std::max(tf.max_hitch_error_deg, std::abs(Wrap(hitch - hitch_ref)) * kDeg);
        lf.max_jackknife_deg = std::max(lf.max_jackknife_deg, std::abs(hitch) * kDeg);
      }
    }

    // steering joints
    for (int i = 0; i < W; ++i) {
      if (ids.steer_qpos[i] < 0) continue;
      lf.max_wheel_steer_deg =
          std::max(lf.max_wheel_steer_deg, std::abs(d->qpos[ids.steer_qpos[i]]) * kDeg);
    }
    const double phi_meas = map.BicycleAngle(d->qpos[ids.steer_qpos[ids.front_left]],
                                             d->qpos[ids.steer_qpos[ids.front_right]]);
    lf.max_steering_deg = std::max(lf.max_steering_deg, std::abs(phi_meas) * kDeg);
    bool steer_limit = false, hitch_limit = false;
    for (int c = 0; c < d->nefc; ++c) {
      if (d->efc_type[c] != mjCNSTR_LIMIT_JOINT) continue;
      if (ids.steer_joint_flag[d->efc_id[c]]) steer_limit = true;
      if (ids.hitch_joint_flag[d->efc_id[c]]) hitch_limit = true;
    }
    if (steer_limit) lf.steer_limit_active_s += dt;
    if (hitch_limit) lf.hitch_limit_active_s += dt;

    // contacts: slip at wheels on the ground, collisions with obstacles
    std::fill(wheel_on_ground.begin(), wheel_on_ground.end(), 0);
    for (auto& [key_pair, state] : pairs) state.seen_this_step = false;
    bool ground_contact = false;
    bool obstacle_contact = false;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const int role1 = ids.geom_role[con.geom1], role2 = ids.geom_role[con.geom2];
      const bool ground = role1 == kGround || role2 == kGround;
      const bool obstacle = role1 == kObstacle || role2 == kObstacle;
      const int other = role1 == kGround || role1 == kObstacle ? con.geom2 : con.geom1;
      const int other_role = ids.geom_role[other];
      if (ground && other_role >= 0) {
        const int wheel = other_role;
        wheel_on_ground[wheel] = 1;
        const int body = ids.wheel_body[wheel];
        const ContactSlip slip = SlipFromConstraintVelocity(m, d, c, body);
        const ContactSlip check = SlipFromBodyVelocity(m, d, c, body);
        sf.max_cross_check_difference_mps =
            std::max({sf.max_cross_check_difference_mps, std::abs(slip.lateral - check.lateral),
                      std::abs(slip.longitudinal - check.longitudinal)});
        sf.max_lateral_mps = std::max(sf.max_lateral_mps, std::abs(slip.lateral));
        sf.max_longitudinal_mps = std::max(sf.max_longitudinal_mps, std::abs(slip.longitudinal));
        sf.max_slip_mps[wheel] =
            std::max({sf.max_slip_mps[wheel], std::abs(slip.lateral), std::abs(slip.longitudinal)});
        if (record && !recording->frames.empty()) {
          RecordedFrame& f = recording->frames.back();
          f.slip_mps = std::max({f.slip_mps, std::abs(slip.lateral), std::abs(slip.longitudinal)});
        }
      } else if (ground && (other_role >= 0 || other_role == kVehicle)) {
        ground_contact = true;
        if (!ground_geom_seen[other]) {
          ground_geom_seen[other] = 1;
          cf.ground_contact_geoms.push_back(mj_id2name(m, mjOBJ_GEOM, other));
        }
      } else if (obstacle && (other_role >= 0 || other_role == kVehicle)) {
        obstacle_contact = true;
        const int obstacle_geom = other == con.geom1 ? con.geom2 : con.geom1;
        const double depth = std::max(0.0, -con.dist);
        auto [it, inserted] = pairs.try_emplace({other, obstacle_geom});
        if (inserted) {
          it->second.index = static_cast<int>(cf.pairs.size());
          CollisionPair pair;
          pair.vehicle_geom = mj_id2name(m, mjOBJ_GEOM, other);
          pair.obstacle_geom = mj_id2name(m, mjOBJ_GEOM, obstacle_geom);
          pair.first_time_s = t;
          cf.pairs.push_back(pair);
        }
        if (!it->second.in_contact && !it->second.seen_this_step) ++cf.count;
        it->second.seen_this_step = true;
        CollisionPair& pair = cf.pairs[it->second.index];
        pair.max_penetration_m = std::max(pair.max_penetration_m, depth);
        cf.max_penetration_m = std::max(cf.max_penetration_m, depth);
        if (!cf.first_time_s) cf.first_time_s = t;
      }
    }
    for (auto& [key_pair, state] : pairs) state.in_contact = state.seen_this_step;
    if (obstacle_contact) ++cf.steps_in_contact;
    if (ground_contact) ++cf.ground_contact_steps;
    for (int i = 0; i < W; ++i) {
      if (!wheel_on_ground[i]) sf.off_ground_s[i] += dt;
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
        for (int si : steer_states) x_fb[si] = phi_c[si];
        lqr->Feedback(k, x_fb, &e, &du);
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
        max_commanded[i] = std::max(max_commanded[i], std::abs(commands.steer_angle[i]));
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

    mj_step2(m, d);

    // ---- instabilities stop the replay
    bool warned = false;
    for (int i = 0; i < mjNWARNING; ++i) warned = warned || d->warning[i].number > 0;
    const std::string warnings = warned ? DescribeWarnings(d) : std::string();
    bool finite = true;
    for (int i = 0; i < m->nq && finite; ++i) finite = std::isfinite(d->qpos[i]);
    for (int i = 0; i < m->nv && finite; ++i) finite = std::isfinite(d->qvel[i]);
    if (!warnings.empty() || !finite || max_axle > options.divergence_distance) {
      ++instabilities;
      std::string what =
          !warnings.empty() ? warnings
          : !finite         ? std::string("non-finite state")
                    : "diverged: an axle is " + std::to_string(max_axle) + " m from the plan";
      r.warnings += (r.warnings.empty() ? "" : "; ") + what + " at t = " + std::to_string(t) + " s";
      ++step;
      break;
    }
  }
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  r.completed = step == total && instabilities == 0;
  r.duration_s = step * dt;
  r.realtime_factor = r.wall_time_s > 0 ? r.duration_s / r.wall_time_s : 0;
  if (!s.load_warning.empty()) ++instabilities;

  // ---- final pose
  mj_forward(m, d);
  const int k_end = std::clamp(step - steps_before, 0, N);
  tf.rms_position_error_m = error_samples ? std::sqrt(sum_sq_error / error_samples) : 0;
  for (int b = 0; b < num_bodies; ++b) {
    Eigen::Vector2d p_ref;
    double heading_ref = 0;
    model.BodyPose(ref.states.col(k_end), b, &p_ref, &heading_ref);
    const Eigen::Vector2d p(d->site_xpos[3 * ids.axle_sites[b]],
                            d->site_xpos[3 * ids.axle_sites[b] + 1]);
    const mjtNum* R = d->xmat + 9 * ids.bodies[b];
    const double heading = std::atan2(R[3], R[0]);
    tf.final_axle_position_error_m.push_back((p - p_ref).norm());
    tf.final_body_heading_error_deg.push_back(std::abs(Wrap(heading - heading_ref)) * kDeg);
    if (b == 0) {
      tf.final_position_error_m = tf.final_axle_position_error_m[0];
      tf.final_heading_error_deg = tf.final_body_heading_error_deg[0];
      if (s.goal.size() == n) {
        tf.goal_position_error_m = (p - s.goal.head<2>()).norm();
        tf.goal_heading_error_deg = std::abs(Wrap(heading - s.goal[3])) * kDeg;
      }
    }
  }

  // worst wheel and commanded steering
  double worst = -1;
  for (int i = 0; i < W; ++i) {
    if (sf.max_slip_mps[i] > worst) {
      worst = sf.max_slip_mps[i];
      sf.worst_wheel = sf.wheels[i];
    }
  }

  // ---- checks
  const SimulationSettings& sim = s.scenario.simulation;
  const auto add = [&r](const std::string& name, double value, double threshold,
                        const std::string& message = "") {
    r.checks.push_back({name, value, threshold, value <= threshold, message});
  };
  add("simulation_stable", instabilities, 0, r.warnings);
  add("collision", cf.count, 0,
      cf.pairs.empty() ? "" : cf.pairs[0].vehicle_geom + " hits " + cf.pairs[0].obstacle_geom);
  // steering: the wheel angles the plan asks for (feed-forward) against the
  // steering joints' ranges
  for (int i = 0; i < W; ++i) {
    if (ids.steer_actuator[i] < 0 || map.wheels()[i].body != 0) continue;
    lf.max_commanded_wheel_steer_deg =
        std::max(lf.max_commanded_wheel_steer_deg, max_commanded[i] * kDeg);
  }
  const auto range_check = [&](const std::string& name, bool tractor) {
    int worst_wheel = -1;
    double worst_excess = -1e9, worst_angle = 0;
    for (int i = 0; i < W; ++i) {
      if (ids.steer_actuator[i] < 0 || (map.wheels()[i].body == 0) != tractor) continue;
      const double planned = s.steer_ref.row(i).cwiseAbs().maxCoeff();
      const double excess = planned - ids.steer_range[i];
      if (excess > worst_excess) {
        worst_excess = excess;
        worst_wheel = i;
        worst_angle = planned;
      }
    }
    if (worst_wheel < 0) return;
    const std::string joint = map.wheels()[worst_wheel].layout->steer_joint;
    if (tractor) lf.worst_steer_joint = joint;
    add(name, worst_angle * kDeg, ids.steer_range[worst_wheel] * kDeg,
        worst_excess > 0 ? "the plan steers " + joint + " beyond its joint range" : "");
  };
  range_check("steering_range", true);
  range_check("trailer_steering_range", false);
  if (lf.hitch_range_deg) {
    add("hitch_range", lf.max_jackknife_deg, *lf.hitch_range_deg,
        lf.max_jackknife_deg > *lf.hitch_range_deg ? "a hitch reached its joint limit" : "");
  }
  double max_axle_error = 0;
  for (double v : tf.max_axle_position_error_m) max_axle_error = std::max(max_axle_error, v);
  const double heading_threshold =
      options.max_heading_error_deg.value_or(sim.max_heading_error_deg);
  add("max_position_error", max_axle_error,
      options.max_position_error.value_or(sim.max_position_error), "any axle against the plan");
  add("max_heading_error", std::max(tf.max_heading_error_deg, tf.max_trailer_heading_error_deg),
      heading_threshold, "any body's heading against the plan");
  add("final_position_error", tf.final_position_error_m,
      options.max_final_position_error.value_or(sim.max_final_position_error),
      "tractor rear axle at the end");
  add("final_heading_error", tf.final_heading_error_deg, heading_threshold,
      "tractor heading at the end");
  add("max_slip", std::max(sf.max_lateral_mps, sf.max_longitudinal_mps),
      options.max_slip.value_or(sim.max_slip), "worst wheel: " + sf.worst_wheel);
  add("ground_contact", cf.ground_contact_steps, 0,
      cf.ground_contact_geoms.empty() ? "" : cf.ground_contact_geoms[0] + " touches the ground");
  r.feasible = true;
  for (const ReplayCheck& c : r.checks) r.feasible = r.feasible && c.passed;
  return r;
}

}  // namespace

bool ReplayOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!controller.empty() && controller != "tracking" && controller != "open-loop") {
    return fail("controller: expected tracking or open-loop, got \"" + controller + "\"");
  }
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

ReplayReport Replay(const Scenario& scenario, const Plan& plan, const ReplayOptions& options,
                    ReplayRecording* recording) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("ReplayOptions: " + error);
  const Setup setup = MakeSetup(scenario, plan, options);
  const std::string controller =
      options.controller.empty() ? scenario.simulation.controller : options.controller;
  if (controller != "tracking" && controller != "open-loop") {
    throw std::invalid_argument("simulation.controller: expected tracking or open-loop, got \"" +
                                controller + "\"");
  }
  ReplayReport report = Run(setup, options, controller, recording);
  if (controller == "tracking" && options.compare_open_loop) {
    const ReplayReport open = Run(setup, options, "open-loop", nullptr);
    report.open_loop = OpenLoopFigures{open.feasible, open.tracking, open.slip};
  }

  if (recording) {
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
  return report;
}

}  // namespace pathwarp
