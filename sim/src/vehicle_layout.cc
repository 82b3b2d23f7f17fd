// The vehicle's SI layout (mjcf_builder.h: VehicleLayout): bodies, wheels,
// joints, actuators and their ranges, from the scenario's geometry and limits.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mjcf_world.h"
#include "pathwarp/planner/math_util.h"
#include "pathwarp/sim/mjcf_builder.h"

namespace pathwarp {
namespace {

using internal::World;

std::string F(double v) { return internal::MjcfNumber(v); }

// largest steering joint range: short of a wheel turned sideways
constexpr double kMaxSteerRange = 0.5 * kPi - 0.01;

void RequirePositive(const std::string& field, double value) {
  if (!(value > 0) || !std::isfinite(value)) {
    throw std::invalid_argument("vehicle." + field + ": expected a positive length, got " +
                                F(value));
  }
}

void RequireNonNegative(const std::string& field, double value) {
  if (!(value >= 0) || !std::isfinite(value)) {
    throw std::invalid_argument("vehicle." + field + ": expected a length >= 0, got " + F(value));
  }
}

// |inner wheel angle| for the bicycle angle `limit`, plus margin, capped
double SteerRange(double wheelbase, double track, const std::optional<double>& limit, double margin,
                  double unlimited) {
  if (!limit) return std::min(unlimited, kMaxSteerRange);
  const auto [left, right] = AckermannWheelAngles(wheelbase, track, std::abs(*limit));
  return std::min(std::max(std::abs(left), std::abs(right)) + margin, kMaxSteerRange);
}

// the tractor's dimensions must be usable lengths
void CheckTractor(const TractorGeometry& tg) {
  RequirePositive("tractor.wheelbase", tg.wheelbase);
  RequirePositive("tractor.length", tg.length);
  RequirePositive("tractor.width", tg.width);
  RequirePositive("tractor.wheel_radius", tg.wheel_radius);
  RequirePositive("tractor.track", tg.track);
  if (!std::isfinite(tg.rear_overhang)) {
    throw std::invalid_argument("vehicle.tractor.rear_overhang: expected a number, got " +
                                F(tg.rear_overhang));
  }
}

// trailer k's (0-based) dimensions must be usable lengths; `field` is
// "trailers[k]."
void CheckTrailer(const TrailerGeometry& g, const std::string& field) {
  RequirePositive(field + "length", g.length);
  RequirePositive(field + "width", g.width);
  RequireNonNegative(field + "wheel_radius", g.wheel_radius);
  RequireNonNegative(field + "track", g.track);
  if (!std::isfinite(g.hitch_offset)) {
    throw std::invalid_argument("vehicle." + field + "hitch_offset: expected a number, got " +
                                F(g.hitch_offset));
  }
}

// tractor: front wheels steered and driven, rear wheels passive
BodyLayout TractorLayout(const Scenario& s, const MjcfOptions& opt, double mpu) {
  const TractorGeometry& tg = s.vehicle.tractor;
  BodyLayout tractor;
  tractor.body = "tractor";
  tractor.chassis_geom = "tractor_chassis";
  tractor.axle_site = "tractor_axle";
  tractor.wheelbase = tg.wheelbase * mpu;
  tractor.track = tg.track * mpu;
  tractor.wheel_radius = tg.wheel_radius * mpu;
  tractor.steerable = true;
  // the vehicle's physical steering range when given, else the planner's limit
  const std::optional<double> steering_range =
      s.vehicle.tractor.max_steering > 0 ? std::optional<double>(s.vehicle.tractor.max_steering)
                                         : s.limits.steering;
  tractor.steer_range = SteerRange(tractor.wheelbase, tractor.track, steering_range,
                                   opt.steering_margin, opt.unlimited_steering_range);
  for (const bool front : {true, false}) {
    for (const bool left : {true, false}) {
      const std::string prefix =
          std::string(front ? "front_" : "rear_") + (left ? "left" : "right");
      WheelLayout w;
      w.body = prefix + "_wheel";
      w.spin_joint = prefix + "_spin";
      if (front) {
        w.steer_joint = prefix + "_steer";
        w.steer_actuator = w.steer_joint;
        w.drive_actuator = prefix + "_drive";
      }
      w.p_BW = {front ? tractor.wheelbase : 0.0, (left ? 0.5 : -0.5) * tractor.track};
      w.radius = tractor.wheel_radius;
      w.left = left;
      tractor.wheels.push_back(w);
    }
  }
  return tractor;
}

// trailer k (1-based): passive wheels, steered by servos when steerable
BodyLayout TrailerLayout(const Scenario& s, const MjcfOptions& opt, double mpu, int k) {
  const TractorGeometry& tg = s.vehicle.tractor;
  const TrailerGeometry& g = s.vehicle.trailers[k - 1];
  CheckTrailer(g, "trailers[" + std::to_string(k - 1) + "].");
  BodyLayout b;
  const std::string name = "trailer" + std::to_string(k);
  b.body = name;
  b.chassis_geom = name + "_chassis";
  b.axle_site = name + "_axle";
  b.hitch_joint = "hitch" + std::to_string(k);
  b.hitch_site = b.hitch_joint;
  b.wheelbase = g.length * mpu;
  b.hitch_offset = g.hitch_offset * mpu;
  b.track = (g.track > 0 ? g.track : tg.track) * mpu;
  b.wheel_radius = (g.wheel_radius > 0 ? g.wheel_radius : tg.wheel_radius) * mpu;
  b.steerable = g.steerable;
  if (g.steerable) {
    b.steer_range = SteerRange(
        b.wheelbase, b.track,
        g.max_steering > 0 ? std::optional<double>(g.max_steering) : s.limits.trailer_steering,
        opt.steering_margin, opt.unlimited_steering_range);
  }
  if (s.limits.jackknife) b.hitch_range = std::abs(*s.limits.jackknife) + opt.hitch_margin;
  for (const bool left : {true, false}) {
    const std::string prefix = name + (left ? "_left" : "_right");
    WheelLayout w;
    w.body = prefix + "_wheel";
    w.spin_joint = prefix + "_spin";
    if (g.steerable) {
      w.steer_joint = prefix + "_steer";
      w.steer_actuator = w.steer_joint;
    }
    w.p_BW = {0.0, (left ? 0.5 : -0.5) * b.track};
    w.radius = b.wheel_radius;
    w.left = left;
    b.wheels.push_back(w);
  }
  return b;
}

// "obstacle<i>_part<j>" for each convex part j of obstacle i
std::vector<std::vector<std::string>> ObstacleGeomNames(
    const std::vector<std::vector<Polygon>>& parts) {
  std::vector<std::vector<std::string>> geoms;
  for (size_t i = 0; i < parts.size(); ++i) {
    std::vector<std::string> names;
    for (size_t j = 0; j < parts[i].size(); ++j) {
      names.push_back("obstacle" + std::to_string(i) + "_part" + std::to_string(j));
    }
    geoms.push_back(names);
  }
  return geoms;
}

}  // namespace

namespace internal {

VehicleLayout BuildLayout(const Scenario& s, const MjcfOptions& opt, const World& world) {
  std::string error;
  if (!opt.IsValid(&error)) throw std::invalid_argument("MjcfOptions: " + error);
  CheckTractor(s.vehicle.tractor);

  const double mpu = MetersPerUnit(s.units);
  VehicleLayout layout;
  layout.meters_per_unit = mpu;
  // MuJoCo's soft contact at rest under gravity g: impedance d = solimp[0]
  // (0.9 for penetrations well below solimp[2] = 1 mm) and stiffness
  // 1 / (solimp[1] tc)^2 balance at a penetration (1 - d) / d g (solimp[1] tc)^2
  layout.contact_time_constant = std::max(opt.contact_time_constant, 2 * s.simulation.timestep);
  const double d0 = 0.9, dmax = 0.95, g = 9.81;
  layout.wheel_sink = (1 - d0) / d0 * g * std::pow(dmax * layout.contact_time_constant, 2);

  // the bodies: tractor, then trailers, then the obstacles' geoms
  layout.tractor = TractorLayout(s, opt, mpu);
  for (int k = 1; k <= s.vehicle.num_trailers(); ++k) {
    layout.trailers.push_back(TrailerLayout(s, opt, mpu, k));
  }
  layout.obstacle_geoms = ObstacleGeomNames(world.parts);
  return layout;
}

}  // namespace internal

VehicleLayout MakeVehicleLayout(const Scenario& s, const MjcfOptions& opt) {
  return internal::BuildLayout(s, opt, internal::MakeWorld(s));
}

}  // namespace pathwarp
