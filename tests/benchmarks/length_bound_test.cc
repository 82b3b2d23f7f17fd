// PathLengthBound (length_bound.h) is a lower bound: on random paths of every
// vehicle kind (car, one trailer hitched behind or in front of the axle, two
// trailers, steerable trailers), within the envelope of their own measured
// peaks, the tractor's measured length is never below it; where a path makes
// one of the arguments exact (driving straight, a circle at the steering
// limit) the bound comes within a fraction of the length.
#include "length_bound.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp::bench {
namespace {

VehicleGeometry Vehicle(std::vector<TrailerGeometry> trailers) {
  VehicleGeometry v;
  v.tractor.wheelbase = 3;
  v.tractor.length = 4.5;
  v.tractor.width = 2;
  v.trailers = std::move(trailers);
  return v;
}

TrailerGeometry Trailer(double hitch_offset, double length, bool steerable = false) {
  TrailerGeometry t;
  t.hitch_offset = hitch_offset;
  t.length = length;
  t.width = 2;
  t.body_length = length;
  t.steerable = steerable;
  return t;
}

struct Kind {
  std::string name;
  VehicleGeometry vehicle;
};

std::vector<Kind> Kinds() {
  return {
      {"car", Vehicle({})},
      {"trailer behind the axle", Vehicle({Trailer(1.0, 5)})},
      {"trailer in front of the axle", Vehicle({Trailer(-0.8, 4)})},
      {"long hitch", Vehicle({Trailer(2.5, 2)})},
      {"two trailers", Vehicle({Trailer(0.8, 4), Trailer(3.0, 2.5)})},
      {"steerable trailer", Vehicle({Trailer(1.0, 5, true)})},
      {"steerable then plain", Vehicle({Trailer(1.0, 4, true), Trailer(1.5, 3)})},
  };
}

Scenario ScenarioOf(const VehicleGeometry& v, const Eigen::VectorXd& start) {
  Scenario s;
  s.name = "bound";
  s.vehicle = v;
  s.start = start;
  s.goal = start;
  return s;
}

// random inputs (Fourier coefficients, 3 harmonics) from a random start;
// paths that approach a singular angle are left out by the caller
TEST(PathLengthBound, IsBelowTheLengthOfRandomPaths) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const Kind& kind : Kinds()) {
    const TractorTrailerModel model(kind.vehicle);
    const int n = model.num_states(), m = model.num_inputs();
    int checked = 0;
    std::map<std::string, double> tightest;  // per argument: the largest bound / length seen
    for (int trial = 0; trial < 400; ++trial) {
      Eigen::VectorXd start = Eigen::VectorXd::Zero(n);
      start[0] = 10 * u(rng);
      start[1] = 10 * u(rng);
      start[TractorTrailerModel::kSteering] = 0.4 * u(rng);
      start[TractorTrailerModel::kHeading] = M_PI * u(rng);
      for (int k = 1; k <= model.num_trailers(); ++k) {
        start[model.heading_index(k)] = start[model.heading_index(k - 1)] + 0.5 * u(rng);
        if (model.trailer_steering_index(k) >= 0)
          start[model.trailer_steering_index(k)] = 0.3 * u(rng);
      }
      // short paths make the straight-line arguments nearly tight, long ones
      // turn far
      const double scale = trial % 2 == 0 ? 2 : 15;
      Eigen::MatrixXd c(m, 7);
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < 7; ++j) c(i, j) = (i == 0 ? scale : 0.6) * u(rng) / (1 + j / 2);
      const Scenario s = ScenarioOf(kind.vehicle, start);
      const PathTrace t = TracePath(s, c, 2001);
      if (!t.end.allFinite() || t.peaks.steering > 1.3 || t.peaks.jackknife > 1.4 ||
          t.peaks.trailer_steering > 1.3)
        continue;
      const LengthBound b = PathLengthBound(kind.vehicle, start, t.end, t.peaks);
      ++checked;
      for (const LengthBound::Argument& a : b.arguments) {
        // the chords are shorter than the arcs by a relative (h kappa)^2 / 24,
        // far below this
        ASSERT_LE(a.length, t.length * (1 + 1e-6))
            << kind.name << ", trial " << trial << ": the bound by " << a.name << " is " << a.length
            << ", the path " << t.length;
        ASSERT_LE(a.length, b.length);
        tightest[a.name] = std::max(tightest[a.name], a.length / t.length);
      }
    }
    EXPECT_GE(checked, 200) << kind.name;
    std::printf("%s: %d paths; the largest bound / length:", kind.name.c_str(), checked);
    for (const auto& [name, ratio] : tightest) std::printf(" %s %.3f", name.c_str(), ratio);
    std::printf("\n");
  }
}

// The lemma under every argument, at random states within an envelope (each
// angle at its limit a third of the time) and random inputs: trailer k's
// hitch speed |V_k|, its speed s_k = sqrt(|P_k'|^2 + l_k^2 w_k^2) and its
// axle path's curvature stay within TrailerSpeeds() times the tractor's
// speed, and come close to the factors (they are not needlessly loose).
TEST(PathLengthBound, SpeedFactorsBoundEveryState) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  AngleEnvelope wide, narrow;  // narrow: the second trailer's curvature is bounded too
  wide.steering = 0.5;
  wide.jackknife = 0.9;
  wide.trailer_steering = 0.5;
  narrow.steering = narrow.jackknife = 0.4;
  narrow.trailer_steering = 0.3;
  for (const AngleEnvelope& e : {wide, narrow}) {
    auto angle = [&](double limit) {
      const double r = u(rng);
      return std::abs(r) > 2.0 / 3 ? std::copysign(limit, r) : 1.5 * r * limit;
    };
    for (const Kind& kind : Kinds()) {
      const TractorTrailerModel model(kind.vehicle);
      const int n = model.num_states(), m = model.num_inputs();
      const std::vector<TrailerSpeedFactors> f = TrailerSpeeds(kind.vehicle, e);
      ASSERT_EQ(static_cast<int>(f.size()), model.num_trailers()) << kind.name;
      std::vector<double> hitch_ratio(f.size()), speed_ratio(f.size()), curvature_ratio(f.size());
      Eigen::Matrix2Xd dp(2, n);
      for (int trial = 0; trial < 20000; ++trial) {
        Eigen::VectorXd x = Eigen::VectorXd::Zero(n), xdot(n), in(m);
        x[0] = u(rng);
        x[1] = u(rng);
        x[TractorTrailerModel::kSteering] = angle(e.steering);
        x[TractorTrailerModel::kHeading] = M_PI * u(rng);
        for (int k = 1; k <= model.num_trailers(); ++k) {
          x[model.heading_index(k)] = x[model.heading_index(k - 1)] - angle(e.jackknife);
          if (model.trailer_steering_index(k) >= 0)
            x[model.trailer_steering_index(k)] = angle(e.trailer_steering);
        }
        for (int i = 0; i < m; ++i) in[i] = u(rng);
        model.Evaluate(x, in, xdot, nullptr, nullptr);
        const double v0 = xdot.head<2>().norm();
        Eigen::Vector2d prev_velocity = xdot.head<2>();  // P'_{k-1}
        double prev_rate = xdot[TractorTrailerModel::kHeading];
        for (int k = 1; k <= model.num_trailers(); ++k) {
          const TrailerGeometry& t = kind.vehicle.trailers[k - 1];
          const double prev_heading = x[model.heading_index(k - 1)];
          const Eigen::Vector2d n_prev(-std::sin(prev_heading), std::cos(prev_heading));
          const Eigen::Vector2d hitch = prev_velocity - t.hitch_offset * prev_rate * n_prev;
          model.BodyPoseJacobian(x, k, dp);
          const Eigen::Vector2d velocity = dp * xdot;
          const double rate = xdot[model.heading_index(k)];
          const double speed = std::hypot(velocity.norm(), t.length * rate);
          const TrailerSpeedFactors& fk = f[k - 1];
          ASSERT_LE(hitch.norm(), fk.hitch * v0 * (1 + 1e-12) + 1e-12) << kind.name << " " << k;
          ASSERT_LE(speed, fk.speed * v0 * (1 + 1e-12) + 1e-12) << kind.name << " " << k;
          hitch_ratio[k - 1] = std::max(hitch_ratio[k - 1], hitch.norm() / (fk.hitch * v0));
          speed_ratio[k - 1] = std::max(speed_ratio[k - 1], speed / (fk.speed * v0));
          if (std::isfinite(fk.curvature) && velocity.norm() > 1e-9) {
            const double curvature = std::abs(rate) / velocity.norm();
            ASSERT_LE(curvature, fk.curvature * (1 + 1e-9)) << kind.name << " " << k;
            curvature_ratio[k - 1] = std::max(curvature_ratio[k - 1], curvature / fk.curvature);
          }
          prev_velocity = velocity;
          prev_rate = rate;
        }
      }
      for (size_t k = 0; k < f.size(); ++k) {
        std::printf(
            "jackknife %.1f, %s, trailer %zu: largest |V| / bound %.3f, s / bound %.3f, "
            "curvature / bound %.3f\n",
            e.jackknife, kind.name.c_str(), k + 1, hitch_ratio[k], speed_ratio[k],
            curvature_ratio[k]);
      }
      // the first trailer's factors are attained (at the envelope's corners)
      if (!f.empty()) {
        EXPECT_GT(hitch_ratio[0], 0.99) << kind.name;
        EXPECT_GT(speed_ratio[0], 0.99) << kind.name;
        if (std::isfinite(f[0].curvature)) {
          EXPECT_GT(curvature_ratio[0], 0.99) << kind.name;
        }
      }
    }
  }
}

// driving straight ahead with a trailer in line: within the envelope of that
// path (no steering, no hitch angle) every argument is exact; within a wider
// one each stays below the length
TEST(PathLengthBound, IsExactForAStraightPath) {
  const VehicleGeometry v = Vehicle({Trailer(1.0, 5)});
  Eigen::VectorXd start = Eigen::VectorXd::Zero(4 + 1);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 3);
  c(0, 0) = 12;  // constant speed, no steering: 12 units straight ahead
  const PathTrace t = TracePath(ScenarioOf(v, start), c, 1001);
  EXPECT_NEAR(t.length, 12, 1e-9);
  EXPECT_EQ(t.peaks.steering, 0);
  EXPECT_EQ(t.peaks.jackknife, 0);
  const LengthBound exact = PathLengthBound(v, start, t.end, t.peaks);
  ASSERT_EQ(exact.arguments.size(), 3u);  // tractor, trailer 1 pose, trailer 1 path
  for (const LengthBound::Argument& a : exact.arguments) EXPECT_NEAR(a.length, 12, 1e-9) << a.name;
  AngleEnvelope wide;
  wide.steering = 0.5;
  wide.jackknife = 0.5;
  const LengthBound below = PathLengthBound(v, start, t.end, wide);
  ASSERT_EQ(below.arguments.size(), 3u);
  EXPECT_NEAR(below.arguments[0].length, 12, 1e-9);  // the tractor's: straight is shortest
  for (const LengthBound::Argument& a : below.arguments) EXPECT_LE(a.length, 12 + 1e-9) << a.name;
  EXPECT_LT(below.arguments[1].length, 12);  // the hitch may move faster than the tractor
}

// a quarter circle of the tractor at the steering limit: the Reeds-Shepp
// argument is exact
TEST(PathLengthBound, IsExactForATurnAtTheSteeringLimit) {
  const VehicleGeometry v = Vehicle({});
  Eigen::VectorXd start = Eigen::VectorXd::Zero(4);
  const double phi = 0.5;
  start[TractorTrailerModel::kSteering] = phi;
  const double radius = v.tractor.wheelbase / std::tan(phi);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 3);
  c(0, 0) = radius * M_PI / 2 / std::cos(phi);  // front-wheel speed: rear-axle speed / cos(phi)
  const PathTrace t = TracePath(ScenarioOf(v, start), c, 1001);
  AngleEnvelope e;
  e.steering = phi;
  const LengthBound b = PathLengthBound(v, start, t.end, e);
  EXPECT_NEAR(t.length, radius * M_PI / 2, 1e-5 * radius);
  EXPECT_NEAR(b.length, t.length, 1e-5 * radius);
  EXPECT_EQ(b.by, "tractor");
}

TEST(PathLengthBound, RejectsStatesOfTheWrongSizeAndBadEnvelopes) {
  const VehicleGeometry v = Vehicle({Trailer(1.0, 5)});
  EXPECT_THROW(PathLengthBound(v, Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(5), {}),
               std::invalid_argument);
  Eigen::VectorXd nan = Eigen::VectorXd::Zero(5);
  nan[0] = NAN;
  EXPECT_THROW(PathLengthBound(v, Eigen::VectorXd::Zero(5), nan, {}), std::invalid_argument);
  // an envelope angle below zero (or NaN) would shrink the bound's angles
  AngleEnvelope negative;
  negative.jackknife = -0.1;
  EXPECT_THROW(PathLengthBound(v, Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(5), negative),
               std::invalid_argument);
  negative.jackknife = NAN;
  EXPECT_THROW(TrailerSpeeds(v, negative), std::invalid_argument);
}

}  // namespace
}  // namespace pathwarp::bench
