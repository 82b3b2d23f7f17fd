// Solving one generated problem the way the randomized benchmark counts it:
// PlanScenario, then the exact dense check of the result run again here.
#ifndef PATHWARP_TESTS_BENCHMARKS_PROBLEM_SOLVE_H_
#define PATHWARP_TESTS_BENCHMARKS_PROBLEM_SOLVE_H_

#include <string>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"

namespace pathwarp::bench {

struct SolveOutcome {
  Plan plan;
  DenseCheckResult dense;  // DenseCheck of plan.coefficients (factor 10)
  double time_ms = 0;      // wall time of PlanScenario alone
  double cpu_ms = 0;       // CPU time of the process during it (all its threads)
  // PlanScenario threw std::invalid_argument (a generator bug): its message
  std::string invalid;
  // converged, dense max_violation <= tolerance and no penetration at all
  bool solved = false;
  // "solved", "invalid", the solver status name, or "penetration" (converged
  // with overlap), "dense" (converged, dense violation above tolerance)
  std::string verdict;
};

SolveOutcome SolveProblem(const Scenario& scenario);

}  // namespace pathwarp::bench

#endif  // PATHWARP_TESTS_BENCHMARKS_PROBLEM_SOLVE_H_
