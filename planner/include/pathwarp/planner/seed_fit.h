// From a searched path to path-space coefficients: the segments of a
// HybridAStarResult (constant direction and wheel angles) are given a time
// law over normalized time -- each run between two cusps a smooth speed
// profile that starts and ends at rest, wheel angles changing by smooth
// ramps at the segment boundaries, at the cusps and at both ends -- and the
// input profiles are fitted to the Fourier basis by least squares: the
// front-wheel speed directly, the steering (and trailer wheel) angles as
// angles, whose fit is then differentiated term by term into the rate
// inputs, so that the integrated angles follow the search's. A
// Levenberg-Marquardt fit then pulls the integrated path itself onto the
// reference the time law drives (open-loop errors of the input fit grow along
// the path: a heading error of a few degrees is metres at the end of a long
// maneuver), with the goal as the weighted last point: the reference's miss
// of the goal (the search stops within its goal region) is blended in over
// the last run.
#ifndef PATHWARP_PLANNER_SEED_FIT_H_
#define PATHWARP_PLANNER_SEED_FIT_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pathwarp/planner/fourier_basis.h"
#include "pathwarp/planner/hybrid_astar.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

struct SeedFitOptions {
  // Levenberg-Marquardt iterations of the path fit (0: the input fit only)
  int tracking_iterations = 12;
  // weight of the goal against one path point of the reference
  double end_weight = 5;
  // linear equalities E lambda = 0 the refinement imposes (rest to rest;
  // PathProblem::linear_equalities), held by the path fit too, so that the
  // refinement's projection onto them does not move the fitted path;
  // 0 rows: none
  Eigen::MatrixXd linear_equalities;

  // true when every field is in range; otherwise false, with "key: expected
  // X, got Y" in *error when not null (pathwarp/planner/is_valid.h).
  bool IsValid(std::string* error = nullptr) const;
};

// Coefficients lambda (m M, PathIntegrator layout) whose inputs drive
// `model` along `segments` from `start`, with the wheel angles going from
// their values in `start` to those in `goal`. `integrator` must integrate
// `model` (its basis and path points are the fit's). `segments` must not be
// empty and `options` valid (std::invalid_argument otherwise). Allocates;
// not for inner loops.
Eigen::VectorXd FitSearchSeed(const std::vector<SearchSegment>& segments,
                              const TractorTrailerModel& model, const Eigen::VectorXd& start,
                              const Eigen::VectorXd& goal, const PathIntegrator& integrator,
                              const SeedFitOptions& options = {});

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_SEED_FIT_H_
