// A planning result as written to plan.json (see INTERFACES.md section 4).
#ifndef PATHWARP_PLANNER_PLAN_H_
#define PATHWARP_PLANNER_PLAN_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/solver.h"

namespace pathwarp {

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
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PLAN_H_
