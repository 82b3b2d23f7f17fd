// Clearance to the obstacles (ReplayReport::clearance): at every step, the
// distance from each body's rectangle (body_geometry.h) at its simulated
// pose (axle site and heading) to each obstacle polygon of the scenario,
// 0 when they overlap; the smallest over the run with its body, obstacle
// and time. No check: a figure for validation statistics.
#ifndef PATHWARP_SIM_CLEARANCE_MONITOR_H_
#define PATHWARP_SIM_CLEARANCE_MONITOR_H_

#include <Eigen/Geometry>
#include <vector>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/sim/replay_monitor.h"

namespace pathwarp {

class ClearanceMonitor : public ReplayMonitor {
 public:
  explicit ClearanceMonitor(const ReplayContext& context);

  void Measure(const ReplayStep& step) override;
  void Report(const ReplayStep& final_state, ReplayReport* report) override;

 private:
  ReplayContext c_;
  std::vector<BodyRectangle> rects_;  // m
  std::vector<Polygon> obstacles_;    // m
  std::vector<Eigen::AlignedBox2d> boxes_;
  Polygon outline_;  // workspace: one body's corners
  ClearanceFigures f_;
  double min_ = 0;  // +inf until measured
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_CLEARANCE_MONITOR_H_
