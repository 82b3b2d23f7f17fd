// A replay recording made without the replay: the docking scenario's
// tractor-trailer (with a loading dock added as an obstacle) driven straight
// ahead by setting qpos frame by frame. Shared by the rendering tests.
#ifndef PATHWARP_TESTS_SIM_SYNTHETIC_REPLAY_H_
#define PATHWARP_TESTS_SIM_SYNTHETIC_REPLAY_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/recording.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp::testing {

struct SyntheticReplay {
  Scenario scenario;
  VehicleLayout layout;
  MjModelPtr model;
  ReplayRecording recording;
};

// `frames` frames at `fps`, the vehicle moving along +x at `speed` m/s
inline SyntheticReplay MakeStraightReplay(int frames = 31, double fps = 30, double speed = 0.5) {
  SyntheticReplay r;
  r.scenario = LoadScenario(std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-free.yaml");
  // the loading bay's walls either side of the trailer's goal (inches)
  r.scenario.obstacles = {
      {{40, -70}, {66, -70}, {66, -10}, {40, -10}},
      {{94, -70}, {130, -70}, {130, -10}, {94, -10}},
  };
  r.layout = MakeVehicleLayout(r.scenario);
  r.model = LoadModelFromString(BuildMjcf(r.scenario));
  const mjModel* m = r.model.get();
  MjDataPtr d = MakeData(m);
  mj_resetDataKeyframe(m, d.get(), mj_name2id(m, mjOBJ_KEY, "start"));

  std::vector<int> axle_sites = {mj_name2id(m, mjOBJ_SITE, r.layout.tractor.axle_site.c_str())};
  for (const BodyLayout& b : r.layout.trailers) {
    axle_sites.push_back(mj_name2id(m, mjOBJ_SITE, b.axle_site.c_str()));
  }
  ReplayRecording& rec = r.recording;
  rec.fps = fps;
  const std::vector<double> q0(d->qpos, d->qpos + m->nq);
  for (int i = 0; i < frames; ++i) {
    RecordedFrame f;
    f.time_s = i / fps;
    f.qpos = q0;
    f.qpos[0] += speed * f.time_s;  // free joint x
    f.position_error_m = 0.001 * i;
    std::copy(f.qpos.begin(), f.qpos.end(), d->qpos);
    mj_kinematics(m, d.get());
    for (const int s : axle_sites)
      f.axles.emplace_back(d->site_xpos[3 * s], d->site_xpos[3 * s + 1]);
    rec.frames.push_back(f);
  }

  // planned: straight on past the end, then to the goal
  const double mpu = r.layout.meters_per_unit;
  const Eigen::Vector2d goal_tractor(r.scenario.goal[0] * mpu, r.scenario.goal[1] * mpu);
  const double goal_heading = r.scenario.goal[3];
  const Eigen::Vector2d back(-std::cos(goal_heading), -std::sin(goal_heading));
  Eigen::Vector2d goal_trailer = goal_tractor;
  if (!r.layout.trailers.empty()) {
    const BodyLayout& t = r.layout.trailers[0];
    goal_trailer += (t.hitch_offset + t.wheelbase) * back;
  }
  const std::vector<Eigen::Vector2d> goals = {goal_tractor, goal_trailer};
  for (size_t b = 0; b < axle_sites.size(); ++b) {
    std::vector<Eigen::Vector2d> trace;
    const Eigen::Vector2d start = rec.frames.front().axles[b];
    const Eigen::Vector2d mid = rec.frames.back().axles[b] + Eigen::Vector2d(0.5, 0);
    for (int k = 0; k <= 200; ++k) {
      const double s = k / 200.0;
      trace.push_back(s < 0.5 ? start + 2 * s * (mid - start)
                              : mid + (2 * s - 1) * (goals[b] - mid));
    }
    rec.planned_axle_traces.push_back(trace);
    rec.goal_axles.emplace_back(goals[b].x(), goals[b].y(), goal_heading);
  }
  rec.verdict = "feasible";
  return r;
}

}  // namespace pathwarp::testing

#endif  // PATHWARP_TESTS_SIM_SYNTHETIC_REPLAY_H_
