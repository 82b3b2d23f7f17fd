// The command-line tool as users run it: exit codes, one-line errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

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
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

const std::string kScenarios = std::string(PATHWARP_SOURCE_DIR) + "/scenarios/";

TEST(Cli, HelpListsTheCommands) {
  testing::TempDir tmp;
  EXPECT_EQ(RunCli("--help", tmp).code, 0);
  std::ifstream in(tmp.path() / "stdout.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  for (const char* c : {"plan", "model", "replay", "batch"})
    EXPECT_NE(ss.str().find(c), std::string::npos) << c;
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

TEST(Cli, MissingFileIsOneLineAndExitOne) {
  testing::TempDir tmp;
  const Result r = RunCli("plan " + (tmp.path() / "nope.yaml").string(), tmp);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("nope.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Cli, NotConvergedIsExitTwoWithTheStatusInTheFile) {
  testing::TempDir tmp;
  std::ifstream in(kScenarios + "tt-dock-free.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  // no Newton iteration at all: no seed of the portfolio can converge
  text.replace(text.find("max_iterations: 100"), 19, "max_iterations: 0");
  text.replace(text.find("name: tt-dock-free"), 18, "name: short");
  const std::string file = tmp.Write("short.yaml", text);
  const Result r = RunCli("plan " + file + " -o " + tmp.path().string(), tmp);
  EXPECT_EQ(r.code, 2) << r.err;
  std::ifstream plan(tmp.path() / "plan.json");
  std::stringstream ps;
  ps << plan.rdbuf();
  EXPECT_NE(ps.str().find("\"status\": \"max_iterations\""), std::string::npos);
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

TEST(Cli, UnknownCommandIsExitOne) {
  testing::TempDir tmp;
  EXPECT_EQ(RunCli("frobnicate", tmp).code, 1);
}

}  // namespace
}  // namespace pathwarp
