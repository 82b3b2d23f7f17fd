// A time schedule for a fixed path: the map from real time tau (s) to the
// normalized path time t in [0, 1], time-optimal under a speed, an
// acceleration and a steering-rate limit (the classical forward/backward
// pass of time-optimal path parameterization, here on the path time t).
//
// Along the path, a quantity with rate q(t) per unit normalized time moves
// at q(t) s in real time, s = dt/dtau. Given on a grid t_0 = 0 < ... < t_K = 1
//   speed[i]          the driven speed per unit normalized time (>= 0, m),
//   steering_rate[i]  the largest |steering rate| per unit normalized time (rad),
// the schedule takes the largest s_i with
//   speed_i s_i <= max_speed,  steering_rate_i s_i <= max_steering_rate (when > 0),
//   |v_{i+1}^2 - v_i^2| <= 2 max_acceleration dsigma_i,  v_i = speed_i s_i,
// where dsigma_i = (speed_i + speed_{i+1}) / 2 (t_{i+1} - t_i) is the distance
// driven over the interval, and v = 0 at both ends. The forward pass bounds
// the acceleration, the backward pass the deceleration; at a cusp speed
// passes through zero, so v does too and the vehicle brakes into it and
// accelerates out of it, and a tight turn (a high steering rate per unit
// path) is slowed by the steering-rate limit. Stretches where nothing moves
// (speed and steering rate 0) take no time; s is capped at
// kMaxScheduleRate. Within an interval dt/dtau changes linearly in tau
// (constant acceleration of t), so the interval takes
// 2 (t_{i+1} - t_i) / (s_i + s_{i+1}).
#ifndef PATHWARP_PLANNER_TIME_SCHEDULE_H_
#define PATHWARP_PLANNER_TIME_SCHEDULE_H_

#include <Eigen/Core>
#include <string>

namespace pathwarp {

struct ScheduleLimits {
  double max_speed = 0;          // m/s (> 0)
  double max_acceleration = 0;   // m/s^2 (> 0)
  double max_steering_rate = 0;  // rad/s; 0: none

  // true when every field is in range; otherwise false, with "key: expected
  // X, got Y" in *error when not null (pathwarp/planner/is_valid.h).
  bool IsValid(std::string* error = nullptr) const;
};

// Largest rate dt/dtau (1/s): the whole path in at least 1 ms.
inline constexpr double kMaxScheduleRate = 1e3;

class TimeSchedule {
 public:
  TimeSchedule() = default;
  // grid t (K + 1, increasing from 0 to 1), rates s (K + 1, >= 0, no two
  // consecutive zeros) -> the real times of the grid points
  TimeSchedule(Eigen::VectorXd t, Eigen::VectorXd rate);

  double duration() const { return tau_.size() ? tau_[tau_.size() - 1] : 0; }
  const Eigen::VectorXd& t() const { return t_; }
  const Eigen::VectorXd& tau() const { return tau_; }    // s at each grid point
  const Eigen::VectorXd& rate() const { return rate_; }  // dt/dtau at each grid point

  // The schedule slowed down by `factor` >= 1 (durations times factor).
  TimeSchedule Stretched(double factor) const;

  // normalized time and dt/dtau at real time tau (clamped to [0, duration])
  void Evaluate(double tau, double* t, double* rate) const;

 private:
  Eigen::VectorXd t_, tau_, rate_;
};

// The time-optimal schedule for the rates on grid `t` (see above). Throws
// std::invalid_argument for invalid limits, mismatched sizes, a grid that
// does not rise from 0 to 1, or negative or non-finite rates.
TimeSchedule TimeOptimalSchedule(const Eigen::VectorXd& t, const Eigen::VectorXd& speed,
                                 const Eigen::VectorXd& steering_rate,
                                 const ScheduleLimits& limits);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_TIME_SCHEDULE_H_
