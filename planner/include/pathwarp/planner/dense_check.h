// Verification of a plan between its path points: the same controls are
// integrated at `factor` times as many points, and every limit and the exact
// body rectangles against the exact obstacle polygons are checked at each.
// Between those samples the check certifies the clearance: the distance of a
// body to an obstacle is 1-Lipschitz in the body's motion, so over an
// interval whose body points move at most M the clearance stays above
// (c_j + c_j+1 - M) / 2 (c_j, c_j+1 at its ends). Where that bound is not
// positive (with a required clearance: below kClearanceBetweenSamplesShare
// of it) the interval is sampled again on grids 2, 4, 8, ... times finer,
// until it is or the sample budget ends.
#ifndef PATHWARP_PLANNER_DENSE_CHECK_H_
#define PATHWARP_PLANNER_DENSE_CHECK_H_

#include <Eigen/Core>
#include <limits>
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

  // The certificate between samples: a lower bound on the distance of every
  // body to every obstacle over the whole path, in continuous time (negative
  // where an overlap was measured or could not be excluded); +infinity when
  // obstacles are not checked.
  double min_clearance_bound = std::numeric_limits<double>::infinity();
  double bound_time = 0;       // normalized time of the interval with the least bound
  std::string bound_body;      // e.g. "trailer1 x obstacles[2]"
  int finest_factor = 0;       // samples per path interval of the finest pass run
  double max_step_motion = 0;  // largest motion of a body point between two samples
                               // of the first pass (M above)
  // no overlap at any sample, and none possible between them
  bool CollisionFree() const { return max_penetration <= 0 && min_clearance_bound >= 0; }
};

// With a required clearance c > 0 (DenseCheck's `clearance`) an interval is
// certified only when its bound reaches this share of c: the samples keep c,
// the continuous path at least half of it. Samples that keep c certify that
// on a grid where the bodies move at most c between samples; a plan that
// passes closer between its samples (a corner between two samples, each at
// the clearance) gets samples added there by the exchange method.
inline constexpr double kClearanceBetweenSamplesShare = 0.5;

// Finer passes of the certificate, each twice as fine as the one before: as
// many as keep a pass within kMaxDenseSamples samples (for the default 101
// path points and factor 10: 4 passes, 160 samples per path interval), and
// at most kMaxDenseRefinements.
constexpr int kMaxDenseRefinements = 12;
constexpr int kMaxDenseSamples = 20000;

// lambda (m (2K+1)) in the PathIntegrator layout. Obstacles are checked
// through their convex decomposition, and only when the scenario has
// collision_points > 0 (with 0 the planner ignores them: they are scenery
// for the replay).
// When `violating` is not null it receives the indices k of the samples
// (time k / (finest_factor (N - 1)): on the grid of the finest pass run)
// where a body overlaps an obstacle or a limit is exceeded by more than
// `limit_threshold` (radians): the times at which the exchange method adds
// constraint samples. With `clearance` > 0, also where a body comes closer
// than that to an obstacle (judged on the first grid); and both ends of each
// interval the certificate could not clear on the finest grid (clear: a
// bound of at least 0 without `clearance`, else kClearanceBetweenSamplesShare
// of it). Sorted, no duplicates.
DenseCheckResult DenseCheck(const Scenario& scenario, const TractorTrailerModel& model,
                            const Eigen::VectorXd& lambda, int factor = 10,
                            std::vector<int>* violating = nullptr, double limit_threshold = 0,
                            double clearance = 0);

// The same checks at one state (start and goal validation).
DenseCheckResult CheckState(const Scenario& scenario, const TractorTrailerModel& model,
                            const Eigen::VectorXd& x);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_DENSE_CHECK_H_
