// A project outside pathwarp that links the installed sim library through
// find_package(pathwarp COMPONENTS planner sim): plans a car's parallel park
// (as scenarios/car-parallel-park.yaml) and replays it in MuJoCo.
#include <cstdio>

#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/sim/replay.h"

int main() {
  pathwarp::Scenario s;
  s.name = "consumer-park";
  s.units = pathwarp::LengthUnit::kMeter;
  s.vehicle.tractor = {2.7, 4.5, 1.8, 0.9, 0.32, 1.55, 0, ""};
  s.start = Eigen::VectorXd::Zero(4);
  s.goal = Eigen::VectorXd::Zero(4);
  s.goal << 0, 2.2, 0, 0;
  s.planner.harmonics = 10;
  s.planner.initial_guess.segments = {{0.5, 8, 0, {}}, {1.0, -8, 0, {}}};
  s.simulation.max_speed = 1.0;
  const pathwarp::Plan plan = pathwarp::PlanScenario(s);
  if (plan.summary.status != pathwarp::SolverStatus::kConverged) {
    std::printf("plan: %s\n", pathwarp::SolverStatusName(plan.summary.status));
    return 1;
  }
  pathwarp::ReplayOptions options;
  options.compare_open_loop = false;
  const pathwarp::ReplayReport report = pathwarp::Replay(s, plan, options);
  std::printf("replay: %s, max tracking error %.4f m\n", report.Verdict().c_str(),
              report.tracking.max_position_error_m);
  return report.feasible ? 0 : 1;
}
