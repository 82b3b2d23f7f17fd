// What the figures of a plan (figures.h) share: the input checks, the title
// line, and the top view's content in data coordinates (the path figure's,
// whose frame the traces figure extends). Private to the tools library.
#ifndef PATHWARP_TOOLS_SRC_FIGURE_PLAN_H_
#define PATHWARP_TOOLS_SRC_FIGURE_PLAN_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/tools/figures.h"

namespace pathwarp::figure {

// throws std::invalid_argument unless `options` are valid and the plan's and
// the scenario's shapes match (figures.h, RenderPathFigure)
void CheckInput(const Scenario& scenario, const Plan& plan, const FigureOptions& options);

// the scenario's name, else the plan's, else "plan"
std::string ScenarioName(const Scenario& scenario, const Plan& plan);

// "converged, 9 iterations, end-point error 0.004, max violation 0 (inch)"
std::string StatusLine(const Scenario& scenario, const Plan& plan);

// true when `p` has corners and all of them are finite
bool AllFinite(const Polygon& p);

// everything the path figure shows, in data coordinates
struct PathFigureData {
  int num_bodies = 1;
  std::vector<int> outline_rows;                     // path points with an outline
  std::vector<std::vector<Polygon>> outlines;        // [row][body], empty polygon: not finite
  std::vector<std::vector<Eigen::Vector2d>> traces;  // [body]: finite axle midpoints
  // [body]: the feasibility-only plan's axle midpoints (plan.feasible_states,
  // when the optimization stage ran), drawn faint and dashed
  std::vector<std::vector<Eigen::Vector2d>> feasible_traces;
  // arrows on the tractor's trace: position and unit direction of motion
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> arrows;
  std::vector<Polygon> start, goal;  // [body]
  Eigen::AlignedBox2d frame;         // data range to show
};

// the path figure's content for a plan that passed CheckInput
PathFigureData ComputePathData(const Scenario& scenario, const Plan& plan,
                               const FigureOptions& options);

}  // namespace pathwarp::figure

#endif  // PATHWARP_TOOLS_SRC_FIGURE_PLAN_H_
