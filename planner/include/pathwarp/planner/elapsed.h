// The planner's clock for time limits and budgets (steady: never set back),
// and the seconds since a point of it, defined once for every stage.
#ifndef PATHWARP_PLANNER_ELAPSED_H_
#define PATHWARP_PLANNER_ELAPSED_H_

#include <chrono>

namespace pathwarp {

using SteadyClock = std::chrono::steady_clock;

// seconds from t0 to now
inline double SecondsSince(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_ELAPSED_H_
