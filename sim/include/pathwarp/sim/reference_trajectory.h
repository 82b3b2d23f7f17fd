// The plan as a dense trajectory in real time and SI units: the reference
// that the replay's controllers follow and its errors are measured against.
//
// A plan (plan.h) gives the inputs u(t) = Lambda phi(t) on normalized time
// t in [0, 1], in the scenario's length unit. Real time is t_s = T t with the
// duration T chosen so that the faster driven front wheel's ground speed peaks
// at the scenario's simulation.max_speed; the reference integrates
// x' = f(x) u with classical RK4 at the simulator's time step. With
// simulation.max_acceleration > 0 the map from real to normalized time is the
// time-optimal schedule of planner/time_schedule.h instead (MakeScheduledReference).
#ifndef PATHWARP_SIM_REFERENCE_TRAJECTORY_H_
#define PATHWARP_SIM_REFERENCE_TRAJECTORY_H_

#include <Eigen/Core>

#include "pathwarp/planner/fourier_basis.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/time_schedule.h"
#include "pathwarp/sim/wheel_commands.h"

namespace pathwarp {

// x in scenario units -> SI: x, y scaled by meters_per_unit; angles unchanged.
Eigen::VectorXd StateToSi(const Eigen::VectorXd& x, double meters_per_unit);

// Plan coefficients (m x (2K+1), scenario units per unit normalized time) ->
// the same in SI lengths: the speed row scaled by meters_per_unit.
Eigen::MatrixXd CoefficientsToSi(const Eigen::MatrixXd& coefficients, double meters_per_unit);

struct ReferenceTrajectory {
  double timestep = 0;     // s between samples
  double duration = 0;     // s, T = num_steps() * timestep
  Eigen::MatrixXd states;  // n x (N + 1): x(k timestep), SI
  Eigen::MatrixXd inputs;  // m x (N + 1): u(k timestep), m/s and rad/s
  bool scheduled = false;  // the time-optimal schedule (else one constant scale)
  int num_steps() const { return static_cast<int>(states.cols()) - 1; }
};

// Most simulator steps of a reference (2000 s at the default 2 ms step).
inline constexpr int kMaxReferenceSteps = 1000000;

// Peak ground speed (m per unit normalized time) of the driven wheels along
// the plan with SI coefficients `lambda` from x0 (SI), sampled at `samples`
// RK4 steps.
double PeakDrivenWheelSpeed(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                            const Eigen::MatrixXd& lambda, int samples = 2000);

// The reference from x0 (SI) for SI coefficients `lambda`: duration
// max(peak driven wheel speed / max_speed, min_duration) rounded up to a
// whole number of `timestep` (so the peak speed is at most max_speed).
// Throws std::invalid_argument for non-positive timestep or max_speed, a
// wrong-sized x0 or lambda, a non-finite trajectory, or one of more than
// kMaxReferenceSteps steps.
ReferenceTrajectory MakeReferenceTrajectory(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                                            const Eigen::MatrixXd& lambda, double max_speed,
                                            double timestep, double min_duration = 1.0);

// The reference under the time-optimal schedule with `limits` (SI): the plan
// sampled at `samples` + 1 evenly spaced normalized times gives the signed
// ground speed of the fastest driven wheel and the largest |angle-rate input|
// (steering rates), TimeOptimalSchedule maps real to normalized time, and
// the real-time inputs are u(t(tau)) dt/dtau. A duration below
// min_duration, or not a whole number of timesteps, is slowed uniformly up
// to the next whole step (so no limit is exceeded). Throws
// std::invalid_argument like MakeReferenceTrajectory and for invalid limits.
ReferenceTrajectory MakeScheduledReference(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                                           const Eigen::MatrixXd& lambda,
                                           const ScheduleLimits& limits, double timestep,
                                           double min_duration = 1.0, int samples = 2000);

// The scenario's reference: MakeScheduledReference under max_speed,
// max_acceleration and max_steering_rate when simulation.max_acceleration > 0,
// else MakeReferenceTrajectory at max_speed (the constant scale).
ReferenceTrajectory MakeScenarioReference(const WheelCommandMap& map, const Eigen::VectorXd& x0,
                                          const Eigen::MatrixXd& lambda,
                                          const SimulationSettings& simulation, double timestep);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_REFERENCE_TRAJECTORY_H_
