// MuJoCo model (MJCF text) of a scenario's vehicle and obstacles, in SI units,
// and the names of every body, joint, actuator, geom and site in it, so that
// the replay can look them up.
//
// The model (MuJoCo 2.2.2 has no model-editing API, so it is generated as
// text and loaded with LoadModelFromString, mujoco_model.h):
//  - a checkered ground plane (geom "ground");
//  - the tractor body "tractor" on a free joint "tractor", its frame at the
//    rear-axle midpoint at axle height (x forward, z up), with a box chassis
//    "tractor_chassis" covering the scenario's body rectangle;
//  - four wheels, each its own body and ellipsoid geom ("front_left_wheel",
//    "front_right_wheel", "rear_left_wheel", "rear_right_wheel") on a spin
//    hinge about its axle ("<wheel>_spin" joint names: "front_left_spin", ...);
//    the front wheels also on a vertical steering hinge ("front_left_steer",
//    "front_right_steer"), each wheel its own angle (Ackermann geometry);
//  - front-wheel drive: velocity servos "front_left_drive", "front_right_drive"
//    (ctrl: wheel angular velocity, rad/s) and position servos on the steering
//    joints named like the joints (ctrl: wheel steering angle, rad);
//  - trailer k (1-based) as body "trailer<k>" on a vertical hinge "hitch<k>"
//    at the hitch point; its frame at its axle midpoint; chassis
//    "trailer<k>_chassis"; wheels "trailer<k>_left_wheel" / "_right_wheel" on
//    passive spin joints "trailer<k>_left_spin" / "_right_spin"; a steerable
//    trailer adds steering joints and position servos "trailer<k>_left_steer",
//    "trailer<k>_right_steer";
//  - sites "tractor_axle", "trailer<k>_axle" (axle midpoints) and "hitch<k>";
//  - obstacle i (0-based, in scenario order) as static geoms
//    "obstacle<i>_part<j>", one per convex part (ConvexDecomposition), each an
//    extruded prism: a box for a rectangle, otherwise a mesh asset of the same
//    name with its vertices inline (so the file loads on its own);
//  - keyframe "start": the initial state at rest with the steering servos
//    commanded to hold the initial steering angles (qpos0 is the same state).
//
// Joint conventions: steering joints measure the wheel's angle from straight
// ahead, positive to the left (about +z); "hitch<k>" measures
// theta_k - theta_{k-1} (the trailer's heading minus the preceding body's);
// spin joints are positive when rolling forward. Each hinge's qpos is that
// physical angle (the joints' `ref` is set to the initial configuration).
//
// Contacts: vehicle geoms touch the ground and the obstacles, never each
// other. Mass comes from densities (geoms) so that it scales with the vehicle.
#ifndef PATHWARP_SIM_MJCF_BUILDER_H_
#define PATHWARP_SIM_MJCF_BUILDER_H_

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

// Settings of the generated model that the scenario does not carry. SI units.
struct MjcfOptions {
  // Steering joint range = the wheel angle the steering limit gives at the
  // inner wheel (AckermannWheelAngles) + steering_margin; without a limit,
  // unlimited_steering_range. Same for steerable trailers (with their hitch-
  // to-axle length as the wheelbase) and for the hitch joints (jackknife
  // limit + hitch_margin; no range without a limit).
  double steering_margin = 0.0349066;          // rad (2 deg)
  double unlimited_steering_range = 1.047198;  // rad (60 deg)
  double hitch_margin = 0.0349066;             // rad (2 deg)

  double obstacle_height = 0.3;         // m, obstacles are extruded from z = 0
  double contact_time_constant = 0.01;  // s, solref[0] of every contact; raised to
                                        // 2 * timestep when smaller (MuJoCo's refsafe)
  double chassis_height_ratio = 1.5;    // chassis box height / wheel radius; its
                                        // bottom is half a wheel radius above ground
  double wheel_width_ratio = 0.5;       // wheel width / wheel radius

  double tractor_density = 150;  // kg/m^3 of the chassis box
  double trailer_density = 100;  // kg/m^3
  double wheel_density = 1000;   // kg/m^3 of the wheel ellipsoid

  // Drive servos: velocity time constant for accelerating the whole vehicle
  // (kv = reflected inertia / time constant), and the drivetrain armature as
  // a fraction of the vehicle inertia reflected to one driven wheel.
  double drive_time_constant = 0.05;  // s
  double drive_armature_ratio = 0.1;
  // Steering servos: critically damped, this natural frequency (rad/s), with
  // an armature equal to the wheel's own inertia about the steering axis.
  double steer_frequency = 50.0;

  // True when all values are usable; otherwise false and, when `error` is
  // not null, a message naming the first bad field.
  bool IsValid(std::string* error = nullptr) const;
};

// AckermannWheelAngles: pathwarp/planner/vehicle_model.h

// One wheel of the generated model. Lengths in m.
struct WheelLayout {
  std::string body;            // also the name of its geom
  std::string spin_joint;      // hinge about the wheel's axle
  std::string steer_joint;     // vertical hinge; "" when not steered
  std::string drive_actuator;  // velocity servo on spin_joint; "" when passive
  std::string steer_actuator;  // position servo on steer_joint; "" when not steered
  Eigen::Vector2d p_BW = Eigen::Vector2d::Zero();  // wheel centre in its body's axle frame
  double radius = 0;
  bool left = false;  // on the body's left (+y) side
};

// The tractor or one trailer. Lengths in m, angles in rad.
struct BodyLayout {
  std::string body;          // "tractor", "trailer1", ...
  std::string chassis_geom;  // "tractor_chassis", "trailer1_chassis", ...
  std::string axle_site;     // at the axle midpoint, which is the body's origin
  std::string hitch_joint;   // "hitch<k>"; "" for the tractor
  std::string hitch_site;    // "hitch<k>"; "" for the tractor
  double wheelbase = 0;      // tractor: L; trailer: hitch to axle (l)
  double hitch_offset = 0;   // trailer: d, hitch behind the preceding axle
  double track = 0;
  double wheel_radius = 0;
  bool steerable = false;  // tractor: always true (front wheels)
  double steer_range = 0;  // |steering joint angle| limit; 0 when not steered
  double hitch_range = 0;  // |hitch joint angle| limit; 0: unlimited
  // tractor: front left, front right, rear left, rear right; trailer: left, right
  std::vector<WheelLayout> wheels;
};

// Every name the replay needs, and the SI geometry behind them.
struct VehicleLayout {
  double meters_per_unit = 1;        // scenario length unit in m
  double contact_time_constant = 0;  // s, solref[0] of every contact
  // m: the wheels start this far into the ground, the static penetration of
  // MuJoCo's soft contact (about 0.1 mm at the default time constant), so the
  // vehicle starts at rest on its wheels; the axle frames are that much lower
  // than the wheel radius
  double wheel_sink = 0;
  std::string free_joint = "tractor";
  std::string ground_geom = "ground";
  BodyLayout tractor;
  std::vector<BodyLayout> trailers;  // in order from the tractor
  // obstacle_geoms[i]: the geoms of the scenario's obstacle i, one per part
  std::vector<std::vector<std::string>> obstacle_geoms;
  std::string start_key = "start";  // keyframe holding the initial state
};

// Names and geometry of the model BuildMjcf generates for s. Throws
// std::invalid_argument naming the field when the vehicle geometry is
// unusable (non-positive lengths) or an obstacle polygon is invalid.
VehicleLayout MakeVehicleLayout(const Scenario& s, const MjcfOptions& opt = {});

// MJCF text of s's vehicle standing at rest in the planner state
// `initial_state` (scenario units and radians, planner order: x, y,
// steering, heading, trailer headings, trailer wheel angles), wheels on the
// ground. Throws std::invalid_argument on a wrong-sized or non-finite state,
// bad geometry (see MakeVehicleLayout) or invalid options.
std::string BuildMjcf(const Scenario& s, const Eigen::VectorXd& initial_state,
                      const MjcfOptions& opt = {});

// As above, starting at s.start.
std::string BuildMjcf(const Scenario& s, const MjcfOptions& opt = {});

}  // namespace pathwarp

#endif  // PATHWARP_SIM_MJCF_BUILDER_H_
