// Vehicle geoms other than the wheels touching the ground (a chassis
// scraping, a tipped body): ReplayReport::collisions.ground_contact_steps and
// ground_contact_geoms. Check: ground_contact (steps, threshold 0).
#ifndef PATHWARP_SIM_GROUND_CONTACT_MONITOR_H_
#define PATHWARP_SIM_GROUND_CONTACT_MONITOR_H_

#include <string>
#include <vector>

#include "pathwarp/sim/replay_monitor.h"

namespace pathwarp {

class GroundContactMonitor : public ReplayMonitor {
 public:
  explicit GroundContactMonitor(const ReplayContext& context);

  void Measure(const ReplayStep& step) override;
  void Report(const ReplayStep& final_state, ReplayReport* report) override;

 private:
  ReplayContext c_;
  int steps_ = 0;
  std::vector<std::string> geoms_;  // in the order they first touched
  std::vector<char> seen_;          // per geom
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_GROUND_CONTACT_MONITOR_H_
