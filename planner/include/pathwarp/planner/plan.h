// A planning result as written to plan.json (see INTERFACES.md section 4).
#ifndef PATHWARP_PLANNER_PLAN_H_
#define PATHWARP_PLANNER_PLAN_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/solver.h"

namespace pathwarp {

// What the global search did (plan.json "search").
struct SearchReport {
  bool ran = false;    // a search seed was tried
  bool found = false;  // it found a path
  int expansions = 0;  // nodes expanded
  int generated = 0;   // nodes generated
  double time_ms = 0;
  double length = 0;  // of the searched path, scenario units
  int cusps = 0;
  std::string message;
};

// One seed of the portfolio and how its refinement ended (plan.json "seeds").
struct SeedAttempt {
  std::string seed;  // "search", "forward-back", ...
  SolverStatus status = SolverStatus::kMaxIterations;
  std::string message;
  int iterations = 0;
  double time_ms = 0;
};

// The cost terms of one plan (scenario units, radians, normalized time).
struct ObjectiveTerms {
  double length = 0;
  double trailer_length = 0;
  double cusps = 0;
  double cusp_sharpness = 0;
  double steering_effort = 0;
  double peak_steering_rate = 0;
  double cost = 0;  // the weighted, normalized sum J
};

// One start of the optimization stage (plan.json "optimization.starts"):
// the feasibility-only plan, or a plan refined from a length-first search
// (planner.objective.restarts).
struct OptimizeStart {
  std::string start;         // "feasible", "length-search-1", "length-search-2", ...
  bool descended = false;    // it was feasible and its descent ran
  std::string message;       // why its descent stopped, or why it did not run
  double cost = 0;           // J after its descent (the feasibility-only plan's normalizers)
  int accepted = 0;          // accepted steps of its descent
  double search_length = 0;  // of its search's path (length-search starts), scenario units
  double time_ms = 0;        // its search, refinement and descent
};

// What the optimization stage (path_optimizer.h) did (plan.json "optimization").
struct OptimizeSummary {
  bool ran = false;
  std::string message;        // why the winning start's descent stopped
  int iterations = 0;         // trial steps (of the winning start's descent)
  int accepted = 0;           // accepted steps (of the winning start's descent)
  int newton_iterations = 0;  // of the projections, summed (the winning start's)
  double time_ms = 0;         // the whole stage
  // before: the feasibility-only plan; after: the returned plan
  ObjectiveTerms before, after;
  // the metrics of the final plan (of the last accepted projection, or of the
  // winning start's refinement; the input plan's when it is returned
  // unchanged: then these stay 0)
  double end_point_error = 0;
  double max_violation = 0;
  std::string start = "feasible";     // the start the returned plan descended from
  std::vector<OptimizeStart> starts;  // every start, in order (empty from OptimizePath)
};

struct Plan {
  std::string scenario;       // scenario name
  std::string scenario_file;  // absolute path of the scenario file it came from (may be empty)
  LengthUnit units = LengthUnit::kInch;
  std::vector<std::string> state_names;
  std::vector<std::string> input_names;
  int harmonics = 0;
  Eigen::MatrixXd coefficients;  // m x (2K+1), rows: inputs, columns: [1, cos, sin, ...]
  Eigen::VectorXd t;             // N path times in [0, 1]
  Eigen::MatrixXd states;        // N x n
  Eigen::MatrixXd inputs;        // N x m
  SolverSummary summary;         // status, iterations, errors, history, time
  // which seed the refinement started from: "given" (coefficients passed in;
  // the command-line tools name it "from:NAME" or "from_plan:FILE"),
  // "segments", "search", "search-greedy", "forward-back", "back-forward",
  // "zero", "search-cautious"; empty when nothing was refined (an infeasible
  // start or goal)
  std::string seed;
  SearchReport search;
  std::vector<SeedAttempt> attempts;  // in rank order, the ones that ran
  // planner.objective's stage; when it ran, the feasibility-only plan it
  // started from (coefficients m x (2K+1), states N x n at the path points)
  OptimizeSummary optimization;
  Eigen::MatrixXd feasible_coefficients;
  Eigen::MatrixXd feasible_states;
};

// The solver's parameter vector lambda of Fourier coefficients m x (2K+1)
// (as Plan::coefficients): input-major, input i's coefficients at
// i (2K+1) .. i (2K+1) + 2K. Allocates the result.
inline Eigen::VectorXd StackedCoefficients(const Eigen::MatrixXd& coefficients) {
  Eigen::VectorXd lambda(coefficients.size());
  for (Eigen::Index i = 0; i < coefficients.rows(); ++i)
    lambda.segment(i * coefficients.cols(), coefficients.cols()) = coefficients.row(i).transpose();
  return lambda;
}

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PLAN_H_
