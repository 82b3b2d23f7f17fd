#include "pathwarp/planner/time_schedule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

namespace pathwarp {
namespace {

Eigen::VectorXd Grid(int K) { return Eigen::VectorXd::LinSpaced(K + 1, 0, 1); }

// the schedule sampled finely in real time: the path rates q(t) s at every
// sample and the accelerations of the speed between samples
struct Sampled {
  double max_speed = 0, max_steering = 0, max_acceleration = 0;
  double worst_acceleration_t = 0;  // path time of the largest acceleration
};

Sampled Sample(const TimeSchedule& schedule, const std::function<double(double)>& speed,
               const std::function<double(double)>& steering, int samples) {
  Sampled out;
  double previous_v = 0;
  const double dtau = schedule.duration() / samples;
  for (int k = 0; k <= samples; ++k) {
    double t = 0, rate = 0;
    schedule.Evaluate(k * dtau, &t, &rate);
    const double v = speed(t) * rate;  // signed
    out.max_speed = std::max(out.max_speed, std::abs(v));
    out.max_steering = std::max(out.max_steering, std::abs(steering(t)) * rate);
    if (k > 0 && std::abs(v - previous_v) / dtau > out.max_acceleration) {
      out.max_acceleration = std::abs(v - previous_v) / dtau;
      out.worst_acceleration_t = t;
    }
    previous_v = v;
  }
  return out;
}

TEST(TimeScheduleTest, ConstantSpeedIsBangCoastBang) {
  // a path of length 10 m at constant speed per unit normalized time: the
  // time-optimal profile accelerates at a to v, cruises, brakes
  const int K = 4000;
  const Eigen::VectorXd t = Grid(K);
  const Eigen::VectorXd speed = Eigen::VectorXd::Constant(K + 1, 10);
  const Eigen::VectorXd steering = Eigen::VectorXd::Zero(K + 1);
  const ScheduleLimits limits{2.0, 1.0, 0};
  const TimeSchedule s = TimeOptimalSchedule(t, speed, steering, limits);
  // 10 / 2 + 2 / 1 = 7 s
  EXPECT_NEAR(s.duration(), 7.0, 0.01);
  double t_end = 0, rate = 0;
  s.Evaluate(s.duration(), &t_end, &rate);
  EXPECT_DOUBLE_EQ(t_end, 1.0);
  const Sampled m = Sample(
      s, [](double) { return 10.0; }, [](double) { return 0.0; }, 20000);
  EXPECT_LE(m.max_speed, 2.0 * (1 + 1e-9));
  EXPECT_GT(m.max_speed, 2.0 * 0.999);
  EXPECT_LE(m.max_acceleration, 1.0 * 1.01);
}

TEST(TimeScheduleTest, RespectsSpeedAccelerationAndSteeringRateThroughCusps) {
  // two direction changes (speed per unit normalized time 6 sin(3 pi t)) and
  // steering that works hardest at the cusps
  const auto speed_fn = [](double t) { return 6 * std::sin(3 * M_PI * t); };
  const auto steer_fn = [](double t) { return 2 * std::cos(3 * M_PI * t) + 0.5; };
  const int K = 2000;
  const Eigen::VectorXd t = Grid(K);
  Eigen::VectorXd speed(K + 1), steering(K + 1);
  for (int i = 0; i <= K; ++i) {
    speed[i] = speed_fn(t[i]);
    steering[i] = std::abs(steer_fn(t[i]));
  }
  const ScheduleLimits limits{0.5, 0.4, 0.6};
  const TimeSchedule s = TimeOptimalSchedule(t, speed, steering, limits);
  const Sampled m = Sample(s, speed_fn, steer_fn, 200000);
  EXPECT_LE(m.max_speed, limits.max_speed * (1 + 1e-3));
  EXPECT_LE(m.max_steering, limits.max_steering_rate * (1 + 1e-3));
  EXPECT_LE(m.max_acceleration, limits.max_acceleration * 1.05)
      << "at t = " << m.worst_acceleration_t;
  // it slows into the cusps: at t = 1/3 the rate is bounded and the speed 0
  double tc = 0, rate = 0;
  const double tau_c = [&] {
    for (int i = 0; i < K; ++i)
      if (t[i] >= 1.0 / 3) return s.tau()[i];
    return 0.0;
  }();
  s.Evaluate(tau_c, &tc, &rate);
  EXPECT_LT(std::abs(speed_fn(tc)) * rate, 0.05);
  // one constant scale at the same peak speed takes 6 / 0.5 = 12 s (and
  // ignores the acceleration and the steering rate)
  std::printf(
      "schedule through two cusps: %.3f s (constant scale: 12 s), peak %.4f m/s, %.4f m/s^2, %.4f "
      "rad/s\n",
      s.duration(), m.max_speed, m.max_acceleration, m.max_steering);
  // the real times rise with the grid
  for (int i = 0; i < K; ++i) EXPECT_LT(s.tau()[i], s.tau()[i + 1]);
}

TEST(TimeScheduleTest, StandingStillTakesNoTime) {
  // the first half moves nothing: only the capped rate's time passes there
  const int K = 1000;
  const Eigen::VectorXd t = Grid(K);
  Eigen::VectorXd speed(K + 1);
  for (int i = 0; i <= K; ++i) speed[i] = t[i] < 0.5 ? 0 : 4 * std::sin(2 * M_PI * (t[i] - 0.5));
  const Eigen::VectorXd steering = Eigen::VectorXd::Zero(K + 1);
  const TimeSchedule s = TimeOptimalSchedule(t, speed, steering, {1, 1, 0});
  double tm = 0, rate = 0;
  s.Evaluate(0.5 / kMaxScheduleRate + 1e-9, &tm, &rate);
  EXPECT_NEAR(tm, 0.5, 1e-3);
}

TEST(TimeScheduleTest, StretchedIsSlower) {
  const Eigen::VectorXd t = Grid(10);
  const Eigen::VectorXd speed = Eigen::VectorXd::Constant(11, 1);
  const TimeSchedule s = TimeOptimalSchedule(t, speed, Eigen::VectorXd::Zero(11), {1, 1, 0});
  const TimeSchedule slow = s.Stretched(2);
  EXPECT_NEAR(slow.duration(), 2 * s.duration(), 1e-12);
  EXPECT_NEAR(slow.rate().maxCoeff(), 0.5 * s.rate().maxCoeff(), 1e-12);
}

TEST(TimeScheduleTest, RejectsBadInput) {
  const Eigen::VectorXd t = Grid(10), z = Eigen::VectorXd::Zero(11);
  EXPECT_THROW(TimeOptimalSchedule(t, z, z, {0, 1, 0}), std::invalid_argument);
  EXPECT_THROW(TimeOptimalSchedule(t, z, z, {1, -1, 0}), std::invalid_argument);
  EXPECT_THROW(TimeOptimalSchedule(t, z, z, {1, 1, -1}), std::invalid_argument);
  EXPECT_THROW(TimeOptimalSchedule(t, Eigen::VectorXd::Zero(3), z, {1, 1, 0}),
               std::invalid_argument);
  Eigen::VectorXd bad = t;
  bad[3] = bad[2];
  EXPECT_THROW(TimeOptimalSchedule(bad, z, z, {1, 1, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace pathwarp
