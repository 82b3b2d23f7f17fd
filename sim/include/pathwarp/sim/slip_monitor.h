// Wheel slip (ReplayReport::slip): at every wheel-ground contact, the
// velocity of the wheel's material point relative to the ground
// (contact_slip.h, from the constraint velocities, cross-checked against the
// body velocities), and the time each wheel spends off the ground.
// Check: max_slip (lateral or longitudinal, any wheel, any time).
#ifndef PATHWARP_SIM_SLIP_MONITOR_H_
#define PATHWARP_SIM_SLIP_MONITOR_H_

#include <vector>

#include "pathwarp/sim/replay_monitor.h"

namespace pathwarp {

class SlipMonitor : public ReplayMonitor {
 public:
  // max_slip: the check's threshold (m/s)
  SlipMonitor(const ReplayContext& context, double max_slip);

  void Measure(const ReplayStep& step) override;
  // the largest lateral or longitudinal slip of any wheel on the ground in
  // the last step measured (m/s; 0 without ground contact)
  double step_max_slip() const { return step_max_; }
  void Report(const ReplayStep& final_state, ReplayReport* report) override;

 private:
  double step_max_ = 0;
  ReplayContext c_;
  double max_slip_;
  SlipFigures f_;
  std::vector<char> on_ground_;  // per wheel, this step
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_SLIP_MONITOR_H_
