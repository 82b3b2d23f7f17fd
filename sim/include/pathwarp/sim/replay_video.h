// Videos and stills of a recorded replay (recording.h): the simulated
// vehicle seen from the `top` or `chase` camera, with the planned axle
// traces, the traces driven so far, the goal pose and a text overlay (time,
// tracking error, verdict) drawn over it.
#ifndef PATHWARP_SIM_REPLAY_VIDEO_H_
#define PATHWARP_SIM_REPLAY_VIDEO_H_

#include <mujoco/mujoco.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/sim/recording.h"

namespace pathwarp {

enum class ProgressMode {
  kAuto,   // a bar when the stream is a terminal, otherwise plain lines
  kBar,    // a bar redrawn in place ("\r")
  kLines,  // one line about every 10 %
  kNone,
};

struct RenderOptions {
  // "top": fixed, framing start, goal, obstacles and the whole swept path;
  // "chase": the model's camera riding behind the tractor; any other camera
  // name of the model is used as it is
  std::string camera = "top";
  int width = 640;  // pixels, even, 16..4096
  int height = 480;
  int fps = 0;  // video frame rate; 0: the recording's. Frames are taken from
                // the recording at the nearest recorded time.
  // quality (RendererOptions, render.h). Default: shadows (they show how
  // the bodies sit on the ground and against the dock), no multisampling
  // (x2.3 the cost at 640x480 for smoother edges only), no reflections. With
  // the overlay and H.264 encoding that renders about 50 frames/s at 640x480
  // on 2 cores without a GPU (docs/performance.md); without shadows about 80.
  bool shadows = true;
  int multisamples = 0;
  bool reflections = false;
  double top_elevation_deg = -70;  // the top camera's elevation (-90: straight down)

  // PNG stills at these times (s, recording time) written as
  // "<snapshot_prefix>_t<time>s.png"; prefix default: the video path
  // without its extension
  std::vector<double> snapshot_times_s;
  std::string snapshot_prefix;
  // the last frame as a PNG; path default "<video path without extension>_final.png"
  bool final_still = true;
  std::string final_still_path;

  ProgressMode progress = ProgressMode::kAuto;
  std::FILE* progress_stream = stderr;

  // True when usable; otherwise false and, when `error` is not null, a
  // message naming the field, what was expected and what was found.
  bool IsValid(std::string* error = nullptr) const;
};

// Parses "WxH" (e.g. "1280x720") as used by --size. Throws
// std::invalid_argument naming the text when it is not two positive integers.
std::pair<int, int> ParseImageSize(const std::string& text);

// Renders every frame of `rec` (qpos of model m) into an H.264 MP4 at
// `mp4_path`, plus the requested stills. Outputs are written atomically; on
// any error none of them is left half-written. Throws std::invalid_argument
// on bad options (unknown camera: the message lists the valid names; sizes;
// snapshot times outside the recording) or a recording that does not match
// m (empty, wrong qpos size), before any file is created; std::runtime_error
// naming the file when an output cannot be written.
void RenderReplayVideo(const mjModel* m, const ReplayRecording& rec, const RenderOptions& opt,
                       const std::string& mp4_path);

// Renders the recorded frame nearest to `time_s` (with the traces driven up
// to it) as a PNG at `png_path` (atomic). Snapshot and still options in
// `opt` are ignored. Errors as RenderReplayVideo.
void RenderStill(const mjModel* m, const ReplayRecording& rec, double time_s,
                 const RenderOptions& opt, const std::string& png_path);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_REPLAY_VIDEO_H_
