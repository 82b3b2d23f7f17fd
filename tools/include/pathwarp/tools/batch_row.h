// One row of `pathwarp batch`'s summary: what happened to one scenario file
// (planned, replayed, its figures). Replay needs the sim library
// (PATHWARP_HAVE_SIM); without it the rows hold only the planner's figures.
#ifndef PATHWARP_TOOLS_BATCH_ROW_H_
#define PATHWARP_TOOLS_BATCH_ROW_H_

#include <string>

#ifdef PATHWARP_HAVE_SIM
#include "pathwarp/sim/replay.h"
#endif

namespace pathwarp {

// One row of the summary: what happened to one scenario file.
struct BatchRow {
  std::string file;      // the scenario file as found
  std::string scenario;  // its name; the file's stem when it could not be read
  // "" when the scenario was planned (and replayed); otherwise one line: the
  // problem that stopped it (a bad file, a cycle of initial guesses, a plan
  // the replay rejects)
  std::string error;

  // planner (scenario units and radians)
  bool planned = false;
  std::string status;  // SolverStatusName, or "error"
  int iterations = 0;
  double solve_time_ms = 0;
  double end_point_error = 0;
  double max_violation = 0;
  // planner.objective's stage ran (plan.json's cost): its cost before and after
  bool optimized = false;
  double cost_before = 0, cost_after = 0;

  // replay (SI)
  bool replayed = false;
  double tracking_error_m = 0;  // max rear-axle position error against the plan
  double final_error_m = 0;     // rear-axle position error at the end
  double slip_mps = 0;          // max of lateral and longitudinal slip, any wheel
  int collisions = 0;           // contact episodes with obstacles
  bool feasible = false;
  std::string verdict;     // ReplayReport::Verdict(), or "" when not replayed
  double wall_time_s = 0;  // this row's planning + replay, wall clock

  // converged, replayed and feasible
  bool Passed() const;
};

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_BATCH_ROW_H_
