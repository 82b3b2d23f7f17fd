// Inputs legal in form but absurd in size, and outputs that cannot be
// written: each is exit code 1 with one line on stderr naming the key and the
// maximum (docs/scenario-format.md, "Limits"), never an internal error.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

struct Result {
  int code = -1;
  std::string err;
};

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result RunCli(const std::string& args, const testing::TempDir& tmp) {
  const std::string err_file = (tmp.path() / "stderr.txt").string();
  const std::string cmd = std::string(PATHWARP_BINARY_DIR) + "/bin/pathwarp " + args + " > " +
                          (tmp.path() / "stdout.txt").string() + " 2> " + err_file;
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = Slurp(err_file);
  return r;
}

// a small car scenario; `vehicle`, `planner` and `extra` are inserted as YAML
std::string Car(const std::string& planner = "{harmonics: 3}", const std::string& extra = "",
                const std::string& trailers = "") {
  return "units: m\n"
         "vehicle: {tractor: {wheelbase: 2.5, length: 4, width: 1.8}" +
         (trailers.empty() ? "" : ", trailers: " + trailers) +
         "}\n"
         "start: {x: 0, y: 0, heading: 0}\n"
         "goal: {x: 10, y: 2, heading: 0}\n"
         "planner: " +
         planner + "\n" + extra;
}

std::string Trailers(int count) {
  std::string text = "[";
  for (int i = 0; i < count; ++i) {
    text += std::string(i ? ", " : "") + "{hitch_offset: 0.5, length: 3, width: 1.8}";
  }
  return text + "]";
}

// `count` small squares far apart
std::string Squares(int count) {
  std::string text = "obstacles:\n";
  for (int i = 0; i < count; ++i) {
    const std::string x = std::to_string(100 + 3 * i);
    const std::string x1 = std::to_string(101 + 3 * i);
    text += "  - [[" + x + ", 50], [" + x1 + ", 50], [" + x1 + ", 51], [" + x + ", 51]]\n";
  }
  return text;
}

// a regular polygon of `count` points
std::string Circle(int count) {
  std::ostringstream text;
  text.precision(17);
  text << "obstacles:\n  - [";
  for (int i = 0; i < count; ++i) {
    const double a = 2 * M_PI * i / count;
    text << (i ? ", " : "") << "[" << 50 + 5 * std::cos(a) << ", " << 50 + 5 * std::sin(a) << "]";
  }
  text << "]\n";
  return text.str();
}

struct Case {
  std::string name;
  std::string yaml;
  std::vector<std::string> expected;  // in the one line on stderr
};

TEST(InputLimits, ScenarioTable) {
  const std::vector<Case> cases = {
      {"path_points",
       Car("{harmonics: 3, path_points: 100000000}"),
       {"planner.path_points", "maximum of 5000"}},
      {"harmonics", Car("{harmonics: 100000}"), {"planner.harmonics", "maximum of 100"}},
      {"max_iterations",
       Car("{harmonics: 3, max_iterations: 100000000}"),
       {"planner.max_iterations", "maximum of 10000"}},
      {"trailers",
       Car("{harmonics: 3}", "", Trailers(29)),
       {"vehicle.trailers", "29 trailers", "maximum of 28"}},
      {"sensitivities",
       Car("{harmonics: 100, path_points: 5000}", "", Trailers(28)),
       {"planner.path_points", "maximum of 5e+07"}},
      {"time_limit",
       Car("{harmonics: 3, time_limit: 1e9}"),
       {"planner.time_limit", "1e9 s, more than the maximum of 3600 s"}},
      {"collision_points",
       Car("{harmonics: 3}", "collision_points: 5000\n"),
       {"collision_points", "maximum of 1000"}},
      {"obstacle_count",
       Car("{harmonics: 3}", Squares(10001)),
       {"obstacles", "10001 polygons", "maximum of 10000"}},
      {"obstacle_vertices",
       Car("{harmonics: 3}", Circle(10001)),
       {"obstacles[0]", "10001 points", "maximum of 10000"}},
      {"coordinates",
       Car("{harmonics: 3}", "obstacles: [[[0, 50], [1e9, 50], [0, 51]]]\n"),
       {"obstacles[0][1]", "maximum of 1e+06"}},
      {"file_size",
       Car() + "# " + std::string(size_t{65} << 20, 'x') + "\n",
       {"larger than the maximum of 64 MiB"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    testing::TempDir tmp;
    const std::string file = tmp.Write("s.yaml", c.yaml);
    const Result r = RunCli("plan " + file + " -o " + (tmp.path() / "out").string(), tmp);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind(file, 0), 0u) << "the message names the file: " << r.err;
    for (const std::string& e : c.expected) EXPECT_NE(r.err.find(e), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp.path() / "out")) << "nothing written";
  }
}

TEST(InputLimits, MeshFileSize) {
  // a sparse file: its size without the disk space
  testing::TempDir tmp;
  const std::filesystem::path mesh = tmp.path() / "big.stl";
  { std::ofstream(mesh) << "solid x\n"; }
  std::filesystem::resize_file(mesh, std::uintmax_t{300} << 20);
  const std::string file =
      tmp.Write("s.yaml", Car("{harmonics: 3}", "environment: {mesh: big.stl}\n"));
  const Result r = RunCli("plan " + file + " -o " + (tmp.path() / "out").string(), tmp);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("environment.mesh"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("maximum of 256 MiB"), std::string::npos) << r.err;
}

// an environment mesh legal in form but beyond the reader's limits, or
// pointing past its own vertices: one line naming the key, the file and the
// line, exit 1, nothing written
TEST(InputLimits, MeshContentTable) {
  std::string big_face = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
  for (int i = 0; i < 2000; ++i) {
    big_face += ' ';
    big_face += std::to_string(1 + i % 3);
  }
  const std::vector<Case> cases = {
      {"obj_face_size",
       big_face + "\n",
       {"environment.mesh", "OBJ line 4: a face of 2000 vertices, more than the limit of 1024"}},
      {"obj_index",
       "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4000000000\n",
       {"environment.mesh", "OBJ line 4: vertex index 4000000000 out of range"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    testing::TempDir tmp;
    const std::string mesh = tmp.Write("m.obj", c.yaml);
    const std::string file =
        tmp.Write("s.yaml", Car("{harmonics: 3}", "environment: {mesh: m.obj}\n"));
    const Result r = RunCli("plan " + file + " -o " + (tmp.path() / "out").string(), tmp);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(mesh), std::string::npos) << "the message names the mesh: " << r.err;
    for (const std::string& e : c.expected) EXPECT_NE(r.err.find(e), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp.path() / "out")) << "nothing written";
  }
}

// a converged plan of the car scenario, for the plan.json cases
class PlanLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = tmp_.Write("car.yaml", Car());
    const Result r = RunCli("plan " + scenario_ + " -o " + tmp_.path().string(), tmp_);
    ASSERT_EQ(r.code, 0) << r.err;
    plan_ = nlohmann::json::parse(Slurp(tmp_.path() / "plan.json"));
  }
  // writes `plan` as NAME.json; returns its path
  std::string WritePlan(const std::string& name, const nlohmann::json& plan) {
    return tmp_.Write(name + ".json", plan.dump());
  }
  testing::TempDir tmp_;
  std::string scenario_;
  nlohmann::json plan_;
};

TEST_F(PlanLimits, CoefficientsTable) {
  struct PlanCase {
    std::string name;
    std::function<void(nlohmann::json*)> edit;
    std::vector<std::string> expected;
  };
  const std::vector<PlanCase> cases = {
      {"huge",
       [](nlohmann::json* j) { (*j)["coefficients"][0][1] = 1e300; },
       {"coefficients[0][1]", "maximum of 1e+06"}},
      {"null",
       [](nlohmann::json* j) { (*j)["coefficients"][1][2] = nullptr; },
       {"coefficients[1][2]", "expected a finite number"}},
      // within the magnitude, but a replay of hours
      {"long",
       [](nlohmann::json* j) { (*j)["coefficients"][0][0] = 1e5; },
       {"more than the maximum of 1000000"}},
  };
  for (const PlanCase& c : cases) {
    SCOPED_TRACE(c.name);
    nlohmann::json plan = plan_;
    c.edit(&plan);
    const std::string file = WritePlan(c.name, plan);
    const Result r = RunCli(
        "replay " + file + " --no-open-loop -o " + (tmp_.path() / ("out-" + c.name)).string(),
        tmp_);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind(file, 0), 0u) << "the message names the file: " << r.err;
    for (const std::string& e : c.expected) EXPECT_NE(r.err.find(e), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp_.path() / ("out-" + c.name)));
  }
}

TEST_F(PlanLimits, DivergingReplayIsAFailedCheckNotAnError) {
  // steering rates far beyond anything drivable: the replay leaves the plan
  nlohmann::json plan = plan_;
  for (auto& c : plan["coefficients"][1]) c = c.get<double>() * 50 + 20.0;
  const std::string file = WritePlan("wild", plan);
  const std::filesystem::path out = tmp_.path() / "out-wild";
  const Result r = RunCli("replay " + file + " --no-open-loop -o " + out.string(), tmp_);
  EXPECT_EQ(r.code, 2) << r.err;
  ASSERT_TRUE(std::filesystem::exists(out / "report.json")) << r.err;
  const nlohmann::json report = nlohmann::json::parse(Slurp(out / "report.json"));
  EXPECT_FALSE(report["feasible"].get<bool>());
}

TEST_F(PlanLimits, UnwritableOutputIsExitOne) {
  // /proc refuses new folders, even to root
  for (const std::string& args :
       {"plan " + scenario_ + " -o /proc/pathwarp-x",
        "replay " + (tmp_.path() / "plan.json").string() + " --no-open-loop -o /proc/pathwarp-x",
        "model " + scenario_ + " -o /proc/pathwarp-x/model.xml"}) {
    SCOPED_TRACE(args);
    const Result r = RunCli(args, tmp_);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("cannot write /proc/pathwarp-x"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace pathwarp
