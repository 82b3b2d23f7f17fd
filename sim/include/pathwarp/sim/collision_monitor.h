// Collisions with obstacles (ReplayReport::collisions: count, pairs, first
// time, penetration): every contact between a vehicle geom (wheel or body)
// and an obstacle geom; a contact episode starts when a pair comes into
// contact. Check: collision (episodes, threshold 0).
#ifndef PATHWARP_SIM_COLLISION_MONITOR_H_
#define PATHWARP_SIM_COLLISION_MONITOR_H_

#include <map>
#include <utility>
#include <vector>

#include "pathwarp/sim/replay_monitor.h"

namespace pathwarp {

class CollisionMonitor : public ReplayMonitor {
 public:
  explicit CollisionMonitor(const ReplayContext& context);

  void Measure(const ReplayStep& step) override;
  // writes the obstacle part of report->collisions (count, first_time_s,
  // max_penetration_m, steps_in_contact, pairs)
  void Report(const ReplayStep& final_state, ReplayReport* report) override;

 private:
  struct PairState {
    int index = 0;  // into pairs_
    bool in_contact = false;
    bool seen_this_step = false;
  };
  ReplayContext c_;
  int count_ = 0, steps_in_contact_ = 0;
  std::optional<double> first_time_s_;
  double max_penetration_m_ = 0;
  std::vector<CollisionPair> pairs_;
  std::map<std::pair<int, int>, PairState> state_;  // (vehicle geom, obstacle geom)
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_COLLISION_MONITOR_H_
