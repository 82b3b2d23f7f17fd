// pathwarp batch as users run it: exit codes, summary files, baseline lines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

using ::pathwarp::testing::TempDir;

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result RunBatchCli(const std::string& args, const TempDir& tmp) {
  const std::string cmd = std::string(PATHWARP_BINARY_DIR) + "/bin/pathwarp batch " + args + " > " +
                          (tmp.path() / "stdout.txt").string() + " 2> " +
                          (tmp.path() / "stderr.txt").string();
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Read(tmp.path() / "stdout.txt");
  r.err = Read(tmp.path() / "stderr.txt");
  return r;
}

const std::string kCar =
    "units: m\n"
    "vehicle: {tractor: {wheelbase: 2.5, length: 4, width: 1.8}}\n"
    "start: {x: 0, y: 0, heading: 0}\n"
    "goal: {x: 10, y: 2, heading: 0}\n"
    "planner:\n"
    "  harmonics: 3\n"
    "  initial_guess: [{until: 1.0, speed: 10, steering_rate: 0}]\n";

TEST(CmdBatch, MissingPathIsOneLineAndExitOne) {
  TempDir tmp;
  const std::string missing = (tmp.path() / "nope").string();
  const Result r = RunBatchCli(missing, tmp);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, missing + ": no such file or folder\n");
}

TEST(CmdBatch, UpdateBaselineNeedsABaselineFile) {
  TempDir tmp;
  const std::string car = tmp.Write("s/car.yaml", kCar);
  const Result r = RunBatchCli(car + " --update-baseline", tmp);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--update-baseline needs --baseline FILE"), std::string::npos) << r.err;
}

// --optimize runs the optimization stage on every scenario, with the default
// weights, as plan --optimize does
TEST(CmdBatch, OptimizeRunsTheStageOnEveryScenario) {
  TempDir tmp;
  tmp.Write("s/car.yaml", kCar);
  tmp.Write("s/car2.yaml", kCar);
  const std::string folder = (tmp.path() / "s").string();
  const std::string out = (tmp.path() / "out").string();
  Result r = RunBatchCli(folder + " -j 2 --no-report -o " + out, tmp);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(Read(std::filesystem::path(out) / "summary.json").find("\"cost\""), std::string::npos);
  r = RunBatchCli(folder + " -j 2 --no-report --optimize -o " + out, tmp);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json json =
      nlohmann::json::parse(Read(std::filesystem::path(out) / "summary.json"));
  ASSERT_EQ(json["scenarios"].size(), 2u);
  for (const nlohmann::json& row : json["scenarios"]) {
    ASSERT_TRUE(row.contains("cost")) << row.dump();
    // the default weights sum to 1.75; a term whose value on the
    // feasibility-only plan is below its floor starts below its weight
    const double before = row["cost"]["before"].get<double>();
    EXPECT_GT(before, 1.0) << row.dump();
    EXPECT_LE(before, 1.75) << row.dump();
    EXPECT_LE(row["cost"]["after"].get<double>(), before) << row.dump();
  }
}

TEST(CmdBatch, ABadFileIsARowAndTheBaselineNamesItsRegression) {
  TempDir tmp;
  tmp.Write("s/car.yaml", kCar);
  tmp.Write("s/bad.yaml", "units: furlong\n");
  const std::string folder = (tmp.path() / "s").string();
  const std::string out = (tmp.path() / "out").string();
  const std::string baseline = (tmp.path() / "baseline.json").string();

  // a failed scenario: exit 2, the summary files hold both rows
  Result r = RunBatchCli(folder + " -j 2 -o " + out, tmp);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("error: bad: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("car"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("[2/2]"), std::string::npos) << r.err;  // plain progress lines
  const std::string csv = Read(std::filesystem::path(out) / "summary.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_NE(Read(std::filesystem::path(out) / "summary.json").find("\"pathwarp-batch/1\""),
            std::string::npos);

  // a new baseline, then the same run compares clean: the failure is recorded
  r = RunBatchCli(folder + " -o " + out + " --baseline " + baseline + " --update-baseline", tmp);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  r = RunBatchCli(folder + " -o " + out + " --baseline " + baseline, tmp);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("no regressions"), std::string::npos) << r.out;

  // a baseline in which bad.yaml converged: one line names scenario, metric, values
  std::string text = Read(baseline);
  const std::string error_status = "\"status\": \"error\"";
  ASSERT_NE(text.find(error_status), std::string::npos) << text;
  text.replace(text.find(error_status), error_status.size(), "\"status\": \"converged\"");
  std::ofstream(baseline) << text;
  r = RunBatchCli(folder + " -o " + out + " --baseline " + baseline, tmp);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("regression: bad: status: baseline converged, now error ("),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(": 1 regression\n"), std::string::npos) << r.out;

  // a broken baseline file is bad input
  std::ofstream(baseline) << "{";
  r = RunBatchCli(folder + " -o " + out + " --baseline " + baseline, tmp);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(baseline + ": invalid JSON"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace pathwarp
