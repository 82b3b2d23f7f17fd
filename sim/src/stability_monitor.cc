#include "pathwarp/sim/stability_monitor.h"

#include <cmath>
#include <utility>

#include "pathwarp/sim/mujoco_model.h"

namespace pathwarp {

StabilityMonitor::StabilityMonitor(const ReplayContext& context, std::string compiler_warning,
                                   double divergence_distance, const TrackingMonitor* tracking)
    : c_(context),
      compiler_warning_(std::move(compiler_warning)),
      divergence_distance_(divergence_distance),
      tracking_(tracking) {
  if (!compiler_warning_.empty()) warnings_ = "MuJoCo compiler: " + compiler_warning_;
}

bool StabilityMonitor::Unstable(const mjData* d, double t) {
  const mjModel* m = c_.m;
  bool warned = false;
  for (int i = 0; i < mjNWARNING; ++i) warned = warned || d->warning[i].number > 0;
  const std::string warnings = warned ? DescribeWarnings(d) : std::string();
  bool finite = true;
  for (int i = 0; i < m->nq && finite; ++i) finite = std::isfinite(d->qpos[i]);
  for (int i = 0; i < m->nv && finite; ++i) finite = std::isfinite(d->qvel[i]);
  const double max_axle = tracking_->max_axle_error();
  if (warnings.empty() && finite && !(max_axle > divergence_distance_)) return false;
  ++instabilities_;
  const std::string what =
      !warnings.empty() ? warnings
      : !finite         ? std::string("non-finite state")
                        : "diverged: an axle is " + std::to_string(max_axle) + " m from the plan";
  warnings_ += (warnings_.empty() ? "" : "; ") + what + " at t = " + std::to_string(t) + " s";
  return true;
}

void StabilityMonitor::Report(const ReplayStep&, ReplayReport* report) {
  report->warnings = warnings_;
  const int count = instabilities_ + (compiler_warning_.empty() ? 0 : 1);
  AddCheck(report, "simulation_stable", count, 0, warnings_);
}

}  // namespace pathwarp
