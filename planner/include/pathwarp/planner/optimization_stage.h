// The optimization stage of the planning pipeline (seed -> refine ->
// optimize -> sample; plan_scenario.cc): the descent of the feasibility-only
// plan (OptimizePath, path_optimizer.h) and, beside it within the same time
// budget, the descents from other starts that length-first searches find.
#ifndef PATHWARP_PLANNER_OPTIMIZATION_STAGE_H_
#define PATHWARP_PLANNER_OPTIMIZATION_STAGE_H_

#include <Eigen/Core>

#include "pathwarp/planner/hybrid_astar.h"
#include "pathwarp/planner/path_refiner.h"
#include "pathwarp/planner/plan.h"

namespace pathwarp {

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

#endif  // PATHWARP_PLANNER_OPTIMIZATION_STAGE_H_
