#include "pathwarp/sim/collision_monitor.h"

#include <algorithm>

namespace pathwarp {

CollisionMonitor::CollisionMonitor(const ReplayContext& context) : c_(context) {}

void CollisionMonitor::Measure(const ReplayStep& step) {
  const mjData* d = step.d;
  const ReplayIds& ids = *c_.ids;
  for (auto& [key, state] : state_) state.seen_this_step = false;
  bool contact = false;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int role1 = ids.geom_role[con.geom1], role2 = ids.geom_role[con.geom2];
    if (role1 == kGeomGround || role2 == kGeomGround) continue;
    int vehicle = -1, obstacle = -1;
    if (role1 == kGeomObstacle) {
      vehicle = con.geom2;
      obstacle = con.geom1;
    } else if (role2 == kGeomObstacle) {
      vehicle = con.geom1;
      obstacle = con.geom2;
    } else {
      continue;
    }
    const int vehicle_role = ids.geom_role[vehicle];
    if (vehicle_role < 0 && vehicle_role != kGeomVehicle) continue;
    contact = true;
    const double depth = std::max(0.0, -con.dist);
    auto [it, inserted] = state_.try_emplace({vehicle, obstacle});
    if (inserted) {
      it->second.index = static_cast<int>(pairs_.size());
      CollisionPair pair;
      pair.vehicle_geom = mj_id2name(c_.m, mjOBJ_GEOM, vehicle);
      pair.obstacle_geom = mj_id2name(c_.m, mjOBJ_GEOM, obstacle);
      pair.first_time_s = step.t;
      pairs_.push_back(pair);
    }
    if (!it->second.in_contact && !it->second.seen_this_step) ++count_;
    it->second.seen_this_step = true;
    CollisionPair& pair = pairs_[it->second.index];
    pair.max_penetration_m = std::max(pair.max_penetration_m, depth);
    max_penetration_m_ = std::max(max_penetration_m_, depth);
    if (!first_time_s_) first_time_s_ = step.t;
  }
  for (auto& [key, state] : state_) state.in_contact = state.seen_this_step;
  if (contact) ++steps_in_contact_;
}

void CollisionMonitor::Report(const ReplayStep&, ReplayReport* report) {
  CollisionFigures& f = report->collisions;
  f.count = count_;
  f.steps_in_contact = steps_in_contact_;
  f.first_time_s = first_time_s_;
  f.max_penetration_m = max_penetration_m_;
  f.pairs = pairs_;
  AddCheck(report, "collision", count_, 0,
           pairs_.empty() ? "" : pairs_[0].vehicle_geom + " hits " + pairs_[0].obstacle_geom);
}

}  // namespace pathwarp
