// Simulator health (ReplayReport::warnings): MuJoCo's warnings, non-finite
// states and divergence from the plan, each of which stops the replay, and
// the model compiler's warnings. Check: simulation_stable (instabilities,
// threshold 0).
#ifndef PATHWARP_SIM_STABILITY_MONITOR_H_
#define PATHWARP_SIM_STABILITY_MONITOR_H_

#include <string>

#include "pathwarp/sim/replay_monitor.h"
#include "pathwarp/sim/tracking_monitor.h"

namespace pathwarp {

class StabilityMonitor : public ReplayMonitor {
 public:
  // compiler_warning: MuJoCo's compiler warning for the model ("" when
  // none); divergence_distance (m): any axle farther from the plan (as
  // `tracking` last measured it) stops the replay
  StabilityMonitor(const ReplayContext& context, std::string compiler_warning,
                   double divergence_distance, const TrackingMonitor* tracking);

  void Measure(const ReplayStep&) override {}
  // after mj_step2 of the step measured at time t (s since the plan
  // started): true when the replay must stop
  bool Unstable(const mjData* d, double t);
  void Report(const ReplayStep& final_state, ReplayReport* report) override;

  int instabilities() const { return instabilities_; }

 private:
  ReplayContext c_;
  std::string compiler_warning_;
  double divergence_distance_;
  const TrackingMonitor* tracking_;
  int instabilities_ = 0;
  std::string warnings_;
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_STABILITY_MONITOR_H_
