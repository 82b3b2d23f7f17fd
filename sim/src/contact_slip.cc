#include "pathwarp/sim/contact_slip.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace pathwarp {
namespace {

// rolling and lateral unit vectors of the wheel at the contact
void WheelDirections(const mjData* d, const mjContact& c, int wheel_body, mjtNum forward[3],
                     mjtNum lateral[3]) {
  const mjtNum* R = d->xmat + 9 * wheel_body;
  const mjtNum axle[3] = {R[1], R[4], R[7]};
  const mjtNum* n = c.frame;
  mju_cross(forward, axle, n);
  mju_normalize3(forward);
  mju_cross(lateral, n, forward);
  mju_normalize3(lateral);
}

int OtherBody(const mjModel* m, const mjContact& c, int wheel_body) {
  const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
  if (b1 != wheel_body && b2 != wheel_body) {
    throw std::invalid_argument("contact slip: body " + std::to_string(wheel_body) +
                                " is not part of the contact");
  }
  return b1 == wheel_body ? b2 : b1;
}

// velocity (world) of body b's material point at p
void PointVelocity(const mjModel* m, const mjData* d, int b, const mjtNum p[3], mjtNum v[3]) {
  if (b == 0) {  // the world (the ground) does not move: the same zero, cheaper
    mju_zero3(v);
    return;
  }
  mjtNum vel[6], arm[3];
  mj_objectVelocity(m, d, mjOBJ_BODY, b, vel, 0);  // world frame, at the body origin
  mju_sub3(arm, p, d->xpos + 3 * b);
  mju_cross(v, vel, arm);
  mju_addTo3(v, vel + 3);
}

}  // namespace

ContactSlip SlipFromConstraintVelocity(const mjModel* m, const mjData* d, int contact,
                                       int wheel_body) {
  const mjContact& c = d->contact[contact];
  OtherBody(m, c, wheel_body);
  if (m->opt.cone != mjCONE_ELLIPTIC) {
    throw std::invalid_argument("contact slip: needs elliptic friction cones");
  }
  if (c.efc_address < 0 || c.dim < 3) {
    throw std::invalid_argument("contact slip: contact " + std::to_string(contact) +
                                " has no tangential constraint rows");
  }
  // efc rows: velocity of geom2's body relative to geom1's, in the contact frame
  const double sign = m->geom_bodyid[c.geom2] == wheel_body ? 1.0 : -1.0;
  const mjtNum* vel = d->efc_vel + c.efc_address;
  mjtNum v[3];
  for (int i = 0; i < 3; ++i) v[i] = sign * (vel[1] * c.frame[3 + i] + vel[2] * c.frame[6 + i]);
  mjtNum forward[3], lateral[3];
  WheelDirections(d, c, wheel_body, forward, lateral);
  return {mju_dot3(v, forward), mju_dot3(v, lateral)};
}

ContactSlip SlipFromBodyVelocity(const mjModel* m, const mjData* d, int contact, int wheel_body) {
  const mjContact& c = d->contact[contact];
  const int other = OtherBody(m, c, wheel_body);
  mjtNum v_wheel[3], v_other[3], v[3];
  PointVelocity(m, d, wheel_body, c.pos, v_wheel);
  PointVelocity(m, d, other, c.pos, v_other);
  mju_sub3(v, v_wheel, v_other);
  // tangential part only
  mju_addToScl3(v, c.frame, -mju_dot3(v, c.frame));
  mjtNum forward[3], lateral[3];
  WheelDirections(d, c, wheel_body, forward, lateral);
  return {mju_dot3(v, forward), mju_dot3(v, lateral)};
}

}  // namespace pathwarp
