#include "pathwarp/sim/mjcf_builder.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/reference_trajectory.h"
#include "pathwarp/sim/wheel_commands.h"
#include "planner/test_scenarios.h"
#include "sim/mujoco_fixture.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

// ---------------------------------------------------------------- fixtures

using MuJoCoTest = ::pathwarp::testing::MuJoCoTest;

using ::pathwarp::testing::PaperTractor;
using ::pathwarp::testing::PaperTrailer;

struct Variant {
  std::string name;
  std::vector<TrailerGeometry> trailers;
};
void PrintTo(const Variant& v, std::ostream* os) { *os << v.name; }

std::vector<Variant> Variants() {
  TrailerGeometry gooseneck = PaperTrailer();
  gooseneck.hitch_offset = -6;  // hitch in front of the tractor's rear axle
  gooseneck.body_length = 0;    // default: reaches the hitch
  TrailerGeometry steerable = PaperTrailer();
  steerable.steerable = true;
  TrailerGeometry small = PaperTrailer();
  small.length = 30;
  small.wheel_radius = 3;
  small.track = 16;
  small.body_length = 36;
  return {{"car", {}},
          {"one_trailer", {PaperTrailer()}},
          {"two_trailers", {PaperTrailer(), small}},
          {"negative_hitch", {gooseneck}},
          {"steerable_trailer", {steerable}},
          {"mixed", {steerable, small, steerable}}};
}

Scenario MakeScenario(const Variant& v) {
  Scenario s;
  s.name = v.name;
  s.units = LengthUnit::kInch;
  s.vehicle.tractor = PaperTractor();
  s.vehicle.trailers = v.trailers;
  s.limits.steering = 30 * kRadPerDeg;
  s.limits.trailer_steering = 30 * kRadPerDeg;
  s.limits.jackknife = 60 * kRadPerDeg;
  s.start = Eigen::VectorXd::Zero(s.vehicle.num_states());
  s.start[3] = 0.3;  // heading; trailers aligned with it
  for (int k = 0; k < s.vehicle.num_trailers(); ++k) s.start[4 + k] = 0.3;
  s.goal = s.start;
  return s;
}

// a state with every angle non-zero (scenario units, radians)
Eigen::VectorXd PosedState(const Scenario& s) {
  Eigen::VectorXd x(s.vehicle.num_states());
  x[0] = 10;
  x[1] = -5;
  x[2] = 0.2;
  x[3] = 0.4;
  // hitch angles within the 60 deg jackknife limit
  for (int k = 1; k <= s.vehicle.num_trailers(); ++k) x[3 + k] = x[2 + k] + (k % 2 ? 0.35 : -0.3);
  for (int j = 0; j < s.vehicle.num_steerable(); ++j) x[4 + s.vehicle.num_trailers() + j] = -0.15;
  return x;
}

struct Loaded {
  MjModelPtr m;
  MjDataPtr d;
};

Loaded Load(const std::string& xml) {
  std::string warning;
  Loaded l;
  l.m = LoadModelFromString(xml, {}, &warning);
  EXPECT_EQ(warning, "");
  l.d = MakeData(l.m.get());
  return l;
}

double Heading(const mjData* d, int body) {
  return std::atan2(d->xmat[9 * body + 3], d->xmat[9 * body + 0]);
}

double AngleDiff(double a, double b) { return std::remainder(a - b, 2 * kPi); }

Eigen::Vector2d E(double a) { return {std::cos(a), std::sin(a)}; }

bool InContact(const mjModel* m, const mjData* d, int geom_a, int geom_b) {
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if ((c.geom1 == geom_a && c.geom2 == geom_b) || (c.geom1 == geom_b && c.geom2 == geom_a)) {
      return true;
    }
  }
  (void)m;
  return false;
}

// all geoms of layout's obstacles
std::vector<int> ObstacleGeoms(const mjModel* m, const VehicleLayout& layout) {
  std::vector<int> ids;
  for (const auto& parts : layout.obstacle_geoms) {
    for (const std::string& name : parts) ids.push_back(RequireId(m, mjOBJ_GEOM, name));
  }
  return ids;
}

std::vector<const WheelLayout*> AllWheels(const VehicleLayout& layout) {
  std::vector<const WheelLayout*> wheels;
  for (const WheelLayout& w : layout.tractor.wheels) wheels.push_back(&w);
  for (const BodyLayout& b : layout.trailers) {
    for (const WheelLayout& w : b.wheels) wheels.push_back(&w);
  }
  return wheels;
}

// ---------------------------------------------------------------- per vehicle

class VehicleModelTest : public MuJoCoTest, public ::testing::WithParamInterface<Variant> {
 protected:
  Scenario s_ = MakeScenario(GetParam());
};

TEST_P(VehicleModelTest, LoadsWithoutWarnings) {
  Loaded l = Load(BuildMjcf(s_));
  mj_forward(l.m.get(), l.d.get());
  EXPECT_EQ(DescribeWarnings(l.d.get()), "");
}

TEST_P(VehicleModelTest, JointActuatorCountsAndNames) {
  const VehicleLayout layout = MakeVehicleLayout(s_);
  Loaded l = Load(BuildMjcf(s_));
  const mjModel* m = l.m.get();
  const int trailers = s_.vehicle.num_trailers();
  const int steerable = s_.vehicle.num_steerable();
  // free + 2 steer + 4 spin; per trailer: hitch + 2 spin (+ 2 steer)
  EXPECT_EQ(m->njnt, 7 + 3 * trailers + 2 * steerable);
  EXPECT_EQ(m->nu, 4 + 2 * steerable);
  EXPECT_EQ(m->nbody, 1 + 5 + 3 * trailers);
  ASSERT_EQ(static_cast<int>(layout.trailers.size()), trailers);

  EXPECT_EQ(m->jnt_type[RequireId(m, mjOBJ_JOINT, layout.free_joint)], mjJNT_FREE);
  EXPECT_EQ(layout.free_joint, "tractor");
  EXPECT_EQ(layout.tractor.body, "tractor");
  EXPECT_EQ(layout.tractor.wheels[0].steer_joint, "front_left_steer");
  EXPECT_EQ(layout.tractor.wheels[0].spin_joint, "front_left_spin");
  EXPECT_EQ(layout.tractor.wheels[0].drive_actuator, "front_left_drive");
  EXPECT_EQ(layout.tractor.wheels[3].spin_joint, "rear_right_spin");
  RequireId(m, mjOBJ_GEOM, layout.ground_geom);
  RequireId(m, mjOBJ_GEOM, layout.tractor.chassis_geom);
  RequireId(m, mjOBJ_SITE, layout.tractor.axle_site);
  EXPECT_GE(mj_name2id(m, mjOBJ_KEY, layout.start_key.c_str()), 0);
  for (int k = 1; k <= trailers; ++k) {
    const BodyLayout& b = layout.trailers[k - 1];
    EXPECT_EQ(b.body, "trailer" + std::to_string(k));
    EXPECT_EQ(b.hitch_joint, "hitch" + std::to_string(k));
    EXPECT_EQ(b.wheels[0].spin_joint, "trailer" + std::to_string(k) + "_left_spin");
    const int hitch = RequireId(m, mjOBJ_JOINT, b.hitch_joint);
    EXPECT_EQ(m->jnt_type[hitch], mjJNT_HINGE);
    EXPECT_EQ(m->jnt_bodyid[hitch], RequireId(m, mjOBJ_BODY, b.body));
    RequireId(m, mjOBJ_GEOM, b.chassis_geom);
    RequireId(m, mjOBJ_SITE, b.axle_site);
    RequireId(m, mjOBJ_SITE, b.hitch_site);
    if (b.steerable) {
      EXPECT_EQ(b.wheels[1].steer_joint, "trailer" + std::to_string(k) + "_right_steer");
    }
  }

  // wheels: geom, joints and actuators exist, actuators drive their joints
  int drives = 0, steers = 0;
  for (const WheelLayout* w : AllWheels(layout)) {
    const int body = RequireId(m, mjOBJ_BODY, w->body);
    const int geom = RequireId(m, mjOBJ_GEOM, w->body);
    EXPECT_EQ(m->geom_type[geom], mjGEOM_ELLIPSOID) << w->body;
    EXPECT_EQ(m->geom_bodyid[geom], body);
    const int spin = RequireId(m, mjOBJ_JOINT, w->spin_joint);
    EXPECT_EQ(m->jnt_bodyid[spin], body);
    if (!w->steer_joint.empty()) {
      const int steer = RequireId(m, mjOBJ_JOINT, w->steer_joint);
      EXPECT_EQ(m->jnt_bodyid[steer], body);
      const int a = RequireId(m, mjOBJ_ACTUATOR, w->steer_actuator);
      EXPECT_EQ(m->actuator_trnid[2 * a], steer);
      EXPECT_GT(m->actuator_gainprm[mjNGAIN * a], 0);  // kp
      ++steers;
    }
    if (!w->drive_actuator.empty()) {
      const int a = RequireId(m, mjOBJ_ACTUATOR, w->drive_actuator);
      EXPECT_EQ(m->actuator_trnid[2 * a], spin);
      EXPECT_GT(m->dof_armature[m->jnt_dofadr[spin]], 0);
      ++drives;
    }
  }
  EXPECT_EQ(drives, 2);
  EXPECT_EQ(steers, 2 + 2 * steerable);
}

TEST_P(VehicleModelTest, SteeringRangesFollowAckermann) {
  const VehicleLayout layout = MakeVehicleLayout(s_);
  Loaded l = Load(BuildMjcf(s_));
  const mjModel* m = l.m.get();
  const double margin = MjcfOptions().steering_margin;
  const double mpu = 0.0254;
  // inner wheel for the 30 deg bicycle angle: atan(L / (L / tan(phi) - track / 2))
  const double L = 26.5, track = 18;
  const double inner = std::atan(L / (L / std::tan(30 * kRadPerDeg) - track / 2));
  EXPECT_NEAR(inner / kRadPerDeg, 35.7, 0.1);  // "about 36 deg" for this vehicle
  for (const std::string name : {"front_left_steer", "front_right_steer"}) {
    const int j = RequireId(m, mjOBJ_JOINT, name);
    EXPECT_TRUE(m->jnt_limited[j]);
    EXPECT_NEAR(m->jnt_range[2 * j], -(inner + margin), 1e-8) << name;
    EXPECT_NEAR(m->jnt_range[2 * j + 1], inner + margin, 1e-8) << name;
  }
  EXPECT_NEAR(layout.tractor.steer_range, inner + margin, 1e-8);
  for (const BodyLayout& b : layout.trailers) {
    const int hitch = RequireId(m, mjOBJ_JOINT, b.hitch_joint);
    EXPECT_NEAR(m->jnt_range[2 * hitch + 1], 60 * kRadPerDeg + MjcfOptions().hitch_margin, 1e-8);
    if (!b.steerable) continue;
    const double l_t = b.wheelbase / mpu, track_t = b.track / mpu;
    const double trailer_inner = std::atan(l_t / (l_t / std::tan(30 * kRadPerDeg) - track_t / 2));
    const int j = RequireId(m, mjOBJ_JOINT, b.wheels[0].steer_joint);
    EXPECT_NEAR(m->jnt_range[2 * j + 1], trailer_inner + margin, 1e-8);
  }

  // no limit: the default range
  Scenario unlimited = s_;
  unlimited.limits = Limits();
  const VehicleLayout free_layout = MakeVehicleLayout(unlimited);
  EXPECT_NEAR(free_layout.tractor.steer_range, 60 * kRadPerDeg, 1e-6);
  for (const BodyLayout& b : free_layout.trailers) EXPECT_EQ(b.hitch_range, 0);
}

TEST_P(VehicleModelTest, PoseMatchesKinematicState) {
  const Eigen::VectorXd x = PosedState(s_);
  const VehicleLayout layout = MakeVehicleLayout(s_);
  Loaded l = Load(BuildMjcf(s_, x));
  const mjModel* m = l.m.get();
  mjData* d = l.d.get();
  mj_forward(m, d);
  const double mpu = 0.0254;

  // tractor rear-axle midpoint and heading
  const int tractor = RequireId(m, mjOBJ_BODY, "tractor");
  const int axle = RequireId(m, mjOBJ_SITE, layout.tractor.axle_site);
  EXPECT_NEAR(d->site_xpos[3 * axle + 0], x[0] * mpu, 1e-9);
  EXPECT_NEAR(d->site_xpos[3 * axle + 1], x[1] * mpu, 1e-9);
  EXPECT_NEAR(d->site_xpos[3 * axle + 2], 4 * mpu - layout.wheel_sink, 1e-9);
  EXPECT_GT(layout.wheel_sink, 0);
  EXPECT_LT(layout.wheel_sink, 2e-4);
  EXPECT_NEAR(AngleDiff(Heading(d, tractor), x[3]), 0, 1e-9);

  // steering joints: the Ackermann angles of the state's steering angle
  const auto [left, right] = AckermannWheelAngles(26.5, 18, x[2]);
  EXPECT_GT(left, x[2]);  // inner wheel of a left turn turns more
  EXPECT_LT(right, x[2]);
  EXPECT_NEAR(d->qpos[m->jnt_qposadr[RequireId(m, mjOBJ_JOINT, "front_left_steer")]], left, 1e-9);
  EXPECT_NEAR(d->qpos[m->jnt_qposadr[RequireId(m, mjOBJ_JOINT, "front_right_steer")]], right, 1e-9);
  const int front_left = RequireId(m, mjOBJ_BODY, "front_left_wheel");
  EXPECT_NEAR(AngleDiff(Heading(d, front_left), x[3] + left), 0, 1e-9);

  // trailers: hitch = p_prev - d e(theta_prev), axle = hitch - l e(theta_k)
  Eigen::Vector2d p_prev(x[0], x[1]);
  double theta_prev = x[3];
  int steerable_index = 4 + s_.vehicle.num_trailers();
  for (int k = 1; k <= s_.vehicle.num_trailers(); ++k) {
    const TrailerGeometry& g = s_.vehicle.trailers[k - 1];
    const BodyLayout& b = layout.trailers[k - 1];
    const double theta = x[3 + k];
    const Eigen::Vector2d hitch = p_prev - g.hitch_offset * E(theta_prev);
    const Eigen::Vector2d p = hitch - g.length * E(theta);
    const int body = RequireId(m, mjOBJ_BODY, b.body);
    const int site = RequireId(m, mjOBJ_SITE, b.axle_site);
    const int hitch_site = RequireId(m, mjOBJ_SITE, b.hitch_site);
    EXPECT_NEAR(d->xpos[3 * body + 0], p.x() * mpu, 1e-9) << b.body;
    EXPECT_NEAR(d->xpos[3 * body + 1], p.y() * mpu, 1e-9) << b.body;
    EXPECT_NEAR(d->xpos[3 * body + 2], b.wheel_radius - layout.wheel_sink, 1e-9) << b.body;
    EXPECT_NEAR(d->site_xpos[3 * site + 0], p.x() * mpu, 1e-9);
    EXPECT_NEAR(d->site_xpos[3 * hitch_site + 0], hitch.x() * mpu, 1e-9);
    EXPECT_NEAR(d->site_xpos[3 * hitch_site + 1], hitch.y() * mpu, 1e-9);
    EXPECT_NEAR(AngleDiff(Heading(d, body), theta), 0, 1e-9) << b.body;
    // the hitch joint measures theta_k - theta_{k-1}; its anchor is the hitch
    const int j = RequireId(m, mjOBJ_JOINT, b.hitch_joint);
    EXPECT_NEAR(d->qpos[m->jnt_qposadr[j]], theta - theta_prev, 1e-12);
    EXPECT_NEAR(d->xanchor[3 * j + 0], hitch.x() * mpu, 1e-9);
    EXPECT_NEAR(d->xanchor[3 * j + 1], hitch.y() * mpu, 1e-9);
    if (b.steerable) {
      const double alpha = x[steerable_index++];
      for (const WheelLayout& w : b.wheels) {
        const int steer = RequireId(m, mjOBJ_JOINT, w.steer_joint);
        EXPECT_NEAR(d->qpos[m->jnt_qposadr[steer]], alpha, 1e-12);
        const int wheel = RequireId(m, mjOBJ_BODY, w.body);
        EXPECT_NEAR(AngleDiff(Heading(d, wheel), theta + alpha), 0, 1e-9);
      }
    }
    p_prev = p;
    theta_prev = theta;
  }

  // every wheel rests on the ground: its lowest point just below z = 0
  const int ground = RequireId(m, mjOBJ_GEOM, layout.ground_geom);
  for (const WheelLayout* w : AllWheels(layout)) {
    const int geom = RequireId(m, mjOBJ_GEOM, w->body);
    EXPECT_NEAR(d->geom_xpos[3 * geom + 2], w->radius - layout.wheel_sink, 1e-9) << w->body;
    EXPECT_TRUE(InContact(m, d, geom, ground)) << w->body;
  }

  // the keyframe holds the same state and commands the initial steering
  const int key = mj_name2id(m, mjOBJ_KEY, "start");
  mj_resetDataKeyframe(m, d, key);
  for (int i = 0; i < m->nq; ++i) EXPECT_EQ(d->qpos[i], m->qpos0[i]);
  const int steer_servo = RequireId(m, mjOBJ_ACTUATOR, "front_left_steer");
  EXPECT_NEAR(d->ctrl[steer_servo], left, 1e-9);
}

TEST_P(VehicleModelTest, SettlesOnItsWheelsAtRest) {
  const VehicleLayout layout = MakeVehicleLayout(s_);
  Loaded l = Load(BuildMjcf(s_, PosedState(s_)));
  const mjModel* m = l.m.get();
  mjData* d = l.d.get();
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "start"));
  mj_forward(m, d);
  std::vector<int> bodies = {RequireId(m, mjOBJ_BODY, "tractor")};
  for (const BodyLayout& b : layout.trailers) bodies.push_back(RequireId(m, mjOBJ_BODY, b.body));
  std::vector<Eigen::Vector3d> p0;
  for (int b : bodies) p0.emplace_back(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);

  const int steps = static_cast<int>(std::round(1.0 / m->opt.timestep));
  for (int i = 0; i < steps; ++i) mj_step(m, d);
  double worst = 0;
  for (size_t i = 0; i < bodies.size(); ++i) {
    const int b = bodies[i];
    const Eigen::Vector3d p(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
    worst = std::max(worst, (p - p0[i]).norm());
  }
  EXPECT_LT(worst, 1e-3);
  RecordProperty("max_settle_displacement_m", std::to_string(worst));
  const int ground = RequireId(m, mjOBJ_GEOM, layout.ground_geom);
  for (const WheelLayout* w : AllWheels(layout)) {
    EXPECT_TRUE(InContact(m, d, RequireId(m, mjOBJ_GEOM, w->body), ground)) << w->body;
  }
  EXPECT_EQ(DescribeWarnings(d), "");
}

TEST_P(VehicleModelTest, RollsStraightAtWheelSpeed) {
  const VehicleLayout layout = MakeVehicleLayout(s_);
  Loaded l = Load(BuildMjcf(s_));
  const mjModel* m = l.m.get();
  mjData* d = l.d.get();
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "start"));
  const double r = layout.tractor.wheel_radius;
  const double speed = 0.3;  // m/s
  const double omega = speed / r;
  for (const WheelLayout& w : layout.tractor.wheels) {
    if (!w.drive_actuator.empty()) d->ctrl[RequireId(m, mjOBJ_ACTUATOR, w.drive_actuator)] = omega;
  }
  const int axle = RequireId(m, mjOBJ_SITE, layout.tractor.axle_site);
  mj_forward(m, d);
  const Eigen::Vector2d p0(d->site_xpos[3 * axle], d->site_xpos[3 * axle + 1]);
  const Eigen::Vector2d forward = E(s_.start[3]);
  const Eigen::Vector2d left(-forward.y(), forward.x());

  // 2 s; average speed over the last second
  const int steps = static_cast<int>(std::round(1.0 / m->opt.timestep));
  double max_drift = 0;
  Eigen::Vector2d p1 = p0;
  for (int i = 0; i < 2 * steps; ++i) {
    mj_step(m, d);
    const Eigen::Vector2d p(d->site_xpos[3 * axle], d->site_xpos[3 * axle + 1]);
    max_drift = std::max(max_drift, std::abs((p - p0).dot(left)));
    if (i == steps - 1) p1 = p;
  }
  const Eigen::Vector2d p2(d->site_xpos[3 * axle], d->site_xpos[3 * axle + 1]);
  const double average = (p2 - p1).dot(forward) / (steps * m->opt.timestep);
  const double heading_change =
      AngleDiff(Heading(d, RequireId(m, mjOBJ_BODY, "tractor")), s_.start[3]);
  RecordProperty("average_speed_mps", std::to_string(average));
  RecordProperty("lateral_drift_m", std::to_string(max_drift));
  std::printf(
      "[%s] speed %.6f m/s for r*omega %.6f (slip %.3f mm/s), lateral drift %.4f mm, "
      "heading change %.2e rad\n",
      GetParam().name.c_str(), average, speed, 1e3 * (speed - average), 1e3 * max_drift,
      heading_change);
  EXPECT_NEAR(average, speed, 0.01 * speed);
  EXPECT_LT(max_drift, 1e-3);
  EXPECT_LT(std::abs(heading_change), 1e-3);
  // the trailers follow straight behind
  for (const BodyLayout& b : layout.trailers) {
    const int j = RequireId(m, mjOBJ_JOINT, b.hitch_joint);
    EXPECT_NEAR(d->qpos[m->jnt_qposadr[j]], 0, 1e-3) << b.hitch_joint;
  }
  EXPECT_EQ(DescribeWarnings(d), "");
}

INSTANTIATE_TEST_SUITE_P(Vehicles, VehicleModelTest, ::testing::ValuesIn(Variants()),
                         [](const ::testing::TestParamInfo<Variant>& info) {
                           return info.param.name;
                         });

// a steady Ackermann turn: per-wheel steering angles and wheel speeds about
// the common centre roll with slip of about lateral acceleration x solref / 2
TEST_F(MuJoCoTest, SteadyAckermannTurnRollsWithLittleSlip) {
  Scenario s = MakeScenario({"one_trailer", {PaperTrailer()}});
  const double phi = 20 * kRadPerDeg;
  s.start = Eigen::VectorXd::Zero(5);
  s.start[2] = phi;
  const VehicleLayout layout = MakeVehicleLayout(s);
  Loaded l = Load(BuildMjcf(s));
  const mjModel* m = l.m.get();
  mjData* d = l.d.get();
  mj_resetDataKeyframe(m, d, mj_name2id(m, mjOBJ_KEY, "start"));
  const double L = layout.tractor.wheelbase, track = layout.tractor.track;
  const double r = layout.tractor.wheel_radius;
  const double u1 = 0.5;  // front (bicycle) wheel speed, m/s
  const double yaw_rate = u1 * std::sin(phi) / L, R = L / std::tan(phi);
  d->ctrl[RequireId(m, mjOBJ_ACTUATOR, "front_left_drive")] =
      yaw_rate * std::hypot(L, R - track / 2) / r;
  d->ctrl[RequireId(m, mjOBJ_ACTUATOR, "front_right_drive")] =
      yaw_rate * std::hypot(L, R + track / 2) / r;
  // slip: velocity of the wheel's material point at each ground contact
  const int ground = RequireId(m, mjOBJ_GEOM, layout.ground_geom);
  double max_lateral = 0, max_longitudinal = 0;
  const int steps = static_cast<int>(std::round(8.0 / m->opt.timestep));
  for (int i = 0; i < steps; ++i) {
    mj_step(m, d);
    if (i * m->opt.timestep < 3) continue;  // the trailer settles into the turn
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if (con.geom1 != ground && con.geom2 != ground) continue;
      const int b = m->geom_bodyid[con.geom1 == ground ? con.geom2 : con.geom1];
      mjtNum vel[6], arm[3], v[3];
      mj_objectVelocity(m, d, mjOBJ_BODY, b, vel, 0);  // world frame: (rot, lin)
      mju_sub3(arm, con.pos, d->xpos + 3 * b);
      mju_cross(v, vel, arm);
      mju_addTo3(v, vel + 3);
      const mjtNum* R_WB = d->xmat + 9 * b;
      max_longitudinal =
          std::max(max_longitudinal, std::abs(v[0] * R_WB[0] + v[1] * R_WB[3] + v[2] * R_WB[6]));
      max_lateral =
          std::max(max_lateral, std::abs(v[0] * R_WB[1] + v[1] * R_WB[4] + v[2] * R_WB[7]));
    }
  }
  const double lateral_acceleration = u1 * std::cos(phi) * yaw_rate;
  std::printf(
      "steady turn at %.0f deg: lateral acceleration %.3f m/s^2, max slip lateral %.2f "
      "mm/s, longitudinal %.2f mm/s\n",
      phi / kRadPerDeg, lateral_acceleration, 1e3 * max_lateral, 1e3 * max_longitudinal);
  EXPECT_LT(max_lateral, lateral_acceleration * layout.contact_time_constant);
  EXPECT_LT(max_longitudinal, 1e-3);
  EXPECT_EQ(DescribeWarnings(d), "");
}

// ---------------------------------------------------------------- obstacles

class ObstacleTest : public MuJoCoTest {
 protected:
  ObstacleTest() {
    s_ = MakeScenario({"dock", {}});
    s_.start[0] = -80;  // well away from the dock
    // U-shaped dock (inches): a 34 wide, 40 deep bay open towards -x
    s_.obstacles.push_back(
        {{0, -30}, {60, -30}, {60, 30}, {0, 30}, {0, 17}, {40, 17}, {40, -17}, {0, -17}});
    // a rotated rectangle (box geom)
    const Eigen::Rotation2Dd R(0.3);
    Polygon rect;
    for (const Eigen::Vector2d& c : {Eigen::Vector2d(-5, -2), Eigen::Vector2d(5, -2),
                                     Eigen::Vector2d(5, 2), Eigen::Vector2d(-5, 2)}) {
      rect.push_back(Eigen::Vector2d(-40, 60) + R * c);
    }
    s_.obstacles.push_back(rect);
  }

  // the model with a free box probe of half size h (m) at (x, y) (m)
  Loaded WithProbe(double x, double y, double h) {
    std::string xml = BuildMjcf(s_);
    const std::string probe =
        "    <body name=\"probe\" pos=\"" + std::to_string(x) + " " + std::to_string(y) +
        " 0.15\"><freejoint/>" + "<geom name=\"probe\" class=\"vehicle\" type=\"box\" size=\"" +
        std::to_string(h) + " " + std::to_string(h) + " " + std::to_string(h) + "\"/></body>\n";
    xml.insert(xml.find("  </worldbody>"), probe);
    Loaded l = Load(xml);
    mj_forward(l.m.get(), l.d.get());
    return l;
  }

  // deepest penetration of the probe into any obstacle (m); 0 without contact
  double ProbeDepth(const Loaded& l) {
    const int probe = RequireId(l.m.get(), mjOBJ_GEOM, "probe");
    double depth = 0;
    for (int obstacle : ObstacleGeoms(l.m.get(), MakeVehicleLayout(s_))) {
      for (int i = 0; i < l.d->ncon; ++i) {
        const mjContact& c = l.d->contact[i];
        if ((c.geom1 == probe && c.geom2 == obstacle) ||
            (c.geom2 == probe && c.geom1 == obstacle)) {
          depth = std::max(depth, -c.dist);
        }
      }
    }
    return depth;
  }

  Scenario s_;
};

TEST_F(ObstacleTest, NonConvexDockBecomesSeveralConvexParts) {
  const VehicleLayout layout = MakeVehicleLayout(s_);
  ASSERT_EQ(layout.obstacle_geoms.size(), 2u);
  EXPECT_GE(layout.obstacle_geoms[0].size(), 3u);
  EXPECT_EQ(layout.obstacle_geoms[0][0], "obstacle0_part0");
  ASSERT_EQ(layout.obstacle_geoms[1].size(), 1u);
  Loaded l = Load(BuildMjcf(s_));
  const mjModel* m = l.m.get();
  for (const auto& parts : layout.obstacle_geoms) {
    for (const std::string& name : parts) {
      const int g = RequireId(m, mjOBJ_GEOM, name);
      EXPECT_EQ(m->geom_bodyid[g], 0) << name;  // static
      EXPECT_TRUE(m->geom_type[g] == mjGEOM_MESH || m->geom_type[g] == mjGEOM_BOX) << name;
    }
  }
  EXPECT_EQ(m->geom_type[RequireId(m, mjOBJ_GEOM, "obstacle1_part0")], mjGEOM_BOX);
}

TEST_F(ObstacleTest, ProbeSitsInsideTheBayWithoutContact) {
  const double in = 0.0254;
  // bay: x in [0, 40], y in [-17, 17] inches
  EXPECT_EQ(ProbeDepth(WithProbe(20 * in, 0, 0.1)), 0);
  // 1 cm clear of the bay's side wall and back wall
  EXPECT_EQ(ProbeDepth(WithProbe(20 * in, 17 * in - 0.11, 0.1)), 0);
  EXPECT_EQ(ProbeDepth(WithProbe(40 * in - 0.11, 0, 0.1)), 0);
  // 5 mm into them: contact about 5 mm deep (the walls are where the polygon says)
  EXPECT_NEAR(ProbeDepth(WithProbe(20 * in, 17 * in - 0.095, 0.1)), 0.005, 5e-4);
  EXPECT_NEAR(ProbeDepth(WithProbe(40 * in - 0.095, 0, 0.1)), 0.005, 5e-4);
  EXPECT_NEAR(ProbeDepth(WithProbe(20 * in, -17 * in + 0.095, 0.1)), 0.005, 5e-4);
  // inside the solid dock and inside the rotated box
  EXPECT_GT(ProbeDepth(WithProbe(50 * in, 0, 0.1)), 0.05);
  EXPECT_GT(ProbeDepth(WithProbe(-40 * in, 60 * in, 0.02)), 0.01);
}

TEST_F(ObstacleTest, WrittenFileLoadsInMuJoCosOwnTools) {
  const std::string xml = BuildMjcf(s_);
  const ::pathwarp::testing::TempDir tmp;
  const std::filesystem::path& dir = tmp.path();
  const std::filesystem::path file = dir / "model.xml";
  std::ofstream(file) << xml;
  std::string warning;
  MjModelPtr m = LoadModelFromFile(file.string(), &warning);
  EXPECT_EQ(warning, "");
  EXPECT_EQ(m->ngeom, LoadModelFromString(xml)->ngeom);
  // MuJoCo's own compiler (Debian's libmujoco-samples, installed by tools/setup.sh)
  ASSERT_TRUE(std::filesystem::exists("/usr/bin/mujoco-compile"));
  const std::string cmd = "/usr/bin/mujoco-compile '" + file.string() + "' '" +
                          (dir / "model.mjb").string() + "' > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "model.mjb"));
}

// ---------------------------------------------------------------- errors and helpers

TEST(MjcfBuilderErrors, BadInputIsAClearException) {
  Scenario s = MakeScenario({"one_trailer", {PaperTrailer()}});
  EXPECT_THROW(BuildMjcf(s, Eigen::VectorXd::Zero(4)), std::invalid_argument);
  try {
    BuildMjcf(s, Eigen::VectorXd::Zero(4));
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 5"), std::string::npos) << e.what();
  }
  s.vehicle.tractor.wheelbase = -1;
  try {
    BuildMjcf(s);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.tractor.wheelbase"), std::string::npos)
        << e.what();
  }
  s = MakeScenario({"one_trailer", {PaperTrailer()}});
  s.obstacles.push_back({{0, 0}, {1, 1}});
  EXPECT_THROW(BuildMjcf(s), std::invalid_argument);

  MjcfOptions opt;
  std::string error;
  EXPECT_TRUE(opt.IsValid(&error));
  opt.obstacle_height = 0;
  EXPECT_FALSE(opt.IsValid(&error));
  EXPECT_NE(error.find("obstacle_height"), std::string::npos);
  EXPECT_THROW(BuildMjcf(MakeScenario({"car", {}}), opt), std::invalid_argument);
}

TEST(MujocoModel, LoadErrorCarriesMuJoCosMessage) {
  try {
    LoadModelFromString("<mujoco><worldbody><geom type=\"sphere\"/></worldbody>");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("MuJoCo could not load"), std::string::npos);
  }
  EXPECT_THROW(LoadModelFromString(""), std::runtime_error);
  MjModelPtr m = LoadModelFromString(
      "<mujoco><worldbody><body><freejoint/><geom size=\"1\"/></body></worldbody></mujoco>");
  EXPECT_EQ(m->nbody, 2);
  EXPECT_THROW(RequireId(m.get(), mjOBJ_JOINT, "nope"), std::invalid_argument);
}

TEST(AckermannWheelAngles, InnerWheelTurnsMoreAboutACommonCentre) {
  const double L = 26.5, track = 18;
  auto [left, right] = AckermannWheelAngles(L, track, 0);
  EXPECT_EQ(left, 0);
  EXPECT_EQ(right, 0);
  for (const double phi : {0.1, 0.5, -0.3}) {
    std::tie(left, right) = AckermannWheelAngles(L, track, phi);
    // both wheels' normals pass through the centre (0, R) on the rear-axle line
    const double R = L / std::tan(phi);
    EXPECT_NEAR(std::tan(left), L / (R - track / 2), 1e-12);
    EXPECT_NEAR(std::tan(right), L / (R + track / 2), 1e-12);
    EXPECT_GT(std::abs(phi > 0 ? left : right), std::abs(phi));
  }
  // mirror symmetry
  const auto [l1, r1] = AckermannWheelAngles(L, track, 0.4);
  const auto [l2, r2] = AckermannWheelAngles(L, track, -0.4);
  EXPECT_NEAR(l1, -r2, 1e-15);
  EXPECT_NEAR(r1, -l2, 1e-15);
}

// The planner's TrailerWheelAngle (the optimizer caps it) is the angle the
// replay commands a steerable trailer's wheels: WheelCommandMap on the
// generated model, in metres, at random states; and the Ackermann angle of
// the trailer's wheel angle where the hitch moves along the trailer's axis.
TEST(TrailerWheelAngle, IsWhatTheReplayCommandsTheSteeredTrailerWheels) {
  Scenario s = testing::PaperDockFree();
  s.vehicle.trailers[0].steerable = true;
  s.vehicle.trailers[0].max_steering = testing::Deg(30);
  s.start = Eigen::VectorXd::Zero(6);
  s.goal = Eigen::VectorXd::Zero(6);
  const TractorTrailerModel model(s.vehicle);
  const VehicleLayout layout = MakeVehicleLayout(s);
  const WheelCommandMap map(layout);
  WheelCommandData data = map.CreateData();
  WheelCommands c;
  BodyMotionWork work(model);
  const int a = model.trailer_steering_index(1);
  ASSERT_GE(a, 0);
  const double track = s.vehicle.trailers[0].track;
  std::srand(7);
  const auto uniform = [](double lo, double hi) {
    return lo + (hi - lo) * std::rand() / static_cast<double>(RAND_MAX);
  };
  double largest_gap = 0;  // over the Ackermann angle of the wheel angle
  for (int trial = 0; trial < 500; ++trial) {
    Eigen::VectorXd x(6);
    x << uniform(-50, 50), uniform(-50, 50), uniform(-0.5, 0.5), uniform(-3, 3), 0, 0;
    x[model.heading_index(1)] = x[TractorTrailerModel::kHeading] + uniform(-0.8, 0.8);
    x[a] = uniform(-0.55, 0.55);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(model.num_inputs());
    u[0] = 1;
    map.Compute(StateToSi(x, layout.meters_per_unit), u, &data, &c);
    double commanded = 0;
    for (int i = 0; i < map.num_wheels(); ++i) {
      if (map.wheels()[i].body == 1) commanded = std::max(commanded, std::abs(c.steer_angle[i]));
    }
    const double angle = TrailerWheelAngle(model, x, 1, track, &work);
    ASSERT_NEAR(angle, commanded, 1e-9) << "trial " << trial;
    const auto [left, right] = AckermannWheelAngles(s.vehicle.trailers[0].length, track, x[a]);
    largest_gap = std::max(largest_gap, angle - std::max(std::abs(left), std::abs(right)));
  }
  // the tractor's motion turns the trailer too: the wheels can need more
  // than the Ackermann angle (a cap on the wheel angle alone does not hold them)
  EXPECT_GT(largest_gap, testing::Deg(1));

  // tractor straight, every body aligned: the hitch moves along the
  // trailer's axis, and the wheels take the Ackermann angles about it
  for (const double alpha : {0.1, -0.3, 0.5}) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
    x[a] = alpha;
    const auto [left, right] = AckermannWheelAngles(s.vehicle.trailers[0].length, track, alpha);
    EXPECT_NEAR(TrailerWheelAngle(model, x, 1, track, &work),
                std::max(std::abs(left), std::abs(right)), 1e-12);
  }
}

}  // namespace
}  // namespace pathwarp
