// From a searched path to path-space coefficients: the segments of a
// HybridAStarResult (constant direction and wheel angles) are given a time
// law over normalized time -- each run between two cusps a smooth speed
// profile that starts and ends at rest, wheel angles changing by smooth
// ramps at the segment boundaries, at the cusps and at both ends -- and the
// input profiles are fitted to the Fourier basis by least squares: the
// front-wheel speed directly, the steering (and trailer wheel) angles as
// angles, whose fit is then differentiated term by term into the rate
// inputs, so that the integrated angles follow the search's.
#ifndef PATHWARP_PLANNER_SEED_FIT_H_
#define PATHWARP_PLANNER_SEED_FIT_H_

#include <Eigen/Core>
#include <vector>

#include "pathwarp/planner/fourier_basis.h"
#include "pathwarp/planner/hybrid_astar.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

// Coefficients lambda (m M, PathIntegrator layout) whose inputs drive
// `model` along `segments` from `start`, with the wheel angles going from
// their values in `start` to those in `goal`. `segments` must not be empty
// (std::invalid_argument otherwise). Allocates; not for inner loops.
Eigen::VectorXd FitSearchSeed(const std::vector<SearchSegment>& segments,
                              const TractorTrailerModel& model, const Eigen::VectorXd& start,
                              const Eigen::VectorXd& goal, const FourierBasis& basis);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_SEED_FIT_H_
