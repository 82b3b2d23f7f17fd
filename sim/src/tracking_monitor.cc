#include "pathwarp/sim/tracking_monitor.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "pathwarp/planner/math_util.h"

namespace pathwarp {
namespace {

constexpr double kDeg = kDegPerRad;

}  // namespace

TrackingMonitor::TrackingMonitor(const ReplayContext& context, const TrackingThresholds& thresholds,
                                 Eigen::VectorXd goal_si)
    : c_(context), thresholds_(thresholds), goal_(std::move(goal_si)) {
  f_.max_axle_position_error_m.assign(c_.map->model().num_bodies(), 0);
}

void TrackingMonitor::Measure(const ReplayStep& step) {
  const TractorTrailerModel& model = c_.map->model();
  const ReplayIds& ids = *c_.ids;
  const mjData* d = step.d;
  const auto x_ref = c_.ref->states.col(step.k);
  Eigen::Vector2d p_ref;
  double heading_ref = 0;
  max_axle_error_ = 0;
  for (int b = 0; b < model.num_bodies(); ++b) {
    model.BodyPose(x_ref, b, &p_ref, &heading_ref);
    const Eigen::Vector2d p(d->site_xpos[3 * ids.axle_sites[b]],
                            d->site_xpos[3 * ids.axle_sites[b] + 1]);
    const double err = (p - p_ref).norm();
    f_.max_axle_position_error_m[b] = std::max(f_.max_axle_position_error_m[b], err);
    max_axle_error_ = std::max(max_axle_error_, err);
    const double heading_err = std::abs(WrapAngle((*step.heading)[b] - heading_ref)) * kDeg;
    if (b == 0) {
      position_error_ = err;
      f_.max_position_error_m = std::max(f_.max_position_error_m, err);
      sum_sq_error_ += err * err;
      ++samples_;
      f_.max_heading_error_deg = std::max(f_.max_heading_error_deg, heading_err);
    } else {
      f_.max_trailer_heading_error_deg = std::max(f_.max_trailer_heading_error_deg, heading_err);
      // hitch joint: theta_k - theta_{k-1}
      const double hitch = d->qpos[ids.hitch_qpos[b - 1]];
      const double hitch_ref = x_ref[model.heading_index(b)] - x_ref[model.heading_index(b - 1)];
      f_.max_hitch_error_deg =
          std::max(f_.max_hitch_error_deg, std::abs(WrapAngle(hitch - hitch_ref)) * kDeg);
    }
  }
}

void TrackingMonitor::Report(const ReplayStep& final_state, ReplayReport* report) {
  const TractorTrailerModel& model = c_.map->model();
  const ReplayIds& ids = *c_.ids;
  const mjData* d = final_state.d;
  f_.rms_position_error_m = samples_ ? std::sqrt(sum_sq_error_ / samples_) : 0;
  for (int b = 0; b < model.num_bodies(); ++b) {
    Eigen::Vector2d p_ref;
    double heading_ref = 0;
    model.BodyPose(c_.ref->states.col(final_state.k), b, &p_ref, &heading_ref);
    const Eigen::Vector2d p(d->site_xpos[3 * ids.axle_sites[b]],
                            d->site_xpos[3 * ids.axle_sites[b] + 1]);
    const mjtNum* R = d->xmat + 9 * ids.bodies[b];
    const double heading = std::atan2(R[3], R[0]);
    f_.final_axle_position_error_m.push_back((p - p_ref).norm());
    f_.final_body_heading_error_deg.push_back(std::abs(WrapAngle(heading - heading_ref)) * kDeg);
    if (b == 0) {
      f_.final_position_error_m = f_.final_axle_position_error_m[0];
      f_.final_heading_error_deg = f_.final_body_heading_error_deg[0];
      if (goal_.size() == model.num_states()) {
        f_.goal_position_error_m = (p - goal_.head<2>()).norm();
        f_.goal_heading_error_deg = std::abs(WrapAngle(heading - goal_[3])) * kDeg;
      }
    }
  }
  report->tracking = f_;

  double max_axle_error = 0;
  for (double v : f_.max_axle_position_error_m) max_axle_error = std::max(max_axle_error, v);
  AddCheck(report, "max_position_error", max_axle_error, thresholds_.max_position_error,
           "any axle against the plan");
  AddCheck(report, "max_heading_error",
           std::max(f_.max_heading_error_deg, f_.max_trailer_heading_error_deg),
           thresholds_.max_heading_error_deg, "any body's heading against the plan");
  AddCheck(report, "final_position_error", f_.final_position_error_m,
           thresholds_.max_final_position_error, "tractor rear axle at the end");
  AddCheck(report, "final_heading_error", f_.final_heading_error_deg,
           thresholds_.max_heading_error_deg, "tractor heading at the end");
}

}  // namespace pathwarp
