// Tracking error against the plan (ReplayReport::tracking): every body's
// axle midpoint and heading and every hitch angle against the reference at
// the same time, the final pose against the plan's end and the scenario's
// goal. Checks: max_position_error (any axle), max_heading_error (any body),
// final_position_error and final_heading_error (tractor).
#ifndef PATHWARP_SIM_TRACKING_MONITOR_H_
#define PATHWARP_SIM_TRACKING_MONITOR_H_

#include <Eigen/Core>
#include <vector>

#include "pathwarp/sim/replay_monitor.h"

namespace pathwarp {

struct TrackingThresholds {
  double max_position_error = 0;        // m
  double max_heading_error_deg = 0;     // also the final heading's
  double max_final_position_error = 0;  // m
};

class TrackingMonitor : public ReplayMonitor {
 public:
  // goal_si: the scenario's goal state in SI, or empty (no goal errors)
  TrackingMonitor(const ReplayContext& context, const TrackingThresholds& thresholds,
                  Eigen::VectorXd goal_si);

  void Measure(const ReplayStep& step) override;
  void Report(const ReplayStep& final_state, ReplayReport* report) override;

  // of the last measured step (m): the tractor's rear-axle error and the
  // largest axle error of any body
  double position_error() const { return position_error_; }
  double max_axle_error() const { return max_axle_error_; }

 private:
  ReplayContext c_;
  TrackingThresholds thresholds_;
  Eigen::VectorXd goal_;
  TrackingFigures f_;
  double sum_sq_error_ = 0;
  int samples_ = 0;
  double position_error_ = 0, max_axle_error_ = 0;
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_TRACKING_MONITOR_H_
