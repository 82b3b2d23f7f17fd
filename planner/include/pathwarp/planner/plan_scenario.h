// The whole planning job for one scenario: build the kinematic model, the
// Fourier path space, the constraints and the initial guess; solve; sample
// the result at the path points.
#ifndef PATHWARP_PLANNER_PLAN_SCENARIO_H_
#define PATHWARP_PLANNER_PLAN_SCENARIO_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"

namespace pathwarp {

// State and input names in planner order, as in plan.json:
// x, y, steering, heading, trailer1_heading, ..., trailer1_steering, ...
// and speed, steering_rate, trailer1_steering_rate, ...
// (trailer numbers count all trailers, from 1 at the tractor).
std::vector<std::string> StateNames(const VehicleGeometry& vehicle);
std::vector<std::string> InputNames(const VehicleGeometry& vehicle);

// Semantic checks that do not depend on the file format (positive lengths,
// state sizes, limits). Returns an empty string when valid, otherwise
// "key: problem" for the first problem found (key as in the YAML file, e.g.
// "vehicle.trailers[0].length: expected a positive number, got -3").
std::string ValidateScenario(const Scenario& scenario);

// Plans `scenario` as a pipeline: seed (seed_portfolio.h: the scenario's own
// guess first, then the global search and the other automatic seeds),
// refine (path_refiner.h: Newton, then the dense check with the exchange
// method), and sample the winner at the path points. `initial_coefficients`
// (m x (2K+1)), when not null, is the first seed (chaining from an earlier
// plan); a different shape throws std::invalid_argument. Throws
// std::invalid_argument when ValidateScenario fails. Non-convergence is not
// an exception: see plan.summary.status; an infeasible start or goal gives
// status kInfeasible with the reason, and nothing is searched.
// plan.summary.solve_time_ms is the whole job; plan.search the search's part.
Plan PlanScenario(const Scenario& scenario, const Eigen::MatrixXd* initial_coefficients = nullptr);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PLAN_SCENARIO_H_
