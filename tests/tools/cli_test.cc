// The command-line tool as users run it: exit codes, one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

struct Result {
  int code = -1;
  std::string err;
};

Result RunCli(const std::string& args, const testing::TempDir& tmp) {
  const std::string err_file = (tmp.path() / "stderr.txt").string();
  const std::string cmd = std::string(PATHWARP_BINARY_DIR) + "/bin/pathwarp " + args + " > " +
                          (tmp.path() / "stdout.txt").string() + " 2> " + err_file;
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = testing::ReadAll(err_file);
  return r;
}

const std::string kScenarios = std::string(PATHWARP_SOURCE_DIR) + "/scenarios/";

TEST(Cli, HelpListsTheCommands) {
  testing::TempDir tmp;
  EXPECT_EQ(RunCli("--help", tmp).code, 0);
  const std::string help = testing::ReadAll((tmp.path() / "stdout.txt").string());
  for (const char* c : {"plan", "model", "replay", "batch"})
    EXPECT_NE(help.find(c), std::string::npos) << c;
}

TEST(Cli, PlanWritesTheFilesAndFigures) {
  testing::TempDir tmp;
  const Result r =
      RunCli("plan " + kScenarios + "tt-dock-free.yaml --figures -o " + tmp.path().string(), tmp);
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* f :
       {"plan.json", "plan.csv", "path.png", "path.svg", "angles.png", "angles.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(tmp.path() / f)) << f;
  }
}

// --optimize turns planner.objective on with the default weights: plan.json
// then holds the optimization stage and the cost before and after
TEST(Cli, PlanOptimizeRunsTheOptimizationStage) {
  testing::TempDir tmp;
  const std::string scenario = kScenarios + "car-parallel-park.yaml";
  const auto read_plan = [&](const std::string& dir) {
    return testing::ReadAll((tmp.path() / dir / "plan.json").string());
  };
  Result r = RunCli("plan " + scenario + " -o " + (tmp.path() / "plain").string(), tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_plan("plain").find("\"optimization\""), std::string::npos);
  r = RunCli("plan " + scenario + " --optimize -o " + (tmp.path() / "optimized").string(), tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string json = read_plan("optimized");
  EXPECT_NE(json.find("\"optimization\""), std::string::npos);
  EXPECT_NE(json.find("\"cost\": {\"before\""), std::string::npos) << json.substr(0, 400);
  const std::string out = testing::ReadAll((tmp.path() / "stdout.txt").string());
  EXPECT_NE(out.find("optimized: cost"), std::string::npos) << out;

  // a scenario's own weights are kept: length alone, so the cost starts at 1
  // (each term is divided by its value on the feasibility-only plan), where
  // the default weights start at their sum, 1.75
  EXPECT_NE(json.find("\"cost\": {\"before\": 1.75,"), std::string::npos);
  std::string own = testing::ReadAll(scenario);
  const size_t planner = own.find("\nplanner:\n");
  ASSERT_NE(planner, std::string::npos);
  own.insert(planner + 10, "  objective: {length: 1, restarts: 0}\n");
  const std::string own_path = tmp.Write("own.yaml", own);
  r = RunCli("plan " + own_path + " --optimize -o " + (tmp.path() / "own").string(), tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string own_json = read_plan("own");
  EXPECT_NE(own_json.find("\"cost\": {\"before\": 1.0,"), std::string::npos)
      << own_json.substr(own_json.find("\"cost\""), 80);
}

TEST(Cli, MissingFileIsOneLineAndExitOne) {
  testing::TempDir tmp;
  const Result r = RunCli("plan " + (tmp.path() / "nope.yaml").string(), tmp);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("nope.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Cli, NotConvergedIsExitTwoWithTheStatusInTheFile) {
  testing::TempDir tmp;
  std::string text = testing::ReadAll(kScenarios + "tt-dock-free.yaml");
  // no Newton iteration at all: no seed of the portfolio can converge
  text.replace(text.find("max_iterations: 100"), 19, "max_iterations: 0");
  text.replace(text.find("name: tt-dock-free"), 18, "name: short");
  const std::string file = tmp.Write("short.yaml", text);
  const Result r = RunCli("plan " + file + " -o " + tmp.path().string(), tmp);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(
      testing::ReadAll((tmp.path() / "plan.json").string()).find("\"status\": \"max_iterations\""),
      std::string::npos);
}

TEST(Cli, ReplayRejectsAnAbsurdVideoSizeBeforeReplaying) {
  testing::TempDir tmp;
  const Result plan =
      RunCli("plan " + kScenarios + "car-parallel-park.yaml -o " + tmp.path().string(), tmp);
  ASSERT_EQ(plan.code, 0) << plan.err;
  const Result r = RunCli("replay " + (tmp.path() / "plan.json").string() + " --video " +
                              (tmp.path() / "v.mp4").string() + " --size 100000x480",
                          tmp);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("width"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "report.json"));
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "v.mp4"));
}

TEST(Cli, ReplayOfAMissingPlanIsExitOne) {
  testing::TempDir tmp;
  const Result r = RunCli("replay " + (tmp.path() / "none.json").string(), tmp);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("none.json"), std::string::npos) << r.err;
}

// a plan.json replay cannot use: exit 1, one line on stderr naming the file
// and the problem, and no output written
TEST(Cli, ReplayOfABadPlanFileIsOneLineAndExitOne) {
  testing::TempDir tmp;
  const Result plan =
      RunCli("plan " + kScenarios + "car-parallel-park.yaml -o " + tmp.path().string(), tmp);
  ASSERT_EQ(plan.code, 0) << plan.err;
  const std::string text = testing::ReadAll((tmp.path() / "plan.json").string());
  const std::string key = "\"scenario_file\": \"" + kScenarios + "car-parallel-park.yaml\"";
  ASSERT_NE(text.find(key), std::string::npos) << text;
  const auto with_scenario_file = [&](const std::string& replacement) {
    std::string t = text;
    t.replace(t.find(key), key.size(), replacement);
    return t;
  };
  const std::string folder = (tmp.path() / "a_folder.yaml").string();
  std::filesystem::create_directories(folder);
  const std::string broken = tmp.Write("broken.yaml", "name: [unclosed\n");

  struct Case {
    std::string name, text, extra, expected;
  };
  const std::vector<Case> cases = {
      {"no_scenario_file.json", with_scenario_file("\"scenario_file_was\": \"\""), "",
       "no_scenario_file.json: scenario_file: missing: the plan does not name its scenario "
       "file (give --scenario FILE)"},
      {"missing_scenario.json",
       with_scenario_file("\"scenario_file\": \"" + (tmp.path() / "gone.yaml").string() + "\""), "",
       "missing_scenario.json: scenario_file: cannot read the scenario file '"},
      {"folder_scenario.json", with_scenario_file("\"scenario_file\": \"" + folder + "\""), "",
       "folder_scenario.json: scenario_file: cannot read the scenario file '" + folder + "'"},
      {"broken_scenario.json", with_scenario_file("\"scenario_file\": \"" + broken + "\""), "",
       "broken.yaml"},
      {"truncated.json", text.substr(0, text.size() / 2), "",
       "truncated.json: invalid JSON: parse error at line "},
      {"mismatch.json", text, " --scenario " + kScenarios + "tt-dock-collision.yaml",
       "mismatch.json: plan does not fit the scenario: "},
  };
  for (const Case& c : cases) {
    const std::string file = tmp.Write(c.name, c.text);
    const std::string out = (tmp.path() / ("out_" + c.name)).string();
    const Result r = RunCli("replay " + file + c.extra + " -o " + out, tmp);
    EXPECT_EQ(r.code, 1) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.name;
  }
}

TEST(Cli, UnknownCommandIsExitOne) {
  testing::TempDir tmp;
  EXPECT_EQ(RunCli("frobnicate", tmp).code, 1);
}

}  // namespace
}  // namespace pathwarp
