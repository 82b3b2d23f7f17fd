#include "pathwarp/sim/ground_contact_monitor.h"

namespace pathwarp {

GroundContactMonitor::GroundContactMonitor(const ReplayContext& context)
    : c_(context), seen_(context.m->ngeom, 0) {}

void GroundContactMonitor::Measure(const ReplayStep& step) {
  const mjData* d = step.d;
  const ReplayIds& ids = *c_.ids;
  bool contact = false;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    int other = -1;
    if (ids.geom_role[con.geom1] == kGeomGround) other = con.geom2;
    if (ids.geom_role[con.geom2] == kGeomGround) other = con.geom1;
    if (other < 0 || ids.geom_role[other] != kGeomVehicle) continue;
    contact = true;
    if (!seen_[other]) {
      seen_[other] = 1;
      geoms_.push_back(mj_id2name(c_.m, mjOBJ_GEOM, other));
    }
  }
  if (contact) ++steps_;
}

void GroundContactMonitor::Report(const ReplayStep&, ReplayReport* report) {
  report->collisions.ground_contact_steps = steps_;
  report->collisions.ground_contact_geoms = geoms_;
  AddCheck(report, "ground_contact", steps_, 0,
           geoms_.empty() ? "" : geoms_[0] + " touches the ground");
}

}  // namespace pathwarp
