// What a replay records for rendering: the simulated configuration at fixed
// frame times, the planned and driven traces, and per-frame annotations. The
// replay (replay.h) fills it; the renderer (render.h) draws it. SI units.
#ifndef PATHWARP_SIM_RECORDING_H_
#define PATHWARP_SIM_RECORDING_H_

#include <Eigen/Core>
#include <string>
#include <vector>

namespace pathwarp {

struct RecordedFrame {
  double time_s = 0;
  std::vector<double> qpos;            // mjModel::nq values
  double position_error_m = 0;         // tractor rear-axle tracking error at this time
  std::vector<Eigen::Vector2d> axles;  // world (x, y) of every body's axle midpoint, tractor first
  // largest lateral or longitudinal slip of any wheel on the ground from this
  // frame's time to the next frame's (m/s; 0 without ground contact)
  double slip_mps = 0;
};

struct ReplayRecording {
  double fps = 30;
  std::vector<RecordedFrame> frames;
  // planned traces of every body's axle midpoint (tractor first), world x, y
  // in meters, densely sampled over the whole plan
  std::vector<std::vector<Eigen::Vector2d>> planned_axle_traces;
  // goal pose of every body's axle midpoint: x, y, heading (rad)
  std::vector<Eigen::Vector3d> goal_axles;
  std::string verdict;  // "feasible" / "infeasible: ..." for the text overlay
};

}  // namespace pathwarp

#endif  // PATHWARP_SIM_RECORDING_H_
