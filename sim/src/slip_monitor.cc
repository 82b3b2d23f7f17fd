#include "pathwarp/sim/slip_monitor.h"

#include <algorithm>
#include <cmath>

#include "pathwarp/sim/contact_slip.h"

namespace pathwarp {

SlipMonitor::SlipMonitor(const ReplayContext& context, double max_slip)
    : c_(context), max_slip_(max_slip) {
  const int W = c_.map->num_wheels();
  for (int i = 0; i < W; ++i) f_.wheels.push_back(c_.map->wheels()[i].layout->body);
  f_.max_slip_mps.assign(W, 0);
  f_.off_ground_s.assign(W, 0);
  on_ground_.assign(W, 0);
}

void SlipMonitor::Measure(const ReplayStep& step) {
  const mjModel* m = c_.m;
  const mjData* d = step.d;
  const ReplayIds& ids = *c_.ids;
  std::fill(on_ground_.begin(), on_ground_.end(), 0);
  step_max_ = 0;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int role1 = ids.geom_role[con.geom1], role2 = ids.geom_role[con.geom2];
    int wheel = -1;
    if (role1 == kGeomGround && role2 >= 0) wheel = role2;
    if (role2 == kGeomGround && role1 >= 0) wheel = role1;
    if (wheel < 0) continue;
    on_ground_[wheel] = 1;
    const int body = ids.wheel_body[wheel];
    const ContactSlip slip = SlipFromConstraintVelocity(m, d, c, body);
    const ContactSlip check = SlipFromBodyVelocity(m, d, c, body);
    f_.max_cross_check_difference_mps =
        std::max({f_.max_cross_check_difference_mps, std::abs(slip.lateral - check.lateral),
                  std::abs(slip.longitudinal - check.longitudinal)});
    f_.max_lateral_mps = std::max(f_.max_lateral_mps, std::abs(slip.lateral));
    f_.max_longitudinal_mps = std::max(f_.max_longitudinal_mps, std::abs(slip.longitudinal));
    f_.max_slip_mps[wheel] =
        std::max({f_.max_slip_mps[wheel], std::abs(slip.lateral), std::abs(slip.longitudinal)});
    step_max_ = std::max({step_max_, std::abs(slip.lateral), std::abs(slip.longitudinal)});
  }
  for (size_t i = 0; i < on_ground_.size(); ++i) {
    if (!on_ground_[i]) f_.off_ground_s[i] += c_.dt;
  }
}

void SlipMonitor::Report(const ReplayStep&, ReplayReport* report) {
  double worst = -1;
  for (size_t i = 0; i < f_.wheels.size(); ++i) {
    if (f_.max_slip_mps[i] > worst) {
      worst = f_.max_slip_mps[i];
      f_.worst_wheel = f_.wheels[i];
    }
  }
  report->slip = f_;
  AddCheck(report, "max_slip", std::max(f_.max_lateral_mps, f_.max_longitudinal_mps), max_slip_,
           "worst wheel: " + f_.worst_wheel);
}

}  // namespace pathwarp
