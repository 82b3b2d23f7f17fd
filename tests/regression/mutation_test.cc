// The regression suite catches a deliberately broken tracking controller.
//
// Each test replays committed scenarios the way `pathwarp batch --baseline
// tests/regression/baseline.json` does (RunBatch, then CompareWithBaseline
// against the committed baseline) with one fault injected through the
// replay's test hooks (ReplayOptions::feedback_filter, command_filter), and
// requires a regression that names the scenario and the metric, in the line
// `pathwarp batch` prints. The same scenarios without the fault must pass.
// docs/testing.md lists these and the other mutations tried.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/sim/tracking_controller.h"
#include "pathwarp/tools/batch.h"

namespace pathwarp {
namespace {

std::string Root() { return PATHWARP_SOURCE_DIR; }

std::string ScenarioFile(const std::string& name) {
  return Root() + "/scenarios/" + name + ".yaml";
}

const Baseline& CommittedBaseline() {
  static const Baseline baseline = ReadBaseline(Root() + "/tests/regression/baseline.json");
  return baseline;
}

BatchOptions Options() {
  BatchOptions options;
  options.jobs = 2;
  return options;
}

// the rows of `names` under `options`, printed as `pathwarp batch` would
std::vector<BatchRow> RunScenarios(const std::vector<std::string>& names,
                                   const BatchOptions& options) {
  std::vector<std::string> files;
  for (const std::string& name : names) files.push_back(ScenarioFile(name));
  const std::vector<BatchRow> rows = RunBatch(files, options);
  std::printf("%s", BatchSummaryTable(rows).c_str());
  for (const BatchRow& row : rows) EXPECT_TRUE(row.error.empty()) << row.error;
  return rows;
}

// true when the comparison holds a regression of `metric` in `scenario`,
// with the line `pathwarp batch` prints for it
bool Reports(const BaselineComparison& c, const std::string& scenario, const std::string& metric) {
  bool found = false;
  for (const Regression& r : c.regressions) {
    if (r.scenario == scenario && r.metric == metric) {
      found = true;
      EXPECT_EQ(r.ToString().rfind("regression: " + scenario + ": " + metric + ": baseline ", 0),
                0u)
          << r.ToString();
    }
  }
  return found;
}

// the regressions, as `pathwarp batch` prints them
void Print(const BaselineComparison& c) {
  for (const Regression& r : c.regressions) std::printf("%s\n", r.ToString().c_str());
}

// the same scenarios without a fault match the committed baseline
void ExpectHealthyPasses(const std::vector<std::string>& names) {
  const BaselineComparison c =
      CompareWithBaseline(CommittedBaseline(), RunScenarios(names, Options()));
  for (const Regression& r : c.regressions) ADD_FAILURE() << "without a fault: " << r.ToString();
}

// du = -K e / 3: the TV-LQR gains weakened three times
TEST(MutationTest, GainsWeakenedThreeTimesRegressTheDockingTracking) {
  const std::vector<std::string> names = {"tt-dock-collision", "stt-dock-collision"};
  ExpectHealthyPasses(names);
  BatchOptions weak = Options();
  weak.replay.feedback_filter = [](int, const Eigen::VectorXd&, const TrackingController&,
                                   Eigen::VectorXd* du) { *du /= 3; };
  const BaselineComparison c = CompareWithBaseline(CommittedBaseline(), RunScenarios(names, weak));
  Print(c);
  EXPECT_TRUE(Reports(c, "tt-dock-collision", "tracking_error_m") ||
              Reports(c, "tt-dock-collision", "final_error_m"));
  EXPECT_TRUE(Reports(c, "stt-dock-collision", "tracking_error_m") ||
              Reports(c, "stt-dock-collision", "final_error_m"));
}

// the feedback on e = x - x_ref without wrapping the headings: a car facing
// -x, whose planned headings cross +-180 deg, is steered the long way round
TEST(MutationTest, HeadingErrorLeftUnwrappedRegressesTheWestboundParking) {
  const std::vector<std::string> names = {"car-parallel-park-west"};
  ExpectHealthyPasses(names);
  BatchOptions unwrapped = Options();
  unwrapped.replay.feedback_filter = [](int k, const Eigen::VectorXd& x,
                                        const TrackingController& lqr, Eigen::VectorXd* du) {
    const ReferenceTrajectory& ref = lqr.reference();
    const Eigen::VectorXd e = x - ref.states.col(std::clamp(k, 0, ref.num_steps()));
    const int j = std::clamp(k / lqr.steps_per_control(), 0, lqr.num_control_steps() - 1);
    *du = -lqr.gain(j) * e;
  };
  const BaselineComparison c =
      CompareWithBaseline(CommittedBaseline(), RunScenarios(names, unwrapped));
  Print(c);
  EXPECT_TRUE(Reports(c, "car-parallel-park-west", "tracking_error_m") ||
              Reports(c, "car-parallel-park-west", "verdict"));
}

// every steered wheel commanded 1 deg left of its plan (a miscalibrated
// steering linkage), the feedback left to fight it
TEST(MutationTest, OneDegreeSteeringBiasRegressesTheTracking) {
  const std::vector<std::string> names = {"tt-dock-collision", "car-parallel-park"};
  ExpectHealthyPasses(names);
  BatchOptions biased = Options();
  biased.replay.command_filter = [](double, WheelCommands* c) {
    c->steer_angle[0] += kPi / 180;
    c->steer_angle[1] += kPi / 180;
  };
  const BaselineComparison c =
      CompareWithBaseline(CommittedBaseline(), RunScenarios(names, biased));
  Print(c);
  EXPECT_TRUE(Reports(c, "tt-dock-collision", "tracking_error_m") ||
              Reports(c, "tt-dock-collision", "final_error_m"));
  EXPECT_TRUE(Reports(c, "car-parallel-park", "tracking_error_m") ||
              Reports(c, "car-parallel-park", "final_error_m"));
}

}  // namespace
}  // namespace pathwarp
