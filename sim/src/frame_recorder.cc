#include "pathwarp/sim/frame_recorder.h"

#include <algorithm>
#include <utility>

namespace pathwarp {

FrameRecorder::FrameRecorder(const ReplayContext& context, double fps,
                             const TrackingMonitor* tracking, const SlipMonitor* slip,
                             ReplayRecording* recording)
    : c_(context), fps_(fps), tracking_(tracking), slip_(slip), recording_(recording) {
  recording_->fps = fps;
  recording_->frames.clear();
}

void FrameRecorder::Measure(const ReplayStep& step) {
  const double time = step.step * c_.dt;
  if (time < next_frame_ - 1e-9) {
    if (!recording_->frames.empty()) {
      double& slip = recording_->frames.back().slip_mps;
      slip = std::max(slip, slip_->step_max_slip());
    }
    return;
  }
  const mjData* d = step.d;
  RecordedFrame frame;
  frame.time_s = time;
  frame.qpos.assign(d->qpos, d->qpos + c_.m->nq);
  frame.position_error_m = tracking_->position_error();
  frame.slip_mps = slip_->step_max_slip();
  for (int a : c_.ids->axle_sites) {
    frame.axles.emplace_back(d->site_xpos[3 * a], d->site_xpos[3 * a + 1]);
  }
  recording_->frames.push_back(std::move(frame));
  next_frame_ += 1.0 / fps_;
}

}  // namespace pathwarp
