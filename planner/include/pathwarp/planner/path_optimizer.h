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
// it left most becomes a blocking direction.
//
// The cost J(lambda) = sum_k w_k T_k(lambda) / n_k, with the terms T_k on the
// path points t_j of the refiner's integrator (h = 1 / (N - 1)):
//   length          sum_j rho(p_{j+1} - p_j), p the tractor's rear-axle
//                   midpoint, rho(d) = sqrt(|d|^2 + eps^2) - eps, eps = 1e-6 wheelbase
//   trailer_length  the same for the last trailer's axle midpoint
//   cusps           sum_j rho_c(s_{j+1} - s_j) / 2 with s_j = tanh(u1_j / u_eps),
//                   u_eps = 25 % of the reference plan's mean |u1|, rho_c as rho
//                   with eps = 0.001:
//                   each change of direction counts about 1 (the rest-to-rest
//                   ends add a constant 1)
//   cusp_sharpness  sum_j rho_c(s_{j+1} - s_j) / 2 (phi_j^2 + phi_{j+1}^2) / 2:
//                   the steering angle squared where the direction changes
//   steering_effort sum_j w_j |u_{2..m}(t_j)|^2, trapezoid weights w_j (the
//                   integral of the squared steering rates over normalized time)
//   peak_steering_rate (sum_j w_j sum_i (u_ij^2 + e^2)^{p/2})^{1/p}, p = 16,
//                   over the steering-rate inputs i >= 1 (a smooth maximum)
// and the normalizers n_k = max(T_k(lambda_0), floor_k) fixed at the
// feasibility-only plan lambda_0 (floors: a wheelbase for the lengths, 1 for
// the cusps, 0.01 rad^2 for the sharpness, 1 rad^2 for the effort and 1 rad
// for the peak rate), so that the weights are unitless. The analytic gradient
// uses the integrator's forward sensitivities (tested against finite
// differences in tests/planner/path_optimizer_test.cc).
#ifndef PATHWARP_PLANNER_PATH_OPTIMIZER_H_
#define PATHWARP_PLANNER_PATH_OPTIMIZER_H_

#include <Eigen/Core>
#include <functional>
#include <string>

#include "pathwarp/planner/hybrid_astar.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/path_refiner.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

// Workspace of PathCost::Evaluate (create one per thread).
struct PathCostWorkspace {
  PathData path;
  Eigen::VectorXd phi, u;
  Eigen::Matrix<double, 2, Eigen::Dynamic> dp_dx;
  Eigen::MatrixXd positions;  // 2 x N of the body being measured
  Eigen::MatrixXd dpos;       // 2 x P per path point (reused)
  Eigen::MatrixXd dpos_prev;
};

class PathCost {
 public:
  // `integrator` (of `model`) must outlive the cost. The normalizers come
  // from `reference` (the feasibility-only plan, P coefficients).
  PathCost(const TractorTrailerModel& model, const PathIntegrator& integrator,
           const ObjectiveSettings& weights, Eigen::VectorXd x0, const Eigen::VectorXd& reference);

  PathCostWorkspace CreateWorkspace() const;

  // The terms and J at lambda; when `gradient` is not null it receives dJ/dlambda
  // (P, resized on first use). Allocates nothing after the first call.
  ObjectiveTerms Evaluate(const Eigen::VectorXd& lambda, PathCostWorkspace* ws,
                          Eigen::VectorXd* gradient = nullptr) const;

  const ObjectiveTerms& normalizers() const { return norm_; }

 private:
  ObjectiveTerms Terms(const Eigen::VectorXd& lambda, PathCostWorkspace* ws,
                       Eigen::VectorXd* gradient) const;
  // polygon length of body b's axle midpoint; adds weight * dL/dlambda
  double BodyLength(int body, PathCostWorkspace* ws, double weight,
                    Eigen::VectorXd* gradient) const;

  const TractorTrailerModel* model_;
  const PathIntegrator* integrator_;
  ObjectiveSettings weights_;
  Eigen::VectorXd x0_;
  double length_eps_ = 0;  // rho's smoothing, scenario units
  double speed_eps_ = 0;   // u_eps of the direction indicator
  ObjectiveTerms norm_;    // n_k (cost unused)
};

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

// The pipeline stage (plan_scenario.cc, after the refinement): when plan->summary is converged and
// the scenario's planner.objective is enabled, records the feasibility-only plan in
// plan->feasible_coefficients and plan->feasible_states and descends from it (OptimizePath) for
// min(objective.time_budget, time_left_s) seconds. Beside it, within the same seconds, the other
// starts (objective.restarts), taken one at a time by a second thread and, once its descent has
// ended, by this one: for each a length-first Hybrid A* search (no extra cost for reversing, a less
// inflated heuristic than the seed stage's), fitted and refined as the seed stage does (the narrow
// collision scale, then `refiner`'s verdict), and descended under the feasibility-only plan's
// normalizers and envelope. *lambda becomes the cheapest converged plan of all starts (ties: the
// earlier start); plan->optimization holds the winner's descent, every start in `starts`, and, when
// the plan changed, the new end-point error and dense violation go to plan->summary. Otherwise does
// nothing.
void RunOptimizationStage(const PathRefiner& refiner, double time_left_s, Eigen::VectorXd* lambda,
                          Plan* plan);

// The options of other start k's length-first search (k = 0, 1, ...;
// `trailers`: the vehicle has any) within time_limit_s: costs close to the
// path length (reversing costs what driving forward does, a direction change
// half a width), the heuristic inflated 1.5x first, then 1x for a car; with
// trailers the second search inflates it 2x as the seed stage does (at 1x it
// found no path in time on 13 of the benchmark's 28 trailer problems:
// docs/performance.md).
HybridAStarOptions LengthSearchOptions(int k, bool trailers, double time_limit_s);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PATH_OPTIMIZER_H_
