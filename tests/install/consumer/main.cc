// A project outside pathwarp that links the installed planner through
// find_package(pathwarp) and plans a parallel park.
#include <cstdio>

#include "pathwarp/planner/plan_scenario.h"
int main() {
  pathwarp::Scenario s;
  s.vehicle.tractor = {2.7, 4.5, 1.8, 0.9, 0.3, 1.5, 0, ""};
  s.start = Eigen::VectorXd::Zero(4);
  s.goal = Eigen::VectorXd::Zero(4);
  s.goal << 0, 2, 0, 0;
  s.planner.harmonics = 5;
  s.planner.initial_guess.segments = {{0.5, 8, 0, {}}, {1.0, -8, 0, {}}};
  const pathwarp::Plan p = pathwarp::PlanScenario(s);
  std::printf("%s %d\n", pathwarp::SolverStatusName(p.summary.status), p.summary.iterations);
  return p.summary.status == pathwarp::SolverStatus::kConverged ? 0 : 1;
}
