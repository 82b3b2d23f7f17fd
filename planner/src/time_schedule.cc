#include "pathwarp/planner/time_schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/is_valid.h"

namespace pathwarp {

bool ScheduleLimits::IsValid(std::string* error) const {
  if (!(max_speed > 0) || !std::isfinite(max_speed))
    return Invalid(error, "max_speed: expected a positive number, got " + FormatNumber(max_speed));
  if (!(max_acceleration > 0) || !std::isfinite(max_acceleration))
    return Invalid(error, "max_acceleration: expected a positive number, got " +
                              FormatNumber(max_acceleration));
  if (!(max_steering_rate >= 0) || !std::isfinite(max_steering_rate))
    return Invalid(
        error, "max_steering_rate: expected a number >= 0, got " + FormatNumber(max_steering_rate));
  return true;
}

TimeSchedule::TimeSchedule(Eigen::VectorXd t, Eigen::VectorXd rate)
    : t_(std::move(t)), rate_(std::move(rate)) {
  if (t_.size() != rate_.size() || t_.size() < 2)
    throw std::invalid_argument("TimeSchedule: expected matching grids of at least 2 points");
  tau_.resize(t_.size());
  tau_[0] = 0;
  for (int i = 0; i + 1 < t_.size(); ++i) {
    const double s = rate_[i] + rate_[i + 1];
    if (!(s > 0) || !std::isfinite(s))
      throw std::invalid_argument("TimeSchedule: the rate vanishes on an interval");
    tau_[i + 1] = tau_[i] + 2 * (t_[i + 1] - t_[i]) / s;
  }
}

TimeSchedule TimeSchedule::Stretched(double factor) const {
  TimeSchedule out = *this;
  out.tau_ *= factor;
  out.rate_ /= factor;
  return out;
}

void TimeSchedule::Evaluate(double tau, double* t, double* rate) const {
  const int K = static_cast<int>(tau_.size()) - 1;
  tau = std::clamp(tau, 0.0, duration());
  // the interval [tau_i, tau_{i+1}] holding tau
  const int i = std::clamp(
      static_cast<int>(std::upper_bound(tau_.data(), tau_.data() + K + 1, tau) - tau_.data()) - 1,
      0, K - 1);
  const double span = tau_[i + 1] - tau_[i];
  const double acc = span > 0 ? (rate_[i + 1] - rate_[i]) / span : 0;
  const double d = tau - tau_[i];
  *t = std::min(t_[i] + rate_[i] * d + 0.5 * acc * d * d, t_[i + 1]);
  *rate = rate_[i] + acc * d;
}

TimeSchedule TimeOptimalSchedule(const Eigen::VectorXd& t, const Eigen::VectorXd& speed,
                                 const Eigen::VectorXd& steering_rate,
                                 const ScheduleLimits& limits) {
  if (std::string e; !limits.IsValid(&e)) throw std::invalid_argument("time schedule: " + e);
  const int K = static_cast<int>(t.size()) - 1;
  if (K < 1 || speed.size() != t.size() || steering_rate.size() != t.size())
    throw std::invalid_argument("time schedule: expected grids of the same size, at least 2");
  if (t[0] != 0 || t[K] != 1)
    throw std::invalid_argument("time schedule: expected a grid from 0 to 1");
  for (int i = 0; i <= K; ++i) {
    if (i > 0 && !(t[i] > t[i - 1]))
      throw std::invalid_argument("time schedule: expected an increasing grid");
    if (!std::isfinite(speed[i]) || !(steering_rate[i] >= 0) || !std::isfinite(steering_rate[i]))
      throw std::invalid_argument("time schedule: expected finite rates, steering rates >= 0");
  }
  const double a = limits.max_acceleration;
  // speeds below this share of the largest are rounding errors of a zero
  // (sin(3 pi) is not 0 in floating point): the vehicle stands there
  const double zero_speed = 1e-9 * speed.cwiseAbs().maxCoeff();
  auto moving = [&](int i) { return std::abs(speed[i]) > zero_speed; };
  // the rate bound of the speed-independent limits (steering rate, cap)
  auto rate_bound = [&](int i) {
    double s = kMaxScheduleRate;
    if (limits.max_steering_rate > 0 && steering_rate[i] > 0)
      s = std::min(s, limits.max_steering_rate / steering_rate[i]);
    return s;
  };
  // V = v^2 at the grid points: the upper bounds, then the two passes
  Eigen::VectorXd V(K + 1);
  for (int i = 0; i <= K; ++i) {
    const double w = std::abs(speed[i]), s = rate_bound(i);
    V[i] = std::min(limits.max_speed * limits.max_speed, w * w * s * s);
  }
  V[0] = 0;
  V[K] = 0;
  // the distance over interval i that the speed can build up or lose over,
  // towards its end `end` (0: t_i, 1: t_{i+1}); where the direction changes
  // inside the interval (a cusp, the crossing found by linear interpolation)
  // v passes through 0 there, so only the part between the crossing and that
  // end counts, and `through_zero` says so
  auto distance = [&](int i, int end, bool* through_zero) {
    const double w0 = std::abs(speed[i]), w1 = std::abs(speed[i + 1]), dt = t[i + 1] - t[i];
    *through_zero = speed[i] * speed[i + 1] < 0 && moving(i) && moving(i + 1);
    if (!*through_zero) return 0.5 * (w0 + w1) * dt;
    const double f = w0 / (w0 + w1);  // share of the interval before the crossing
    return end == 0 ? 0.5 * w0 * f * dt : 0.5 * w1 * (1 - f) * dt;
  };
  for (int i = 0; i < K; ++i) {
    bool zero = false;
    const double d = distance(i, 1, &zero);
    V[i + 1] = std::min(V[i + 1], (zero ? 0 : V[i]) + 2 * a * d);
  }
  for (int i = K - 1; i >= 0; --i) {
    bool zero = false;
    const double d = distance(i, 0, &zero);
    V[i] = std::min(V[i], (zero ? 0 : V[i + 1]) + 2 * a * d);
  }
  // the rates s = v / speed; where the speed is 0 at a grid point, the
  // acceleration w' s^2 of the speed leaving (or reaching) 0 bounds s
  Eigen::VectorXd s(K + 1);
  for (int i = 0; i <= K; ++i) {
    const double w = std::abs(speed[i]);
    if (moving(i)) {
      s[i] = std::min(std::sqrt(V[i]) / w, rate_bound(i));
      continue;
    }
    double slope = 0;
    if (i > 0) slope = std::max(slope, std::abs(speed[i - 1]) / (t[i] - t[i - 1]));
    if (i < K) slope = std::max(slope, std::abs(speed[i + 1]) / (t[i + 1] - t[i]));
    s[i] = slope > 0 ? std::min(std::sqrt(a / slope), rate_bound(i)) : rate_bound(i);
  }
  return TimeSchedule(t, std::move(s));
}

}  // namespace pathwarp
