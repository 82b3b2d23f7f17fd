#include "pathwarp/sim/mjcf_builder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mjcf_world.h"
#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/sim/mesh_footprint.h"
#include "pathwarp/sim/mesh_import.h"

namespace pathwarp {
namespace internal {

// 10 significant digits: sub-micrometre for the lengths used here
std::string MjcfNumber(double v) {
  if (v == 0) return "0";  // also turns -0 into 0
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

World MakeWorld(const Scenario& s) {
  World w;
  w.obstacles = s.obstacles;
  w.environment_from = s.obstacles.size();
  if (!s.environment.mesh.empty()) {
    std::vector<Polygon> footprint;
    try {
      w.environment = ImportMesh(s.environment.mesh, EnvironmentImportOptions(s));
      footprint = MeshFootprint(w.environment, EnvironmentFootprintOptions(s));
    } catch (const MeshError& e) {
      throw std::invalid_argument(std::string("environment.mesh: ") + e.what());
    }
    const size_t n = footprint.size();
    const bool appended =
        n <= s.obstacles.size() &&
        std::equal(footprint.begin(), footprint.end(), s.obstacles.end() - static_cast<long>(n));
    if (appended) {
      w.environment_from = s.obstacles.size() - n;
    } else {
      w.obstacles.insert(w.obstacles.end(), footprint.begin(), footprint.end());
    }
  }
  for (size_t i = 0; i < w.obstacles.size(); ++i) {
    try {
      w.parts.push_back(ConvexDecomposition(w.obstacles[i]));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("obstacles[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return w;
}

}  // namespace internal

namespace {

using internal::World;

std::string F(double v) { return internal::MjcfNumber(v); }

std::string F3(double a, double b, double c) { return F(a) + " " + F(b) + " " + F(c); }

// quaternion (w x y z) of a rotation by angle about +z
std::string QuatZ(double angle) {
  return F(std::cos(0.5 * angle)) + " 0 0 " + F(std::sin(0.5 * angle));
}

// a visual-only mesh asset: vertices (m) and faces inline
void WriteMeshAsset(std::ostringstream& assets, const std::string& name,
                    const std::vector<Eigen::Vector3d>& vertices,
                    const std::vector<std::array<int, 3>>& faces) {
  assets << "    <mesh name=\"" << name << "\" vertex=\"";
  for (size_t v = 0; v < vertices.size(); ++v) {
    assets << (v == 0 ? "" : "  ") << F3(vertices[v].x(), vertices[v].y(), vertices[v].z());
  }
  assets << "\" face=\"";
  for (size_t f = 0; f < faces.size(); ++f) {
    assets << (f == 0 ? "" : "  ") << faces[f][0] << " " << faces[f][1] << " " << faces[f][2];
  }
  assets << "\"/>\n";
}

// all parts of a mesh as one vertex and face list, vertices mapped by `map`
template <typename Map>
void Merge(const TriangleMesh& mesh, Map map, std::vector<Eigen::Vector3d>* vertices,
           std::vector<std::array<int, 3>>* faces) {
  for (const TriangleMesh::Part& part : mesh.parts) {
    const int base = static_cast<int>(vertices->size());
    for (const Eigen::Vector3d& v : part.vertices) vertices->push_back(map(v));
    for (const auto& t : part.triangles) faces->push_back({base + t[0], base + t[1], base + t[2]});
  }
}

// a box geom's centre, half sizes and yaw when the polygon is a rectangle
struct Rectangle {
  Eigen::Vector2d center;
  double half_x, half_y, yaw;
};

std::optional<Rectangle> AsRectangle(const Polygon& p) {
  if (p.size() != 4) return std::nullopt;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a = p[(i + 1) % 4] - p[i];
    const Eigen::Vector2d b = p[(i + 2) % 4] - p[(i + 1) % 4];
    if (std::abs(a.dot(b)) > 1e-9 * a.norm() * b.norm()) return std::nullopt;
  }
  const Eigen::Vector2d e0 = p[1] - p[0];
  const Eigen::Vector2d e1 = p[2] - p[1];
  return Rectangle{0.25 * (p[0] + p[1] + p[2] + p[3]), 0.5 * e0.norm(), 0.5 * e1.norm(),
                   std::atan2(e0.y(), e0.x())};
}

// one actuator of the generated model, in XML order
struct Actuator {
  std::string xml;
  double ctrl0;  // command that holds the initial state
};

// writes the body of trailer k (1-based) and, nested in it, the ones behind it
class VehicleWriter {
 public:
  VehicleWriter(const Scenario& s, const MjcfOptions& opt, const VehicleLayout& layout,
                const Eigen::VectorXd& x0)
      : s_(s), opt_(opt), layout_(layout), x0_(x0) {
    ComputeMasses();
  }

  void Write(std::ostringstream& xml) {
    const double mpu = layout_.meters_per_unit;
    const TractorGeometry& tg = s_.vehicle.tractor;
    const BodyLayout& t = layout_.tractor;
    const double r = t.wheel_radius;
    const double heading = x0_[3];
    const double phi = x0_[2];

    xml << "    <body name=\"" << t.body << "\" pos=\""
        << F3(x0_[0] * mpu, x0_[1] * mpu, r - layout_.wheel_sink) << "\" quat=\"" << QuatZ(heading)
        << "\">\n";
    xml << "      <freejoint name=\"" << layout_.free_joint << "\"/>\n";
    const double length = tg.length * mpu;
    const double rear = tg.rear_overhang * mpu;
    WriteChassis(xml, "      ", t.chassis_geom, "tractor", -rear + 0.5 * length, length,
                 tg.width * mpu, r, opt_.tractor_density, !tg.mesh.empty());
    if (!tg.mesh.empty()) {
      WriteVisual(xml, "      ", "tractor_visual", "tractor", tg.mesh, "vehicle.tractor.mesh",
                  -rear, length - rear, tg.width * mpu, r);
    }
    xml << "      <site name=\"" << t.axle_site << "\" size=\"" << F(0.15 * r)
        << "\" rgba=\"1 1 0 1\"/>\n";
    // chase camera: behind and above, looking forward and down by 20 deg
    const double back = 1.5 * length + 0.5 * TrainLength();
    xml << "      <camera name=\"chase\" pos=\"" << F3(-back, 0, 0.6 * back)
        << "\" xyaxes=\"0 -1 0 " << F(std::sin(0.35)) << " 0 " << F(std::cos(0.35)) << "\"/>\n";

    const auto [delta_left, delta_right] = AckermannWheelAngles(t.wheelbase, t.track, phi);
    for (const WheelLayout& w : t.wheels) {
      const bool steered = !w.steer_joint.empty();
      WriteWheel(xml, "      ", w, t, steered ? (w.left ? delta_left : delta_right) : 0.0,
                 !w.drive_actuator.empty());
    }
    if (!layout_.trailers.empty()) WriteTrailer(xml, "      ", 1);
    xml << "    </body>\n";
  }

  const std::vector<Actuator>& actuators() const { return actuators_; }
  // mesh assets of the visual bodies
  std::string assets() const { return assets_.str(); }

 private:
  // overall length of the vehicle, for camera placement (m)
  double TrainLength() const {
    double total = s_.vehicle.tractor.length * layout_.meters_per_unit;
    for (const BodyLayout& b : layout_.trailers) total += b.wheelbase + std::abs(b.hitch_offset);
    return total;
  }

  double ChassisHeight(double radius) const { return opt_.chassis_height_ratio * radius; }
  double WheelHalfWidth(double radius) const { return 0.5 * opt_.wheel_width_ratio * radius; }
  double WheelMass(double radius) const {
    return opt_.wheel_density * 4.0 / 3.0 * kPi * radius * radius * WheelHalfWidth(radius);
  }

  // total mass, for the drive gains
  void ComputeMasses() {
    const double mpu = layout_.meters_per_unit;
    const TractorGeometry& tg = s_.vehicle.tractor;
    const double r = layout_.tractor.wheel_radius;
    total_mass_ = opt_.tractor_density * tg.length * mpu * tg.width * mpu * ChassisHeight(r) +
                  4 * WheelMass(r);
    for (size_t k = 0; k < layout_.trailers.size(); ++k) {
      const BodyLayout& b = layout_.trailers[k];
      total_mass_ += opt_.trailer_density * BodyLength(k) * s_.vehicle.trailers[k].width * mpu *
                         ChassisHeight(b.wheel_radius) +
                     2 * WheelMass(b.wheel_radius);
    }
  }

  // trailer k's (0-based) body length in m, defaulting to reach the hitch
  double BodyLength(size_t k) const {
    const TrailerGeometry& g = s_.vehicle.trailers[k];
    const double units = g.body_length > 0 ? g.body_length : g.length + g.rear_overhang;
    return units * layout_.meters_per_unit;
  }

  // box from `center_x - length/2` to `center_x + length/2`, its bottom half a
  // wheel radius above the ground (the body frame is at axle height r)
  void WriteChassis(std::ostringstream& xml, const std::string& indent, const std::string& name,
                    const std::string& material, double center_x, double length, double width,
                    double r, double density, bool hidden) const {
    const double height = ChassisHeight(r);
    const double bottom = -r + 0.5 * r;
    xml << indent << "<geom name=\"" << name << "\" class=\"vehicle\" type=\"box\" pos=\""
        << F3(center_x, 0, bottom + 0.5 * height) << "\" size=\""
        << F3(0.5 * length, 0.5 * width, 0.5 * height) << "\" material=\"" << material
        << "\" density=\"" << F(density) << "\"" << (hidden ? " group=\"3\"" : "") << "/>\n";
  }

  // a visual-only mesh geom `name` (and asset) from `file`, scaled to the
  // body rectangle x in [x_min, x_max], |y| <= width / 2 (body frame, m),
  // its height scaled by the mean of the two, standing on the ground
  void WriteVisual(std::ostringstream& xml, const std::string& indent, const std::string& name,
                   const std::string& material, const std::string& file, const std::string& key,
                   double x_min, double x_max, double width, double r) {
    TriangleMesh mesh;
    try {
      mesh = ImportMesh(file);
    } catch (const MeshError& e) {
      throw std::invalid_argument(key + ": " + e.what());
    }
    const Eigen::AlignedBox3d box = mesh.Bounds();
    const Eigen::Vector3d size = box.sizes();
    if (!(size.x() > 0 && size.y() > 0)) {
      throw std::invalid_argument(key + ": " + file + ": the mesh has no extent in x or y");
    }
    const Eigen::Vector3d scale((x_max - x_min) / size.x(), width / size.y(),
                                0.5 * ((x_max - x_min) / size.x() + width / size.y()));
    const Eigen::Vector3d offset(x_min, -0.5 * width, -(r - layout_.wheel_sink));
    std::vector<Eigen::Vector3d> vertices;
    std::vector<std::array<int, 3>> faces;
    Merge(
        mesh,
        [&](const Eigen::Vector3d& v) -> Eigen::Vector3d {
          return offset + (v - box.min()).cwiseProduct(scale);
        },
        &vertices, &faces);
    if (vertices.size() < 4) {
      throw std::invalid_argument(key + ": " + file + ": expected at least 4 vertices");
    }
    WriteMeshAsset(assets_, name, vertices, faces);
    xml << indent << "<geom name=\"" << name << "\" type=\"mesh\" mesh=\"" << name
        << "\" contype=\"0\" conaffinity=\"0\" mass=\"0\" material=\"" << material
        << "_visual\"/>\n";
  }

  // a wheel body at w.p_BW, steered by `delta` at the start
  void WriteWheel(std::ostringstream& xml, const std::string& indent, const WheelLayout& w,
                  const BodyLayout& b, double delta, bool driven) {
    const double r = w.radius;
    const double half_width = WheelHalfWidth(r);
    const double mass = WheelMass(r);
    const double inertia_spin = 0.4 * mass * r * r;
    const double inertia_steer = 0.2 * mass * (r * r + half_width * half_width);
    const bool steered = !w.steer_joint.empty();
    xml << indent << "<body name=\"" << w.body << "\" pos=\"" << F3(w.p_BW.x(), w.p_BW.y(), 0)
        << "\"" << (steered && delta != 0 ? " quat=\"" + QuatZ(delta) + "\"" : "") << ">\n";
    if (steered) {
      // critically damped servo on wheel inertia + an equal armature
      const double armature = inertia_steer;
      const double inertia = inertia_steer + armature;
      const double omega = opt_.steer_frequency;
      xml << indent << "  <joint name=\"" << w.steer_joint
          << "\" type=\"hinge\" axis=\"0 0 1\" limited=\"true\" range=\"" << F(-b.steer_range)
          << " " << F(b.steer_range) << "\" ref=\"" << F(delta) << "\" armature=\"" << F(armature)
          << "\" damping=\"" << F(2 * inertia * omega) << "\"/>\n";
      std::ostringstream a;
      a << "    <position name=\"" << w.steer_actuator << "\" joint=\"" << w.steer_joint
        << "\" kp=\"" << F(inertia * omega * omega) << "\" ctrllimited=\"true\" ctrlrange=\""
        << F(-b.steer_range) << " " << F(b.steer_range) << "\"/>\n";
      actuators_.push_back({a.str(), delta});
    }
    double spin_armature = 0;
    if (driven) {
      // drive: the vehicle's inertia reflected to this wheel, shared by the
      // driven wheels; armature a fraction of it; kv for the time constant
      const double reflected = total_mass_ * r * r / 2.0;
      spin_armature = opt_.drive_armature_ratio * reflected;
      const double kv = (reflected + spin_armature + inertia_spin) / opt_.drive_time_constant;
      std::ostringstream a;
      a << "    <velocity name=\"" << w.drive_actuator << "\" joint=\"" << w.spin_joint
        << "\" kv=\"" << F(kv) << "\"/>\n";
      actuators_.push_back({a.str(), 0.0});
    }
    xml << indent << "  <joint name=\"" << w.spin_joint << "\" type=\"hinge\" axis=\"0 1 0\"";
    if (spin_armature > 0) xml << " armature=\"" << F(spin_armature) << "\"";
    xml << "/>\n";
    xml << indent << "  <geom name=\"" << w.body
        << "\" class=\"vehicle\" type=\"ellipsoid\" size=\"" << F3(r, half_width, r)
        << "\" material=\"wheel\" density=\"" << F(opt_.wheel_density) << "\"/>\n";
    xml << indent << "</body>\n";
  }

  // trailer k (1-based) in its predecessor's frame, then trailer k + 1 in it
  void WriteTrailer(std::ostringstream& xml, const std::string& indent, int k) {
    const BodyLayout& b = layout_.trailers[k - 1];
    const BodyLayout& prev = k == 1 ? layout_.tractor : layout_.trailers[k - 2];
    const TrailerGeometry& g = s_.vehicle.trailers[k - 1];
    const double mpu = layout_.meters_per_unit;
    const double theta_prev = x0_[2 + k];
    const double theta = x0_[3 + k];
    const double hitch_angle = theta - theta_prev;  // qpos of hitch<k>

    // hitch a distance d behind the preceding axle; this axle l behind the hitch
    const Eigen::Vector2d p_PH(-b.hitch_offset, 0);
    const Eigen::Vector2d p_PA =
        p_PH - b.wheelbase * Eigen::Vector2d(std::cos(hitch_angle), std::sin(hitch_angle));
    xml << indent << "<body name=\"" << b.body << "\" pos=\""
        << F3(p_PA.x(), p_PA.y(), b.wheel_radius - prev.wheel_radius) << "\" quat=\""
        << QuatZ(hitch_angle) << "\">\n";
    const std::string in = indent + "  ";
    xml << in << "<joint name=\"" << b.hitch_joint << "\" type=\"hinge\" axis=\"0 0 1\" pos=\""
        << F3(b.wheelbase, 0, 0) << "\" ref=\"" << F(hitch_angle) << "\"";
    if (b.hitch_range > 0) {
      xml << " limited=\"true\" range=\"" << F(-b.hitch_range) << " " << F(b.hitch_range) << "\"";
    }
    xml << "/>\n";
    const double body_length = BodyLength(k - 1);
    WriteChassis(xml, in, b.chassis_geom, "trailer", -g.rear_overhang * mpu + 0.5 * body_length,
                 body_length, g.width * mpu, b.wheel_radius, opt_.trailer_density, !g.mesh.empty());
    if (!g.mesh.empty()) {
      WriteVisual(xml, in, b.body + "_visual", "trailer", g.mesh,
                  "vehicle.trailers[" + std::to_string(k - 1) + "].mesh", -g.rear_overhang * mpu,
                  body_length - g.rear_overhang * mpu, g.width * mpu, b.wheel_radius);
    }
    xml << in << "<site name=\"" << b.axle_site << "\" size=\"" << F(0.15 * b.wheel_radius)
        << "\" rgba=\"1 1 0 1\"/>\n";
    xml << in << "<site name=\"" << b.hitch_site << "\" pos=\"" << F3(b.wheelbase, 0, 0)
        << "\" size=\"" << F(0.15 * b.wheel_radius) << "\" rgba=\"0 1 1 1\"/>\n";

    // steerable: both wheels start at the state's wheel angle alpha
    double alpha = 0;
    if (b.steerable) {
      int index = 4 + s_.vehicle.num_trailers();
      for (int j = 0; j < k - 1; ++j) index += s_.vehicle.trailers[j].steerable ? 1 : 0;
      alpha = x0_[index];
    }
    for (const WheelLayout& w : b.wheels) WriteWheel(xml, in, w, b, alpha, false);
    if (k < static_cast<int>(layout_.trailers.size())) WriteTrailer(xml, in, k + 1);
    xml << indent << "</body>\n";
  }

  const Scenario& s_;
  const MjcfOptions& opt_;
  const VehicleLayout& layout_;
  const Eigen::VectorXd& x0_;
  double total_mass_ = 0;
  std::vector<Actuator> actuators_;
  std::ostringstream assets_;
};

// one static geom per convex part, extruded from z = 0 to `height`
// (the environment mesh's footprint: hidden, in geom group 3, the mesh
// itself shown as a visual-only geom "environment")
void WriteObstacles(const World& world, const VehicleLayout& layout, double height,
                    std::ostringstream& assets, std::ostringstream& bodies) {
  const double mpu = layout.meters_per_unit;
  const std::vector<std::vector<Polygon>>& parts = world.parts;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string group = i >= world.environment_from ? " group=\"3\"" : "";
    for (size_t j = 0; j < parts[i].size(); ++j) {
      const std::string& name = layout.obstacle_geoms[i][j];
      const Polygon& part = parts[i][j];
      if (const std::optional<Rectangle> box = AsRectangle(part)) {
        bodies << "    <geom name=\"" << name << "\" class=\"static\" type=\"box\" pos=\""
               << F3(box->center.x() * mpu, box->center.y() * mpu, 0.5 * height) << "\" quat=\""
               << QuatZ(box->yaw) << "\" size=\""
               << F3(box->half_x * mpu, box->half_y * mpu, 0.5 * height) << "\"" << group << "/>\n";
        continue;
      }
      assets << "    <mesh name=\"" << name << "\" vertex=\"";
      for (size_t v = 0; v < part.size(); ++v) {
        for (const double z : {0.0, height}) {
          assets << (v == 0 && z == 0 ? "" : "  ") << F3(part[v].x() * mpu, part[v].y() * mpu, z);
        }
      }
      assets << "\"/>\n";
      bodies << "    <geom name=\"" << name << "\" class=\"static\" type=\"mesh\" mesh=\"" << name
             << "\"" << group << "/>\n";
    }
  }
  if (world.environment.parts.empty()) return;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  Merge(
      world.environment, [mpu](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v * mpu; },
      &vertices, &faces);
  if (vertices.size() < 4) return;  // a single triangle: nothing to show
  WriteMeshAsset(assets, "environment", vertices, faces);
  bodies << "    <geom name=\"environment\" type=\"mesh\" mesh=\"environment\" contype=\"0\""
            " conaffinity=\"0\" material=\"obstacle\"/>\n";
}

// x0 must be a finite state of the scenario's vehicle
void CheckInitialState(const Scenario& s, const Eigen::VectorXd& x0) {
  const int n = s.vehicle.num_states();
  if (x0.size() != n) {
    throw std::invalid_argument("initial state: expected " + std::to_string(n) +
                                " components (x, y, steering, heading, trailer headings, "
                                "trailer wheel angles), got " +
                                std::to_string(x0.size()));
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x0[i])) {
      throw std::invalid_argument("initial state: component " + std::to_string(i) +
                                  " is not finite");
    }
  }
}

// the simulation's timestep and friction must be positive
void CheckSimulation(const Scenario& s) {
  const double timestep = s.simulation.timestep;
  if (!(timestep > 0) || !std::isfinite(timestep)) {
    throw std::invalid_argument("simulation.timestep: expected a positive number, got " +
                                F(timestep));
  }
  if (!(s.simulation.friction > 0) || !std::isfinite(s.simulation.friction)) {
    throw std::invalid_argument("simulation.friction: expected a positive number, got " +
                                F(s.simulation.friction));
  }
}

// the scene's extent (m), for the statistic, the ground plane and the top camera
struct Scene {
  Eigen::Vector2d center;
  Eigen::Vector2d ground_half;  // half size of the ground plane
  double extent;                // largest half size of the scene
};

// obstacles, start, goal, and the vehicle around them
Scene MakeScene(const Scenario& s, const Eigen::VectorXd& x0, const World& world,
                const VehicleLayout& layout) {
  const double mpu = layout.meters_per_unit;
  Eigen::AlignedBox2d scene;
  scene.extend(Eigen::Vector2d(x0[0], x0[1]) * mpu);
  if (s.goal.size() >= 2) scene.extend(Eigen::Vector2d(s.goal[0], s.goal[1]) * mpu);
  for (const Polygon& p : world.obstacles) {
    for (const Eigen::Vector2d& v : p) scene.extend(v * mpu);
  }
  double reach = s.vehicle.tractor.length * mpu;
  for (const BodyLayout& b : layout.trailers) reach += b.wheelbase + std::abs(b.hitch_offset);
  const Eigen::Vector2d half = 0.5 * scene.sizes() + Eigen::Vector2d::Constant(reach);
  return {scene.center(), half + Eigen::Vector2d::Constant(3.0), half.maxCoeff()};
}

// the opening tags: compiler, options, visual quality and statistic
void WriteHeader(const Scenario& s, const Scene& scene, std::ostringstream& xml) {
  xml << "<!-- generated by pathwarp from scenario '" << s.name << "'; SI units -->\n";
  xml << "<mujoco model=\"pathwarp " << s.name << "\">\n";
  xml << "  <compiler angle=\"radian\" inertiafromgeom=\"true\"/>\n";
  xml << "  <option timestep=\"" << F(s.simulation.timestep)
      << "\" integrator=\"Euler\" solver=\"Newton\" cone=\"elliptic\" iterations=\"50\""
         " tolerance=\"1e-10\"/>\n";
  xml << "  <visual>\n"
         "    <global offwidth=\"1920\" offheight=\"1080\"/>\n"
         "    <quality shadowsize=\"4096\"/>\n"
         "    <headlight ambient=\"0.25 0.25 0.25\" diffuse=\"0.35 0.35 0.35\""
         " specular=\"0.05 0.05 0.05\"/>\n"
         "  </visual>\n";
  xml << "  <statistic center=\"" << F3(scene.center.x(), scene.center.y(), 0) << "\" extent=\""
      << F(scene.extent) << "\"/>\n";
}

// contact defaults: friction mu and the soft contact's time constant
void WriteDefaults(double mu, double time_constant, std::ostringstream& xml) {
  // vehicle geoms (contype 2) touch the ground and obstacles (contype 1),
  // never each other; static geoms never touch each other either
  xml << "  <default>\n"
      << "    <geom friction=\"" << F3(mu, 0.005, 0.0001) << "\" solref=\"" << F(time_constant)
      << " 1\" solimp=\"0.9 0.95 0.001\" condim=\"3\"/>\n"
      << "    <default class=\"vehicle\">\n"
         "      <geom contype=\"2\" conaffinity=\"1\"/>\n"
         "    </default>\n"
         "    <default class=\"static\">\n"
         "      <geom contype=\"1\" conaffinity=\"2\" material=\"obstacle\"/>\n"
         "    </default>\n"
         "  </default>\n";
}

// textures and materials, then the meshes `mesh_xml`
void WriteAssets(const std::string& mesh_xml, std::ostringstream& xml) {
  xml << "  <asset>\n"
         "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.55 0.70 0.88\""
         " rgb2=\"0.95 0.96 0.98\" width=\"64\" height=\"64\"/>\n"
         "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.82 0.82 0.80\""
         " rgb2=\"0.66 0.68 0.70\" width=\"512\" height=\"512\" mark=\"edge\""
         " markrgb=\"0.5 0.5 0.5\"/>\n"
         "    <material name=\"grid\" texture=\"grid\" texrepeat=\"2 2\" texuniform=\"true\""
         " reflectance=\"0.05\"/>\n"
         // chassis half translucent: the wheels sit inside the body box
         "    <material name=\"tractor\" rgba=\"0.85 0.33 0.18 0.5\" specular=\"0.2\""
         " shininess=\"0.3\"/>\n"
         "    <material name=\"trailer\" rgba=\"0.20 0.45 0.80 0.5\" specular=\"0.2\""
         " shininess=\"0.3\"/>\n"
         "    <material name=\"tractor_visual\" rgba=\"0.85 0.33 0.18 1\" specular=\"0.2\""
         " shininess=\"0.3\"/>\n"
         "    <material name=\"trailer_visual\" rgba=\"0.20 0.45 0.80 1\" specular=\"0.2\""
         " shininess=\"0.3\"/>\n"
         "    <material name=\"wheel\" rgba=\"0.03 0.03 0.03 1\" specular=\"0.1\"/>\n"
         "    <material name=\"obstacle\" rgba=\"0.70 0.62 0.48 1\" specular=\"0.1\"/>\n"
      << mesh_xml << "  </asset>\n";
}

// light, ground, top camera, then the obstacles' and vehicle's `bodies_xml`
void WriteWorldBody(const Scene& scene, const VehicleLayout& layout, const std::string& bodies_xml,
                    std::ostringstream& xml) {
  const Eigen::Vector2d& center = scene.center;
  const double camera_height = 1.1 * scene.extent / std::tan(22.5 * kPi / 180);
  xml << "  <worldbody>\n"
      << "    <light name=\"sun\" directional=\"true\" pos=\"" << F3(center.x(), center.y(), 10)
      << "\" dir=\"0.3 0.2 -1\" diffuse=\"0.55 0.55 0.55\" specular=\"0.2 0.2 0.2\""
         " castshadow=\"true\"/>\n"
      << "    <geom name=\"" << layout.ground_geom << "\" class=\"static\" type=\"plane\" pos=\""
      << F3(center.x(), center.y(), 0) << "\" size=\""
      << F3(scene.ground_half.x(), scene.ground_half.y(), 0.25) << "\" material=\"grid\"/>\n"
      << "    <camera name=\"top\" pos=\"" << F3(center.x(), center.y(), camera_height)
      << "\" xyaxes=\"1 0 0 0 1 0\"/>\n"
      << bodies_xml << "  </worldbody>\n";
}

// the actuators, and the start keyframe with the commands that hold the start
void WriteActuators(const std::vector<Actuator>& actuators, const VehicleLayout& layout,
                    std::ostringstream& xml) {
  xml << "  <actuator>\n";
  std::string ctrl0;
  for (const Actuator& a : actuators) {
    xml << a.xml;
    if (!ctrl0.empty()) ctrl0 += ' ';
    ctrl0 += F(a.ctrl0);
  }
  xml << "  </actuator>\n";
  xml << "  <keyframe>\n"
      << "    <key name=\"" << layout.start_key << "\" ctrl=\"" << ctrl0 << "\"/>\n"
      << "  </keyframe>\n";
}

}  // namespace

bool MjcfOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!(steering_margin >= 0) || !std::isfinite(steering_margin)) {
    return fail("steering_margin: expected >= 0, got " + F(steering_margin));
  }
  if (!(hitch_margin >= 0) || !std::isfinite(hitch_margin)) {
    return fail("hitch_margin: expected >= 0, got " + F(hitch_margin));
  }
  if (!positive(unlimited_steering_range)) {
    return fail("unlimited_steering_range: expected > 0, got " + F(unlimited_steering_range));
  }
  const std::pair<const char*, double> positives[] = {
      {"obstacle_height", obstacle_height},
      {"contact_time_constant", contact_time_constant},
      {"chassis_height_ratio", chassis_height_ratio},
      {"wheel_width_ratio", wheel_width_ratio},
      {"tractor_density", tractor_density},
      {"trailer_density", trailer_density},
      {"wheel_density", wheel_density},
      {"drive_time_constant", drive_time_constant},
      {"steer_frequency", steer_frequency}};
  for (const auto& [name, value] : positives) {
    if (!positive(value)) return fail(std::string(name) + ": expected > 0, got " + F(value));
  }
  if (!(drive_armature_ratio >= 0) || !std::isfinite(drive_armature_ratio)) {
    return fail("drive_armature_ratio: expected >= 0, got " + F(drive_armature_ratio));
  }
  if (error) error->clear();
  return true;
}

std::string BuildMjcf(const Scenario& s, const MjcfOptions& opt) {
  return BuildMjcf(s, s.start, opt);
}

std::string BuildMjcf(const Scenario& s, const Eigen::VectorXd& x0, const MjcfOptions& opt) {
  const World world = internal::MakeWorld(s);
  const VehicleLayout layout = internal::BuildLayout(s, opt, world);
  CheckInitialState(s, x0);
  CheckSimulation(s);
  const Scene scene = MakeScene(s, x0, world, layout);

  // the bodies first: their assets go into the asset section
  VehicleWriter vehicle(s, opt, layout, x0);
  std::ostringstream vehicle_xml;
  vehicle.Write(vehicle_xml);
  std::ostringstream mesh_xml;
  std::ostringstream obstacle_xml;
  WriteObstacles(world, layout, opt.obstacle_height, mesh_xml, obstacle_xml);
  mesh_xml << vehicle.assets();

  std::ostringstream xml;
  WriteHeader(s, scene, xml);
  WriteDefaults(s.simulation.friction, layout.contact_time_constant, xml);
  WriteAssets(mesh_xml.str(), xml);
  WriteWorldBody(scene, layout, obstacle_xml.str() + vehicle_xml.str(), xml);
  WriteActuators(vehicle.actuators(), layout, xml);
  xml << "</mujoco>\n";
  return xml.str();
}

}  // namespace pathwarp
