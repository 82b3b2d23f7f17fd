// Frames for rendering (recording.h): the configuration, the axle positions
// and the tractor's tracking error at fixed frame times. Not a measurement:
// it writes nothing into the report.
#ifndef PATHWARP_SIM_FRAME_RECORDER_H_
#define PATHWARP_SIM_FRAME_RECORDER_H_

#include "pathwarp/sim/recording.h"
#include "pathwarp/sim/replay_monitor.h"
#include "pathwarp/sim/slip_monitor.h"
#include "pathwarp/sim/tracking_monitor.h"

namespace pathwarp {

class FrameRecorder : public ReplayMonitor {
 public:
  // clears recording's frames and sets its fps; `tracking` and `slip`
  // measure before this recorder in every step (each frame keeps the largest
  // wheel slip from its time to the next frame's)
  FrameRecorder(const ReplayContext& context, double fps, const TrackingMonitor* tracking,
                const SlipMonitor* slip, ReplayRecording* recording);

  void Measure(const ReplayStep& step) override;
  void Report(const ReplayStep&, ReplayReport*) override {}

 private:
  ReplayContext c_;
  double fps_;
  const TrackingMonitor* tracking_;
  const SlipMonitor* slip_;
  ReplayRecording* recording_;
  double next_frame_ = 0;
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_FRAME_RECORDER_H_
