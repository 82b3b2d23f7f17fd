#include "length_bound.h"

#include <algorithm>
#include <stdexcept>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/reeds_shepp.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp::bench {
namespace {

// past this an angle's tangent bounds nothing useful (and the model is singular at 90 degrees)
constexpr double kMaxAngle = 1.5;

// the shortest path between two poses with curvature at most kappa (>= 0):
// the Reeds-Shepp distance, or the straight distance where kappa is (nearly)
// zero or infinite and the radius would be infinite or zero (a lower bound
// still)
double ShortestLength(const Pose2& a, const Pose2& b, double kappa) {
  return kappa > 1e-9 && std::isfinite(kappa) ? ReedsSheppDistance(a, b, 1 / kappa)
                                              : std::hypot(b.x - a.x, b.y - a.y);
}

void CheckEnvelope(const AngleEnvelope& e) {
  for (const auto& [name, angle] : {std::pair<const char*, double>{"steering", e.steering},
                                    {"jackknife", e.jackknife},
                                    {"trailer_steering", e.trailer_steering}}) {
    if (!(angle >= 0))  // NaN too; INFINITY is allowed
      throw std::invalid_argument(std::string("AngleEnvelope.") + name +
                                  ": expected an angle >= 0 or INFINITY, got " +
                                  std::to_string(angle));
  }
}

}  // namespace

std::vector<TrailerSpeedFactors> TrailerSpeeds(const VehicleGeometry& vehicle,
                                               const AngleEnvelope& envelope) {
  CheckEnvelope(envelope);
  std::vector<TrailerSpeedFactors> out;
  if (!(envelope.steering < kMaxAngle) || vehicle.trailers.empty()) return out;
  const double kappa0 = std::tan(envelope.steering) / vehicle.tractor.wheelbase;
  double hitch = std::hypot(1.0, vehicle.trailers[0].hitch_offset * kappa0);
  double kappa = kappa0;  // curvature bound of the preceding body's axle path (inf: none)
  for (size_t k = 0; k < vehicle.trailers.size(); ++k) {
    const TrailerGeometry& t = vehicle.trailers[k];
    TrailerSpeedFactors f;
    f.hitch = hitch;
    f.speed = hitch;
    if (t.steerable) {
      if (!(envelope.trailer_steering < kMaxAngle)) break;
      const double tan_a = std::tan(envelope.trailer_steering);
      f.speed = hitch * std::sqrt(1 + tan_a * tan_a + tan_a * std::hypot(1.0, tan_a));
      kappa = INFINITY;
    } else if (std::isfinite(kappa)) {
      const double psi = envelope.jackknife + std::atan(std::abs(t.hitch_offset) * kappa);
      kappa = psi < kMaxAngle ? std::tan(psi) / t.length : INFINITY;
    }
    f.curvature = kappa;
    out.push_back(f);
    if (k + 1 < vehicle.trailers.size()) {
      const double ratio = std::abs(vehicle.trailers[k + 1].hitch_offset) / t.length;
      hitch = f.speed * (t.steerable ? std::hypot(1.0, ratio) : std::max(1.0, ratio));
    }
  }
  return out;
}

LengthBound PathLengthBound(const VehicleGeometry& vehicle, const Eigen::VectorXd& from,
                            const Eigen::VectorXd& to, const AngleEnvelope& envelope) {
  const TractorTrailerModel model(vehicle);
  if (from.size() != model.num_states() || to.size() != model.num_states() || !from.allFinite() ||
      !to.allFinite())
    throw std::invalid_argument("PathLengthBound: states of the wrong size or not finite");
  CheckEnvelope(envelope);
  auto pose = [&](const Eigen::VectorXd& x, int body) {
    Eigen::Vector2d p;
    double h = 0;
    model.BodyPose(x, body, &p, &h);
    return Pose2{p.x(), p.y(), h};
  };
  LengthBound r;
  auto consider = [&](double length, const std::string& by) {
    r.arguments.push_back({by, length});
    if (length > r.length) {
      r.length = length;
      r.by = by;
    }
  };
  const Pose2 a0 = pose(from, 0), b0 = pose(to, 0);
  // curvature bound of the tractor's rear-axle path (inf: none)
  const double kappa0 = envelope.steering < kMaxAngle
                            ? std::tan(envelope.steering) / vehicle.tractor.wheelbase
                            : INFINITY;
  r.tractor = ShortestLength(a0, b0, kappa0);
  r.by = "tractor";
  consider(r.tractor, "tractor");
  const std::vector<TrailerSpeedFactors> f = TrailerSpeeds(vehicle, envelope);
  for (int k = 1; k <= static_cast<int>(f.size()); ++k) {
    const TrailerGeometry& t = vehicle.trailers[k - 1];
    const std::string name = "trailer " + std::to_string(k);
    const Pose2 a = pose(from, k), b = pose(to, k);
    const double heading_change = std::abs(WrapAngle(b.heading - a.heading));
    consider(
        std::hypot(std::hypot(b.x - a.x, b.y - a.y), t.length * heading_change) / f[k - 1].speed,
        name + " pose");
    // |P_k'| <= |V_k| for an unsteered trailer, the one kind with a curvature bound
    if (std::isfinite(f[k - 1].curvature))
      consider(ShortestLength(a, b, f[k - 1].curvature) / f[k - 1].hitch, name + " path");
  }
  return r;
}

PathTrace TracePath(const Scenario& scenario, const Eigen::MatrixXd& coefficients, int points) {
  const TractorTrailerModel model(scenario.vehicle);
  const PathIntegrator integ(model, static_cast<int>(coefficients.cols() - 1) / 2, points, 1);
  PathData d = integ.CreateData(false);
  integ.Integrate(scenario.start, StackedCoefficients(coefficients), &d);
  PathTrace t;
  t.peaks.steering = t.peaks.jackknife = t.peaks.trailer_steering = 0;
  for (int j = 0; j < d.states.cols(); ++j) {
    if (j > 0) t.length += (d.states.block<2, 1>(0, j) - d.states.block<2, 1>(0, j - 1)).norm();
    t.peaks.steering =
        std::max(t.peaks.steering, std::abs(d.states(TractorTrailerModel::kSteering, j)));
    for (int k = 1; k <= model.num_trailers(); ++k) {
      t.peaks.jackknife =
          std::max(t.peaks.jackknife, std::abs(WrapAngle(d.states(model.heading_index(k - 1), j) -
                                                         d.states(model.heading_index(k), j))));
      if (model.trailer_steering_index(k) >= 0)
        t.peaks.trailer_steering = std::max(t.peaks.trailer_steering,
                                            std::abs(d.states(model.trailer_steering_index(k), j)));
    }
  }
  t.end = d.states.col(d.states.cols() - 1);
  return t;
}

}  // namespace pathwarp::bench
