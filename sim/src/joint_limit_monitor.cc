#include "pathwarp/sim/joint_limit_monitor.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "pathwarp/planner/math_util.h"

namespace pathwarp {
namespace {

constexpr double kDeg = kDegPerRad;

}  // namespace

JointLimitMonitor::JointLimitMonitor(const ReplayContext& context, const Eigen::MatrixXd& steer_ref)
    : c_(context), steer_ref_(&steer_ref), max_commanded_(context.map->num_wheels(), 0) {
  const ReplayIds& ids = *c_.ids;
  f_.steer_range_deg = ids.steer_range[ids.front_left] * kDeg;
  if (!ids.hitch_range.empty() && ids.hitch_range[0] > 0) {
    f_.hitch_range_deg = ids.hitch_range[0] * kDeg;
  }
}

void JointLimitMonitor::Measure(const ReplayStep& step) {
  const mjData* d = step.d;
  const ReplayIds& ids = *c_.ids;
  // hitch and steering joints
  for (int q : ids.hitch_qpos) {
    f_.max_jackknife_deg = std::max(f_.max_jackknife_deg, std::abs(d->qpos[q]) * kDeg);
  }
  const int W = c_.map->num_wheels();
  for (int i = 0; i < W; ++i) {
    if (ids.steer_qpos[i] < 0) continue;
    f_.max_wheel_steer_deg =
        std::max(f_.max_wheel_steer_deg, std::abs(d->qpos[ids.steer_qpos[i]]) * kDeg);
  }
  const double phi = c_.map->BicycleAngle(d->qpos[ids.steer_qpos[ids.front_left]],
                                          d->qpos[ids.steer_qpos[ids.front_right]]);
  f_.max_steering_deg = std::max(f_.max_steering_deg, std::abs(phi) * kDeg);

  // joints on their limits
  bool steer_limit = false, hitch_limit = false;
  for (int c = 0; c < d->nefc; ++c) {
    if (d->efc_type[c] != mjCNSTR_LIMIT_JOINT) continue;
    if (ids.steer_joint_flag[d->efc_id[c]]) steer_limit = true;
    if (ids.hitch_joint_flag[d->efc_id[c]]) hitch_limit = true;
  }
  if (steer_limit) f_.steer_limit_active_s += c_.dt;
  if (hitch_limit) f_.hitch_limit_active_s += c_.dt;

  // what the controller asks for
  if (step.commands) {
    for (int i = 0; i < W; ++i) {
      if (ids.steer_actuator[i] < 0) continue;
      max_commanded_[i] = std::max(max_commanded_[i], std::abs(step.commands->steer_angle[i]));
    }
  }
}

void JointLimitMonitor::RangeCheck(const char* name, bool tractor, ReplayReport* report) {
  const ReplayIds& ids = *c_.ids;
  int worst_wheel = -1;
  double worst_excess = -1e9, worst_angle = 0;
  for (int i = 0; i < c_.map->num_wheels(); ++i) {
    if (ids.steer_actuator[i] < 0 || (c_.map->wheels()[i].body == 0) != tractor) continue;
    const double planned = steer_ref_->row(i).cwiseAbs().maxCoeff();
    const double excess = planned - ids.steer_range[i];
    if (excess > worst_excess) {
      worst_excess = excess;
      worst_wheel = i;
      worst_angle = planned;
    }
  }
  if (worst_wheel < 0) return;
  const std::string joint = c_.map->wheels()[worst_wheel].layout->steer_joint;
  if (tractor) f_.worst_steer_joint = joint;
  AddCheck(report, name, worst_angle * kDeg, ids.steer_range[worst_wheel] * kDeg,
           worst_excess > 0 ? "the plan steers " + joint + " beyond its joint range" : "");
}

void JointLimitMonitor::Report(const ReplayStep&, ReplayReport* report) {
  const ReplayIds& ids = *c_.ids;
  for (int i = 0; i < c_.map->num_wheels(); ++i) {
    if (ids.steer_actuator[i] < 0 || c_.map->wheels()[i].body != 0) continue;
    f_.max_commanded_wheel_steer_deg =
        std::max(f_.max_commanded_wheel_steer_deg, max_commanded_[i] * kDeg);
  }
  // the worst joint is named by the range check; figures go in after it
  RangeCheck("steering_range", true, report);
  RangeCheck("trailer_steering_range", false, report);
  report->limits = f_;
  if (f_.hitch_range_deg) {
    AddCheck(report, "hitch_range", f_.max_jackknife_deg, *f_.hitch_range_deg,
             f_.max_jackknife_deg > *f_.hitch_range_deg ? "a hitch reached its joint limit" : "");
  }
}

}  // namespace pathwarp
