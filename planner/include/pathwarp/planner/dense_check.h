// Verification of a plan between its path points: the same controls are
// integrated at `factor` times as many points, and every limit and the exact
// body rectangles against the exact obstacle polygons are checked at each.
#ifndef PATHWARP_PLANNER_DENSE_CHECK_H_
#define PATHWARP_PLANNER_DENSE_CHECK_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

struct DenseCheckResult {
  int samples = 0;                 // states checked
  double max_violation = 0;        // max of the two below (0 when feasible)
  double max_limit_excursion = 0;  // radians beyond a limit
  double max_penetration = 0;      // scenario length units of body-obstacle overlap
  // with a required clearance c > 0 (DenseCheck's `clearance`): the largest
  // overlap of the bodies grown by c with an obstacle (how much closer than c
  // a body came); 0 when every body kept c. Not part of max_violation.
  double max_clearance_shortfall = 0;
  double shortfall_time = 0;   // normalized time of the worst shortfall
  std::string shortfall_body;  // e.g. "tractor x obstacles[4]"
  double worst_time = 0;       // normalized time of the worst violation
  std::string worst;           // e.g. "steering", "jackknife1", "trailer1 x obstacles[0]"
};

// lambda (m (2K+1)) in the PathIntegrator layout. Obstacles are checked
// through their convex decomposition, and only when the scenario has
// collision_points > 0 (with 0 the planner ignores them: they are scenery
// for the replay).
// When `violating` is not null it receives the indices k of the dense
// samples (time k / (factor (N - 1))) where a body overlaps an obstacle or a
// limit is exceeded by more than `limit_threshold` (radians): the times at
// which the exchange method adds constraint samples (with `clearance` > 0,
// also where a body comes closer than that to an obstacle).
DenseCheckResult DenseCheck(const Scenario& scenario, const TractorTrailerModel& model,
                            const Eigen::VectorXd& lambda, int factor = 10,
                            std::vector<int>* violating = nullptr, double limit_threshold = 0,
                            double clearance = 0);

// The same checks at one state (start and goal validation).
DenseCheckResult CheckState(const Scenario& scenario, const TractorTrailerModel& model,
                            const Eigen::VectorXd& x);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_DENSE_CHECK_H_
