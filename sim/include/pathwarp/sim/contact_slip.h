// Slip of a wheel at one of its ground contacts: the velocity of the wheel's
// material point at the contact, relative to the ground, split into the
// wheel's rolling direction (longitudinal) and its axle direction (lateral).
//
// The wheel bodies of the generated model (mjcf_builder.h) spin about their
// own y axis, so the axle direction a is the body frame's y axis in the world
// and the rolling direction is a x n for the contact normal n.
#ifndef PATHWARP_SIM_CONTACT_SLIP_H_
#define PATHWARP_SIM_CONTACT_SLIP_H_

#include <mujoco/mujoco.h>

namespace pathwarp {

struct ContactSlip {
  double longitudinal = 0;  // m/s, signed along the rolling direction
  double lateral = 0;       // m/s, signed along the axle (body +y)
};

// From the contact's constraint-space velocities: with elliptic cones, rows
// 1 and 2 of the contact in efc_vel are the relative velocity along the
// contact frame's tangents (J qvel). Needs the contact in the constraint
// set (efc_address >= 0, dim >= 3) and efc_vel up to date (after mj_step1 or
// mj_forward); throws std::invalid_argument otherwise or for a pyramidal
// cone model. `wheel_body` is the body of one of the contact's geoms.
ContactSlip SlipFromConstraintVelocity(const mjModel* m, const mjData* d, int contact,
                                       int wheel_body);

// Independent cross-check: mj_objectVelocity of the wheel body, moved to the
// contact point, minus the other body's velocity there (the ground is at
// rest), projected the same way.
ContactSlip SlipFromBodyVelocity(const mjModel* m, const mjData* d, int contact, int wheel_body);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_CONTACT_SLIP_H_
