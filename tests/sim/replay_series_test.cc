// The replay's per-frame tracking error and slip (recording.h), and the files
// a batch scenario leaves (scenario_outputs.h) from them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/recording.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/scenario_outputs.h"
#include "sim/mujoco_fixture.h"

namespace pathwarp {
namespace {

using ReplaySeriesTest = ::pathwarp::testing::MuJoCoTest;

TEST_F(ReplaySeriesTest, FramesHoldTheSlipOfEveryStepAndSampleTheTrackingError) {
  Scenario scenario;
  const Plan plan = PlanScenarioFile(
      std::string(PATHWARP_SOURCE_DIR) + "/scenarios/car-parallel-park.yaml", &scenario);
  ASSERT_EQ(plan.summary.status, SolverStatus::kConverged);
  ReplayOptions options;
  options.compare_open_loop = false;
  ReplayRecording rec;
  const ReplayReport report = Replay(scenario, plan, options, &rec);
  ASSERT_GT(rec.frames.size(), 10u);

  double max_slip = 0, max_error = 0;
  for (const RecordedFrame& f : rec.frames) {
    max_slip = std::max(max_slip, f.slip_mps);
    max_error = std::max(max_error, f.position_error_m);
  }
  // every step's slip is in some frame: the maxima agree exactly
  EXPECT_GT(max_slip, 0);
  EXPECT_EQ(max_slip, std::max(report.slip.max_lateral_mps, report.slip.max_longitudinal_mps));
  // the error is sampled at the frames: at most the report's, and close to it
  EXPECT_LE(max_error, report.tracking.max_position_error_m);
  EXPECT_GE(max_error, 0.5 * report.tracking.max_position_error_m);

  // the outputs written from them
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "replay_series_test";
  std::filesystem::remove_all(dir);
  WritePlanOutputs(scenario, plan, dir.string());
  WriteReplayOutputs(scenario, report, rec, dir.string());
  for (const char* name : {"plan.json", "plan.csv", "path.svg", "path.png", "angles.svg",
                           "angles.png", "report.json", "series.csv", "replay_final.png"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / name)) << name;
  }
  const std::vector<SeriesPoint> series = ReadSeriesCsv((dir / "series.csv").string());
  ASSERT_EQ(series.size(), rec.frames.size());
  EXPECT_NEAR(series.back().time_s, rec.frames.back().time_s, 1e-5);
  std::ifstream png(dir / "replay_final.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pathwarp
