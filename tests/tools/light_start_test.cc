// The light front end: `pathwarp plan` and `pathwarp --help` start without the
// MuJoCo, rendering, video and mesh libraries; every other command, and a plan
// of a scenario with mesh files, runs in pathwarp-full with the same result.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

const std::string kBin = std::string(PATHWARP_BINARY_DIR) + "/bin/";
const std::string kScenarios = std::string(PATHWARP_SOURCE_DIR) + "/scenarios/";

struct Output {
  int code = -1;
  std::string out;
};

Output RunCommand(const std::string& command) {
  Output o;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return o;
  char buffer[4096];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) o.out.append(buffer, n);
  const int status = ::pclose(pipe);
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

// the shared libraries the dynamic loader maps at the start of `executable`
std::string LoadedLibraries(const std::string& executable) {
  return RunCommand("LD_TRACE_LOADED_OBJECTS=1 " + executable).out;
}

const std::vector<std::string> kHeavy = {"libmujoco",  "libOSMesa",    "libavcodec", "libavformat",
                                         "libswscale", "libassimp",    "libLLVM",    "libcairo",
                                         "libX11",     "libfontconfig"};

TEST(LightStart, FrontEndLoadsNoneOfTheHeavyLibraries) {
  const std::string light = LoadedLibraries(kBin + "pathwarp");
  ASSERT_NE(light.find("libc.so"), std::string::npos) << light;
  for (const std::string& lib : kHeavy) EXPECT_EQ(light.find(lib), std::string::npos) << lib;
  // and the full executable does load them (the check above can fail)
  const std::string full = LoadedLibraries(kBin + "pathwarp-full");
  for (const char* lib : {"libmujoco", "libOSMesa", "libavcodec", "libassimp", "libcairo"}) {
    EXPECT_NE(full.find(lib), std::string::npos) << lib;
  }
}

TEST(LightStart, HelpIsTheFullHelp) {
  const Output light = RunCommand(kBin + "pathwarp --help");
  const Output full = RunCommand(kBin + "pathwarp-full --help");
  EXPECT_EQ(light.code, 0);
  EXPECT_EQ(light.out, full.out);
  EXPECT_NE(light.out.find("replay"), std::string::npos);
  const Output light_plan = RunCommand(kBin + "pathwarp plan --help");
  const Output full_plan = RunCommand(kBin + "pathwarp-full plan --help");
  EXPECT_EQ(light_plan.code, 0);
  EXPECT_EQ(light_plan.out, full_plan.out);
}

TEST(LightStart, OtherCommandsAndMeshScenariosRunInTheFullExecutable) {
  testing::TempDir tmp;
  // replay's usage error comes from pathwarp-full
  const Output replay = RunCommand(kBin + "pathwarp replay");
  EXPECT_EQ(replay.code, 1) << replay.out;
  EXPECT_NE(replay.out.find("plan is required"), std::string::npos) << replay.out;
  // a mesh scenario plans (the footprint needs assimp) and equals the full plan
  const std::string light_dir = (tmp.path() / "light").string();
  const std::string full_dir = (tmp.path() / "full").string();
  const Output light =
      RunCommand(kBin + "pathwarp plan " + kScenarios + "tt-dock-mesh.yaml -o " + light_dir);
  const Output full =
      RunCommand(kBin + "pathwarp-full plan " + kScenarios + "tt-dock-mesh.yaml -o " + full_dir);
  EXPECT_EQ(light.code, 0) << light.out;
  EXPECT_EQ(full.code, 0) << full.out;
  std::ifstream a(light_dir + "/plan.csv"), b(full_dir + "/plan.csv");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_FALSE(sa.str().empty());
  EXPECT_EQ(sa.str(), sb.str());
}

// the figures need cairo: plan --figures runs in pathwarp-full, with the
// same plan and the four figures
TEST(LightStart, PlanWithFiguresRunsInTheFullExecutable) {
  testing::TempDir tmp;
  const std::string light_dir = (tmp.path() / "light").string();
  const std::string full_dir = (tmp.path() / "full").string();
  const Output light = RunCommand(kBin + "pathwarp plan " + kScenarios +
                                  "car-parallel-park.yaml --figures -o " + light_dir);
  const Output full = RunCommand(kBin + "pathwarp-full plan " + kScenarios +
                                 "car-parallel-park.yaml -o " + full_dir + " --figures");
  EXPECT_EQ(light.code, 0) << light.out;
  EXPECT_EQ(full.code, 0) << full.out;
  for (const char* f : {"path.png", "path.svg", "angles.png", "angles.svg", "plan.csv"}) {
    EXPECT_GT(std::filesystem::file_size(light_dir + "/" + f), 0u) << f;
  }
  // the flag's other spelling, which CLI11 accepts, is handed off too
  const std::string value_dir = (tmp.path() / "value").string();
  const Output value = RunCommand(kBin + "pathwarp plan " + kScenarios +
                                  "car-parallel-park.yaml --figures=true -o " + value_dir);
  EXPECT_EQ(value.code, 0) << value.out;
  EXPECT_TRUE(std::filesystem::exists(value_dir + "/path.png"));
  std::ifstream a(light_dir + "/path.svg"), b(full_dir + "/path.svg");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
}

TEST(LightStart, PlanInTheFrontEndEqualsTheFullPlan) {
  testing::TempDir tmp;
  const std::string light_dir = (tmp.path() / "light").string();
  const std::string full_dir = (tmp.path() / "full").string();
  EXPECT_EQ(
      RunCommand(kBin + "pathwarp plan " + kScenarios + "tt-dock-free.yaml -o " + light_dir).code,
      0);
  EXPECT_EQ(
      RunCommand(kBin + "pathwarp-full plan " + kScenarios + "tt-dock-free.yaml -o " + full_dir)
          .code,
      0);
  std::ifstream a(light_dir + "/plan.csv"), b(full_dir + "/plan.csv");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_FALSE(sa.str().empty());
  EXPECT_EQ(sa.str(), sb.str());
}

}  // namespace
}  // namespace pathwarp
