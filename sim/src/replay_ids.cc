#include "pathwarp/sim/replay_ids.h"

#include <stdexcept>
#include <string>

#include "pathwarp/sim/mujoco_model.h"

namespace pathwarp {

ReplayIds FindReplayIds(const mjModel* m, const VehicleLayout& layout, const WheelCommandMap& map) {
  ReplayIds ids;
  std::vector<const BodyLayout*> bodies = {&layout.tractor};
  for (const BodyLayout& b : layout.trailers) bodies.push_back(&b);
  for (const BodyLayout* b : bodies) {
    ids.bodies.push_back(RequireId(m, mjOBJ_BODY, b->body));
    ids.axle_sites.push_back(RequireId(m, mjOBJ_SITE, b->axle_site));
    if (!b->hitch_joint.empty()) {
      const int j = RequireId(m, mjOBJ_JOINT, b->hitch_joint);
      ids.hitch_qpos.push_back(m->jnt_qposadr[j]);
      ids.hitch_range.push_back(b->hitch_range);
    }
  }
  ids.steer_joint_flag.assign(m->njnt, 0);
  ids.hitch_joint_flag.assign(m->njnt, 0);
  for (const BodyLayout& b : layout.trailers) {
    ids.hitch_joint_flag[RequireId(m, mjOBJ_JOINT, b.hitch_joint)] = 1;
  }
  ids.ground = RequireId(m, mjOBJ_GEOM, layout.ground_geom);
  ids.geom_role.assign(m->ngeom, kGeomOther);
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != 0) ids.geom_role[g] = kGeomVehicle;
  }
  ids.geom_role[ids.ground] = kGeomGround;
  for (const auto& parts : layout.obstacle_geoms) {
    for (const std::string& name : parts)
      ids.geom_role[RequireId(m, mjOBJ_GEOM, name)] = kGeomObstacle;
  }
  for (int i = 0; i < map.num_wheels(); ++i) {
    const WheelCommandMap::Wheel& w = map.wheels()[i];
    ids.wheel_body.push_back(RequireId(m, mjOBJ_BODY, w.layout->body));
    const int geom = RequireId(m, mjOBJ_GEOM, w.layout->body);
    ids.wheel_geom.push_back(geom);
    ids.geom_role[geom] = i;
    if (w.layout->steer_joint.empty()) {
      ids.steer_qpos.push_back(-1);
      ids.steer_dof.push_back(-1);
      ids.steer_joint.push_back(-1);
      ids.steer_actuator.push_back(-1);
      ids.steer_range.push_back(0);
    } else {
      const int j = RequireId(m, mjOBJ_JOINT, w.layout->steer_joint);
      ids.steer_joint_flag[j] = 1;
      ids.steer_joint.push_back(j);
      ids.steer_qpos.push_back(m->jnt_qposadr[j]);
      ids.steer_dof.push_back(m->jnt_dofadr[j]);
      ids.steer_actuator.push_back(RequireId(m, mjOBJ_ACTUATOR, w.layout->steer_actuator));
      ids.steer_range.push_back(m->jnt_range[2 * j + 1]);
    }
    ids.drive_actuator.push_back(w.layout->drive_actuator.empty()
                                     ? -1
                                     : RequireId(m, mjOBJ_ACTUATOR, w.layout->drive_actuator));
    if (w.body == 0 && !w.layout->steer_joint.empty()) {
      (w.layout->left ? ids.front_left : ids.front_right) = i;
    }
  }
  if (ids.front_left < 0 || ids.front_right < 0) {
    throw std::invalid_argument("replay: the model has no steered front wheels");
  }
  return ids;
}

}  // namespace pathwarp
