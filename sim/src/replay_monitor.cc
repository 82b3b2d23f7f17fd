#include "pathwarp/sim/replay_monitor.h"

namespace pathwarp {

void AddCheck(ReplayReport* report, const std::string& name, double value, double threshold,
              const std::string& message) {
  report->checks.push_back({name, value, threshold, value <= threshold, message});
}

}  // namespace pathwarp
