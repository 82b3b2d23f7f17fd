// The optimization stage's envelope (path_envelope.h): the gradient of every
// angle it holds matches central finite differences, the caps follow the
// scenario's limits and the vehicle's ranges, and the tests against the caps
// find what exceeds them.
#include "pathwarp/planner/path_envelope.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "pathwarp/planner/jacobian_checker.h"
#include "planner/optimizer_fixtures.h"
#include "planner/test_scenarios.h"

namespace pathwarp {
namespace {

using testing::Deg;
using testing::GuessWithNoise;
using testing::PaperDockFree;

// the paper's tractor-trailer with its trailer's wheels steered: the
// envelope then holds all three kinds of angle (steering, hitch, wheels)
Scenario SteerableDock() {
  Scenario s = PaperDockFree();
  s.vehicle.trailers[0].steerable = true;
  s.start = Eigen::VectorXd::Zero(6);
  s.goal.conservativeResize(6);
  s.goal[5] = 0;
  s.planner.harmonics = 8;
  return s;
}

TEST(PathEnvelopeTest, GradientOfEveryAngleMatchesFiniteDifferences) {
  const Scenario s = SteerableDock();
  const TractorTrailerModel model(s.vehicle);
  const PathIntegrator integ(model, s.planner.harmonics, s.planner.path_points, 2);
  const Eigen::VectorXd lambda = GuessWithNoise(s, integ, 0.5);
  PathData path = integ.CreateData(/*sensitivity=*/true);
  integ.IntegrateWithSensitivity(s.start, lambda, &path);
  ASSERT_EQ(NumEnvelopeAngles(model), 3);
  const int N = integ.path_points();
  for (int i = 0; i < NumEnvelopeAngles(model); ++i) {
    for (int j : {1, N / 3, N / 2, N - 1}) {
      SCOPED_TRACE("angle " + std::to_string(i) + " at path point " + std::to_string(j));
      const Eigen::VectorXd g = EnvelopeGradient(model, path, i, j);
      ASSERT_GT(g.norm(), 1e-6);  // the angle moves with the coefficients there
      auto fn = [&](const Eigen::VectorXd& x) {
        PathData d = integ.CreateData(/*sensitivity=*/false);
        integ.Integrate(s.start, x, &d);
        return Eigen::VectorXd::Constant(1, EnvelopeAngle(model, d.states, i, j));
      };
      JacobianCheckOptions o;
      o.step = 1e-6;
      o.tolerance = 1e-5;
      const JacobianCheckResult r = CheckJacobian(fn, lambda, g.transpose(), o);
      EXPECT_TRUE(r.ok) << r.message;
    }
  }
}

TEST(PathEnvelopeTest, AnglesArePeaksOfSteeringHitchAndWheels) {
  const Scenario s = SteerableDock();
  const TractorTrailerModel model(s.vehicle);
  Eigen::MatrixXd states = Eigen::MatrixXd::Zero(model.num_states(), 3);
  states(TractorTrailerModel::kSteering, 1) = -0.4;
  states(model.heading_index(0), 2) = 0.5;  // hitch angle 0.5 - 0.2
  states(model.heading_index(1), 2) = 0.2;
  states(model.trailer_steering_index(1), 0) = 0.25;
  EXPECT_DOUBLE_EQ(EnvelopeAngle(model, states, 0, 1), -0.4);
  EXPECT_DOUBLE_EQ(EnvelopeAngle(model, states, 1, 2), 0.3);
  EXPECT_DOUBLE_EQ(EnvelopeAngle(model, states, 2, 0), 0.25);
  const Eigen::VectorXd peaks = EnvelopePeaks(model, states);
  ASSERT_EQ(peaks.size(), 3);
  EXPECT_DOUBLE_EQ(peaks[0], 0.4);
  EXPECT_DOUBLE_EQ(peaks[1], 0.3);
  EXPECT_DOUBLE_EQ(peaks[2], 0.25);

  // within caps at the peaks; above, the largest excess is found
  int angle = -1, point = -1;
  EXPECT_FALSE(WorstEnvelopeExcess(model, states, peaks, &angle, &point));
  Eigen::VectorXd caps = peaks;
  caps[0] = 0.35;  // exceeded by 0.05 at point 1
  caps[1] = 0.2;   // exceeded by 0.1 at point 2: the worst
  EXPECT_TRUE(WorstEnvelopeExcess(model, states, caps, &angle, &point));
  EXPECT_EQ(angle, 1);
  EXPECT_EQ(point, 2);
}

TEST(PathEnvelopeTest, CapsFollowTheLimitsAndThePhysicalRanges) {
  Scenario s = SteerableDock();
  const Eigen::Vector3d peaks(0.3, 0.5, 0.2);
  const double inf = std::numeric_limits<double>::infinity();
  // nothing limited, no ranges given: the peaks themselves
  s.limits = Limits();
  s.vehicle.tractor.max_steering = 0;
  s.vehicle.trailers[0].max_steering = 0;
  EXPECT_EQ(EnvelopeCaps(s, peaks), Eigen::VectorXd(peaks));
  // a physical range above a peak widens the cap to it, one below does not
  s.vehicle.tractor.max_steering = 0.6;
  s.vehicle.trailers[0].max_steering = 0.1;
  EXPECT_EQ(EnvelopeCaps(s, peaks), Eigen::Vector3d(0.6, 0.5, 0.2));
  // a limited angle is the refiner's to hold: no cap
  s.limits.steering = Deg(30);
  s.limits.jackknife = Deg(60);
  s.limits.trailer_steering = Deg(30);
  EXPECT_EQ(EnvelopeCaps(s, peaks), Eigen::Vector3d(inf, inf, inf));
}

TEST(PathEnvelopeTest, WheelCapsHoldTheReferenceAndCatchWheelsBeyondThem) {
  Scenario s = SteerableDock();
  s.limits.trailer_steering = Deg(30);
  const TractorTrailerModel model(s.vehicle);
  const PathIntegrator integ(model, s.planner.harmonics, s.planner.path_points, 2);
  PathData path = integ.CreateData(/*sensitivity=*/false);
  integ.Integrate(s.start, GuessWithNoise(s, integ, 0.5), &path);
  BodyMotionWork work(model);
  const Eigen::VectorXd caps = WheelCaps(s, model, path.states, &work);
  ASSERT_EQ(caps.size(), 2);
  EXPECT_TRUE(std::isinf(caps[0]));  // index 0: the tractor, never capped
  // at least the Ackermann angle of the inner wheel at the limit, within the tolerance
  const TrailerGeometry& g = s.vehicle.trailers[0];
  const auto [inner, outer] = AckermannWheelAngles(g.length, g.track, Deg(30));
  EXPECT_GE(caps[1], std::max(std::abs(inner), std::abs(outer)) + s.planner.tolerance);
  // the reference's own wheels are within its caps by construction
  EXPECT_FALSE(WheelsOutside(s, model, path.states, caps, &work));
  // below what the reference needs, they are outside
  double need = 0;
  for (int j = 0; j < path.states.cols(); ++j)
    need = std::max(need, TrailerWheelAngle(model, path.states.col(j), 1, g.track, &work));
  ASSERT_GT(need, 0.01);
  Eigen::VectorXd tight = caps;
  tight[1] = need - 0.01;
  EXPECT_TRUE(WheelsOutside(s, model, path.states, tight, &work));
  // a trailer without steered wheels is not capped
  Scenario plain = PaperDockFree();
  const TractorTrailerModel plain_model(plain.vehicle);
  BodyMotionWork plain_work(plain_model);
  const Eigen::MatrixXd rest = Eigen::MatrixXd::Zero(plain_model.num_states(), 2);
  EXPECT_TRUE(std::isinf(WheelCaps(plain, plain_model, rest, &plain_work)[1]));
}

}  // namespace
}  // namespace pathwarp
