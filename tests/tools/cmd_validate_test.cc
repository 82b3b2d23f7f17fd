// pathwarp validate and pathwarp merge as users run them: exit codes, bad
// input (one line, exit 1, nothing written), the same file whatever -j,
// shards merged into the single run's file, and one sample replayed alone
// (pathwarp replay --sample SEED) with the figures validation.json gives.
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

namespace fs = std::filesystem;
using ::pathwarp::testing::TempDir;

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

std::string Read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result RunCli(const std::string& args, const TempDir& tmp) {
  const std::string cmd = std::string(PATHWARP_BINARY_DIR) + "/bin/pathwarp " + args + " > " +
                          (tmp.path() / "stdout.txt").string() + " 2> " +
                          (tmp.path() / "stderr.txt").string();
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Read(tmp.path() / "stdout.txt");
  r.err = Read(tmp.path() / "stderr.txt");
  return r;
}

// a short car manoeuvre with every kind of distribution
const std::string kCar =
    "name: car-validation\n"
    "units: m\n"
    "vehicle: {tractor: {wheelbase: 2.5, length: 4, width: 1.8}}\n"
    "start: {x: 0, y: 0, heading: 0}\n"
    "goal: {x: 6, y: 1, heading: 0}\n"
    "obstacles:\n"
    "  - [[-5, -3], [12, -3], [12, -2.5], [-5, -2.5]]\n"
    "planner:\n"
    "  harmonics: 3\n"
    "  initial_guess: [{until: 1.0, speed: 6, steering_rate: 0}]\n"
    "simulation: {max_speed: 2}\n"
    "validation:\n"
    "  perturbations:\n"
    "    friction: {uniform: [0.6, 1.0]}\n"
    "    mass_scale: {normal: [1, 0.1]}\n"
    "    steering_bias: {normal: [0, 0.3]}\n"
    "    actuator_delay: {uniform: [0, 0.02]}\n"
    "    start_error: {x: {normal: [0, 0.01]}}\n"
    "    feedback_noise: {position: 0.001}\n";

// plans kCar (with `validation` replacing its validation block when given)
// into tmp/plan; returns the plan file
std::string PlanCar(const TempDir& tmp, const std::string& validation = "") {
  std::string text = kCar;
  if (!validation.empty()) text = text.substr(0, text.find("validation:")) + validation;
  const std::string scenario = tmp.Write("car.yaml", text);
  const Result r = RunCli("plan " + scenario + " -o " + (tmp.path() / "plan").string(), tmp);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  return (tmp.path() / "plan" / "plan.json").string();
}

// one line on stderr naming `what`, exit 1
void ExpectBadInput(const Result& r, const std::string& what) {
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(CmdValidate, BadInputIsOneLineExitOneAndWritesNothing) {
  TempDir tmp;
  const std::string plan = PlanCar(tmp);
  const std::string out = (tmp.path() / "v").string();
  ExpectBadInput(RunCli("validate " + plan + " --samples 0 -o " + out, tmp), "--samples");
  ExpectBadInput(RunCli("validate " + plan + " --samples 2 --shard 5/4 -o " + out, tmp), "5/4");
  ExpectBadInput(RunCli("validate " + plan + " --samples 2 --shard 0/4 -o " + out, tmp), "0/4");
  ExpectBadInput(RunCli("validate " + plan + " --samples 2 --seed -3 -o " + out, tmp), "--seed");
  ExpectBadInput(RunCli("validate " + plan + " --samples 2 -j 0 -o " + out, tmp), "--jobs");
  // the scenario's validation block
  const std::string bad = tmp.Write(
      "bad.yaml", kCar.substr(0, kCar.find("validation:")) +
                      "validation:\n  perturbations:\n    tyre_grip: {uniform: [0.5, 1]}\n");
  ExpectBadInput(RunCli("validate " + plan + " --scenario " + bad + " --samples 2 -o " + out, tmp),
                 "validation.perturbations.tyre_grip");
  const std::string negative =
      tmp.Write("negative.yaml",
                kCar.substr(0, kCar.find("validation:")) +
                    "validation:\n  perturbations:\n    actuator_delay: {uniform: [-1, 0]}\n");
  ExpectBadInput(
      RunCli("validate " + plan + " --scenario " + negative + " --samples 2 -o " + out, tmp),
      "actuator_delay");
  EXPECT_FALSE(fs::exists(out)) << "a bad run wrote " << out;
}

TEST(CmdValidate, SameFileWhateverTheThreadsShardsMergedAndOneSampleAlone) {
  TempDir tmp;
  const std::string plan = PlanCar(tmp);
  const fs::path dir = tmp.path();
  Result r = RunCli(
      "validate " + plan + " --samples 6 --seed 5 -j 1 --no-figures -o " + (dir / "one").string(),
      tmp);
  ASSERT_EQ(r.code == 0 || r.code == 2, true) << r.out << r.err;
  const std::string single = Read(dir / "one" / "validation.json");
  r = RunCli("validate " + plan + " --samples 6 --seed 5 -j 3 -o " + (dir / "three").string(), tmp);
  ASSERT_EQ(r.code == 0 || r.code == 2, true) << r.out << r.err;
  EXPECT_EQ(Read(dir / "three" / "validation.json"), single);
  for (const char* figure : {"validation_histograms.png", "validation_histograms.svg",
                             "validation_traces.png", "validation_traces.svg"}) {
    EXPECT_TRUE(fs::exists(dir / "three" / figure)) << figure;
  }

  // the format's fields
  const nlohmann::json j = nlohmann::json::parse(single);
  EXPECT_EQ(j["format"], "pathwarp-validation/1");
  EXPECT_EQ(j["evaluated"], 6);
  ASSERT_EQ(j["success_interval_95"].size(), 2u);
  EXPECT_LE(j["success_interval_95"][0].get<double>(), j["success_probability"].get<double>());
  EXPECT_TRUE(j["failures"].contains("max_position_error"));
  EXPECT_TRUE(j["percentiles"]["min_clearance_m"].contains("p50"));
  EXPECT_TRUE(j["percentiles"]["max_slip_mps"].contains("max"));
  ASSERT_FALSE(j["worst"].empty());

  // two shards (in either order) merged: the single run's file
  for (const char* shard : {"2/2", "1/2"}) {
    const std::string name = std::string("shard") + shard[0];
    r = RunCli("validate " + plan + " --samples 6 --seed 5 --shard " + shard + " --no-figures -o " +
                   (dir / name).string(),
               tmp);
    ASSERT_EQ(r.code, 0) << r.out << r.err;  // a shard's verdict belongs to the merge
  }
  r = RunCli("merge " + (dir / "shard1").string() + " " + (dir / "shard2").string() + " -o " +
                 (dir / "merged").string(),
             tmp);
  ASSERT_EQ(r.code == 0 || r.code == 2, true) << r.out << r.err;
  EXPECT_EQ(Read(dir / "merged" / "validation.json"), single);

  // shards of another seed are refused, naming the file; nothing written
  r = RunCli("validate " + plan + " --samples 6 --seed 6 --shard 2/2 --no-figures -o " +
                 (dir / "other").string(),
             tmp);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  r = RunCli("merge " + (dir / "shard1").string() + " " + (dir / "other").string() + " -o " +
                 (dir / "mixed").string(),
             tmp);
  ExpectBadInput(r, (dir / "other" / "validation.json").string());
  EXPECT_NE(r.err.find("seed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "mixed" / "validation.json"));
  // a shard given twice, and a missing shard
  ExpectBadInput(RunCli("merge " + (dir / "shard1").string() + " " + (dir / "shard1").string() +
                            " -o " + (dir / "twice").string(),
                        tmp),
                 "given twice");
  ExpectBadInput(
      RunCli("merge " + (dir / "shard1").string() + " -o " + (dir / "half").string(), tmp),
      "missing");

  // the worst sample replayed alone gives its figures
  const nlohmann::json& worst = j["worst"][0];
  r = RunCli("replay " + plan + " --no-open-loop --sample " +
                 std::to_string(worst["seed"].get<uint64_t>()) + " -o " + (dir / "sample").string(),
             tmp);
  ASSERT_EQ(r.code, worst["feasible"].get<bool>() ? 0 : 2) << r.out << r.err;
  const nlohmann::json report = nlohmann::json::parse(Read(dir / "sample" / "report.json"));
  double max_position_error = -1;
  for (const auto& c : report["checks"]) {
    if (c["name"] == "max_position_error") max_position_error = c["value"].get<double>();
  }
  EXPECT_EQ(max_position_error, worst["max_position_error_m"].get<double>());
  EXPECT_EQ(report["clearance"]["min_m"].get<double>(), worst["min_clearance_m"].get<double>());
}

}  // namespace
}  // namespace pathwarp
