// Steering and hitch joints (ReplayReport::limits): the measured steering
// joint angles and bicycle angle, the hitch (jackknife) angles, the wheel
// angles the controller asks for, and the time each kind of joint sits on
// its limit. Checks: steering_range and trailer_steering_range (the planned
// wheel angles against the steering joints' ranges), hitch_range (when the
// hitches are limited).
#ifndef PATHWARP_SIM_JOINT_LIMIT_MONITOR_H_
#define PATHWARP_SIM_JOINT_LIMIT_MONITOR_H_

#include <Eigen/Core>
#include <vector>

#include "pathwarp/sim/replay_monitor.h"

namespace pathwarp {

class JointLimitMonitor : public ReplayMonitor {
 public:
  // steer_ref: the planned wheel steering angles (rad), wheels x (N + 1)
  JointLimitMonitor(const ReplayContext& context, const Eigen::MatrixXd& steer_ref);

  void Measure(const ReplayStep& step) override;
  void Report(const ReplayStep& final_state, ReplayReport* report) override;

 private:
  void RangeCheck(const char* name, bool tractor, ReplayReport* report);

  ReplayContext c_;
  const Eigen::MatrixXd* steer_ref_;
  LimitFigures f_;
  std::vector<double> max_commanded_;  // per wheel, rad
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_JOINT_LIMIT_MONITOR_H_
