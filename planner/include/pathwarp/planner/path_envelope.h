// The optimization stage's envelope (path_optimizer.h): the angles a descent
// keeps within, the caps that bound them, and the test of a path against
// those caps. The envelope holds each angle the scenario does not limit (the
// steering angle, a hitch angle, a trailer wheel angle) within the larger of
// the feasibility-only plan's peak |angle| and the vehicle's physical range
// where it gives one; a limited angle is held by the refiner's verdict. A
// steerable trailer's wheels, as the replay commands them, keep within their
// joint's stop (WheelCaps).
#ifndef PATHWARP_PLANNER_PATH_ENVELOPE_H_
#define PATHWARP_PLANNER_PATH_ENVELOPE_H_

#include <Eigen/Core>

#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

// the angles the envelope keeps: i = 0 the steering angle, 1..T the hitch
// angles, T + 1..2T the trailer wheel angles (0 for a trailer without)
int NumEnvelopeAngles(const TractorTrailerModel& model);

// angle i at path point j of `states` (n x N)
double EnvelopeAngle(const TractorTrailerModel& model, const Eigen::MatrixXd& states, int i, int j);

// the largest |angle| over the path points
Eigen::VectorXd EnvelopePeaks(const TractorTrailerModel& model, const Eigen::MatrixXd& states);

// d(angle i)/dlambda (P) at path point j of `path` (with sensitivities), for
// the angles of EnvelopePeaks
Eigen::VectorXd EnvelopeGradient(const TractorTrailerModel& model, const PathData& path, int i,
                                 int j);

// the angle (index of EnvelopePeaks) and path point where `states` exceed
// `caps` most; false when they keep within them
bool WorstEnvelopeExcess(const TractorTrailerModel& model, const Eigen::MatrixXd& states,
                         const Eigen::VectorXd& caps, int* angle, int* point);

// the envelope of the plan with peaks `peaks`: no cap where the scenario
// limits the angle (the refiner's verdict holds the limit), else the larger
// of the peak and the vehicle's physical range when it gives one
Eigen::VectorXd EnvelopeCaps(const Scenario& s, const Eigen::VectorXd& peaks);

// The caps on each steerable trailer's wheels (TrailerWheelAngle; index k =
// trailer k, +infinity where nothing caps them): the larger of the wheel
// angle the reference needs at its path points and the Ackermann angle of the
// inner wheel at the wheel angle's range (the physical one, else the limit),
// within the tolerance as every limit. The replay's model puts the joint's
// stop at that Ackermann angle plus a margin (sim/src/vehicle_layout.cc).
// The wheel angle's own limit does not hold the wheels: where the tractor's
// motion turns the trailer they need more than its Ackermann angle
// (stt-dock-011: 35.8 deg at a wheel whose joint stops at 35.7, the wheel
// angle within 30 deg).
Eigen::VectorXd WheelCaps(const Scenario& s, const TractorTrailerModel& model,
                          const Eigen::MatrixXd& reference_states, BodyMotionWork* work);

// whether a steerable trailer's wheels need more than `caps` (WheelCaps) at a
// path point of `states`
bool WheelsOutside(const Scenario& s, const TractorTrailerModel& model,
                   const Eigen::MatrixXd& states, const Eigen::VectorXd& caps,
                   BodyMotionWork* work);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PATH_ENVELOPE_H_
