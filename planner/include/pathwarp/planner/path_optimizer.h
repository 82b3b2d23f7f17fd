// The optimization stage of the planning pipeline (seed -> refine ->
// optimize -> sample): once the refiner has a converged, dense-checked plan,
// descend the cost of planner.objective over the plans that still reach the
// goal. Each step moves along a descent direction (L-BFGS on the accepted
// steps, else the negative gradient) projected onto the null space of the
// equality Jacobian G = d[x(1) - x_f ; E lambda]/dlambda and of the
// "blocking" directions (below), in the solver's scaled coefficients; Newton
// with the minimum-norm step on those equality rows brings the trial back to
// the end point, and the refiner itself then projects it onto the
// constraints (PathRefiner::Refine: Newton with the penalties, the dense
// check with the refiner's clearance rule, the exchange method). A step is
// accepted only when that verdict is converged, the cost decreased and the
// plan stays in its envelope (below);
// otherwise the step length shrinks, and when the refiner's Newton had to
// push the trial back, that push (the normal of a limit or an obstacle in
// the way) becomes a blocking direction. The stage stops when no step length
// improves the cost, the improvement stalls, or the time budget ends. The
// plan is never left infeasible: *lambda changes only to an accepted
// (converged) iterate.
//
// The envelope: an angle the scenario does not limit (the steering angle,
// a hitch angle, a trailer wheel angle) keeps, at every path point, within
// the larger of the feasibility-only plan's peak |angle| and the vehicle's
// physical range where it gives one (vehicle.tractor.max_steering,
// trailers[].max_steering); a limited angle is held by the refiner's verdict.
// Without it the shortest plan of a car without a steering limit steers as
// far as the model allows, which no real linkage can (car-parallel-park's
// replay). When a trial leaves the envelope, the gradient of the angle where
// it left most becomes a blocking direction (path_envelope.h).
//
// The cost and its gradient: path_cost.h. The stage that runs this descent
// from the feasibility-only plan and from other starts:
// optimization_stage.h.
#ifndef PATHWARP_PLANNER_PATH_OPTIMIZER_H_
#define PATHWARP_PLANNER_PATH_OPTIMIZER_H_

#include <Eigen/Core>
#include <functional>
#include <string>

#include "pathwarp/planner/path_cost.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/path_refiner.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

// One trial step of the descent, before its projection back onto the
// equality rows (OptimizeOptions::trial_callback).
struct OptimizeTrial {
  int iteration = 0;           // 1, 2, ...: OptimizeSummary::iterations so far
  double length = 0;           // of the step, in the scaled coefficients
  double end_point_error = 0;  // max |x(1) - goal| at the trial point
};

struct OptimizeOptions {
  double time_budget_s = 1;  // wall clock of the whole stage (> 0)
  int max_iterations = 200;  // trial steps
  // first and smallest step lengths in the scaled coefficients (the solver's
  // lambda_i / s_i); the length grows by 1.5 after an accepted step and
  // shrinks by 0.3 after a rejected one; below the minimum the stage stops
  double initial_step = 0.5;
  double min_step = 1e-3;
  // stop after `patience` accepted steps in a row that each improved J by
  // less than this share
  double min_relative_improvement = 1e-4;
  int patience = 3;
  // each Newton run of the refiner on a trial takes at most this many
  // iterations: a trial it cannot bring back within the constraints by then
  // is rejected and the step shrinks (docs/method.md)
  int trial_newton_iterations = 25;
  // called at every trial step when set (diagnostics, tests): the step runs
  // along the null space of the end-point Jacobian, so the end point moves
  // only to second order in its length
  std::function<void(const OptimizeTrial&)> trial_callback;

  // true when every field is in range; otherwise false, with "key: expected
  // X, got Y" in *error when not null (pathwarp/planner/is_valid.h).
  bool IsValid(std::string* error = nullptr) const;
};

// OptimizePath's messages when nothing ran: its start leaves the reference's
// envelope, or comes closer to an obstacle than the trials may (the required
// clearance, or the reference's own where that is less).
inline constexpr char kOptimizeStartOutside[] = "the start leaves the reference's envelope";
inline constexpr char kOptimizeStartTooClose[] =
    "the start comes closer to an obstacle than the reference and the required clearance";

// ObjectiveTerms and OptimizeSummary: plan.h (plan.json "optimization").

// Optimizes *lambda (P, converged and dense-checked by `refiner`) under
// `weights`; *lambda is changed only to accepted, converged iterates.
// Throws std::invalid_argument for invalid options or a wrong-sized lambda.
OptimizeSummary OptimizePath(const PathRefiner& refiner, const ObjectiveSettings& weights,
                             Eigen::VectorXd* lambda, const OptimizeOptions& options);

// The same from another start: the cost's normalizers and the envelope come
// from `reference` (P, the feasibility-only plan) instead of *lambda, so that
// descents from several starts compare by one cost. When the start *lambda
// leaves the reference's envelope nothing runs: the message says so and
// *lambda is unchanged.
OptimizeSummary OptimizePath(const PathRefiner& refiner, const ObjectiveSettings& weights,
                             const Eigen::VectorXd& reference, Eigen::VectorXd* lambda,
                             const OptimizeOptions& options);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PATH_OPTIMIZER_H_
