// A project outside pathwarp that links the installed tools library through
// find_package(pathwarp COMPONENTS tools): reads a scenario file, plans it
// and writes plan.json. Usage: consumer_tools SCENARIO.yaml OUT/plan.json
#include <cstdio>
#include <exception>

#include "pathwarp/planner/plan.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/plan_io.h"

int main(int argc, char** argv) {
  if (argc != 3) return 1;
  try {
    const pathwarp::Plan plan = pathwarp::PlanScenarioFile(argv[1]);
    pathwarp::WritePlanJson(plan, argv[2]);
    std::printf("%s: %s\n", plan.scenario.c_str(), pathwarp::SolverStatusName(plan.summary.status));
    return plan.summary.status == pathwarp::SolverStatus::kConverged ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
