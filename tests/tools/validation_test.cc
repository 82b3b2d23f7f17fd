// Monte Carlo validation (validation.h): the scenario's validation block and
// its bad input, sampling, statistics, determinism across threads and
// shards, merging, and validation.json read back.
#include "pathwarp/tools/validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/sim/random.h"
#include "pathwarp/tools/atomic_file.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/scenario_loader.h"
#include "pathwarp/tools/text_file.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

using ::pathwarp::testing::TempDir;
constexpr double kDeg = std::numbers::pi / 180.0;

constexpr const char* kVehicle = R"(name: tt-validation
units: inch
vehicle:
  tractor: {wheelbase: 26.5, length: 48, width: 22}
  trailers:
    - {hitch_offset: 12.25, length: 39, width: 22}
start: {x: 0, y: 0, heading: 0, trailers: [0]}
goal: {x: 60, y: 20, heading: 90, trailers: [90]}
)";

Scenario LoadWith(const TempDir& tmp, const std::string& validation) {
  return LoadScenario(tmp.Write("s.yaml", std::string(kVehicle) + validation));
}

// the one-line message of loading `validation`, or "" when it loads
std::string ErrorOf(const std::string& validation) {
  TempDir tmp;
  try {
    LoadWith(tmp, validation);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ValidationBlock, DefaultsWithoutTheBlock) {
  TempDir tmp;
  const Scenario s = LoadWith(tmp, "");
  EXPECT_EQ(s.validation.samples, 100);
  EXPECT_EQ(s.validation.seed, 1u);
  EXPECT_DOUBLE_EQ(s.validation.min_success, 0.95);
  EXPECT_FALSE(s.validation.friction);
  EXPECT_TRUE(s.validation.mass_scale.empty());
}

TEST(ValidationBlock, EveryPerturbation) {
  TempDir tmp;
  const Scenario s = LoadWith(tmp, R"(validation:
  samples: 40
  seed: 7
  min_success: 0.9
  perturbations:
    friction: {uniform: [0.6, 1.0]}
    mass_scale: [{normal: [1, 0.1]}, 1.2]
    inertia_scale: {uniform: [0.9, 1.1]}
    hitch_offset_error: {normal: [0, 0.2]}
    wheel_radius_error: 0.05
    steering_bias: {normal: [0, 0.5]}
    steering_gain_error: {uniform: [-0.02, 0.02]}
    actuator_delay: {uniform: [0, 0.03]}
    start_error: {x: {normal: [0, 0.5]}, heading: 1}
    feedback_noise: {position: 0.1, heading: 0.2}
)");
  const ValidationSettings& v = s.validation;
  EXPECT_EQ(v.samples, 40);
  EXPECT_EQ(v.seed, 7u);
  EXPECT_DOUBLE_EQ(v.min_success, 0.9);
  ASSERT_TRUE(v.friction);
  EXPECT_EQ(v.friction->kind, Distribution::Kind::kUniform);
  EXPECT_DOUBLE_EQ(v.friction->b, 1.0);
  ASSERT_EQ(v.mass_scale.size(), 2u);
  EXPECT_EQ(v.mass_scale[0].kind, Distribution::Kind::kNormal);
  EXPECT_EQ(v.mass_scale[1].kind, Distribution::Kind::kFixed);
  EXPECT_DOUBLE_EQ(v.mass_scale[1].a, 1.2);
  EXPECT_EQ(v.inertia_scale.size(), 2u);  // one for every body
  ASSERT_EQ(v.hitch_offset_error.size(), 1u);
  ASSERT_TRUE(v.steering_bias);
  EXPECT_NEAR(v.steering_bias->b, 0.5 * kDeg, 1e-15);  // degrees in the file
  ASSERT_TRUE(v.start_heading);
  EXPECT_NEAR(v.start_heading->a, kDeg, 1e-15);
  EXPECT_FALSE(v.start_y);
  EXPECT_NEAR(v.feedback_heading_noise, 0.2 * kDeg, 1e-15);
}

TEST(ValidationBlock, BadInputNamesTheKey) {
  const std::string p = "validation:\n  perturbations:\n    ";
  const auto expect = [](const std::string& block, const std::string& key,
                         const std::string& problem) {
    const std::string error = ErrorOf(block);
    EXPECT_NE(error.find(key), std::string::npos) << block << "\n-> " << error;
    EXPECT_NE(error.find(problem), std::string::npos) << block << "\n-> " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  };
  expect(p + "tyre_grip: 0.5\n", "validation.perturbations.tyre_grip", "unknown key");
  expect("validation:\n  sample: 3\n", "validation.sample", "unknown key");
  expect(p + "friction: {uniform: [1.0, 0.5]}\n", "validation.perturbations.friction.uniform",
         "expected lo <= hi");
  expect(p + "friction: {uniform: [-0.1, 0.5]}\n", "validation.perturbations.friction.uniform",
         "expected bounds > 0");
  expect(p + "actuator_delay: {uniform: [-0.1, 0]}\n", "actuator_delay.uniform",
         "expected bounds >= 0");
  expect(p + "actuator_delay: -0.1\n", "validation.perturbations.actuator_delay", ">= 0");
  expect(p + "steering_bias: {normal: [0, -1]}\n", "steering_bias.normal",
         "standard deviation >= 0");
  expect(p + "steering_bias: {normal: [0, .inf]}\n", "steering_bias.normal[1]", "finite");
  expect(p + "steering_bias: {triangular: [0, 1]}\n", "steering_bias.triangular", "unknown key");
  expect(p + "steering_bias: .nan\n", "steering_bias", "finite");
  expect(p + "mass_scale: [1, 1, 1]\n", "mass_scale", "got a list of 3");
  expect(p + "mass_scale: 0\n", "mass_scale", "> 0");
  expect(p + "wheel_radius_error: -1\n", "wheel_radius_error", "> -1");
  expect(p + "feedback_noise: {position: -1}\n", "feedback_noise.position", ">= 0");
  expect(p + "start_error: {z: 1}\n", "start_error.z", "unknown key");
  expect("validation:\n  samples: 0\n", "validation.samples", ">= 1");
  expect("validation:\n  min_success: 1.5\n", "validation.min_success", "[0, 1]");
  expect("validation: 3\n", "validation", "expected a mapping");
}

TEST(Sampling, SameSeedSameDrawAndAllInRange) {
  TempDir tmp;
  const Scenario s = LoadWith(tmp, R"(validation:
  perturbations:
    friction: {normal: [0.05, 1]}
    mass_scale: {uniform: [0.8, 1.2]}
    actuator_delay: {normal: [0, 0.1]}
    steering_bias: 2
)");
  for (uint64_t i = 0; i < 200; ++i) {
    const uint64_t seed = SampleSeed(3, i);
    const ModelError a = SampleModelError(s.validation, 2, seed);
    const ModelError b = SampleModelError(s.validation, 2, seed);
    ASSERT_EQ(*a.friction, *b.friction);
    ASSERT_EQ(a.mass_scale, b.mass_scale);
    ASSERT_EQ(a.noise_seed, b.noise_seed);
    EXPECT_GE(*a.friction, 0.01);  // normals clipped into range
    EXPECT_GE(a.actuator_delay_s, 0);
    ASSERT_EQ(a.mass_scale.size(), 2u);
    for (double m : a.mass_scale) {
      EXPECT_GE(m, 0.8);
      EXPECT_LT(m, 1.2);
    }
    EXPECT_DOUBLE_EQ(a.steering_bias, 2 * kDeg);
    std::string error;
    EXPECT_TRUE(a.IsValid(2, &error)) << error;
  }
  EXPECT_NE(SampleSeed(3, 0), SampleSeed(3, 1));
  EXPECT_NE(SampleSeed(3, 0), SampleSeed(4, 0));
}

TEST(Statistics, WilsonIntervalKnownValues) {
  double lo = 0, hi = 0;
  // 95 of 100: (0.8882, 0.9785) to 4 digits (Wilson 1927, z = 1.96)
  WilsonInterval(95, 100, 1.959963984540054, &lo, &hi);
  EXPECT_NEAR(lo, 0.8882, 1e-4);
  EXPECT_NEAR(hi, 0.9785, 1e-4);
  // all successes: the upper end is 1, the lower n / (n + z^2)
  WilsonInterval(50, 50, 1.959963984540054, &lo, &hi);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  EXPECT_NEAR(lo, 50 / (50 + 1.959963984540054 * 1.959963984540054), 1e-12);
}

TEST(Shards, ParseAndSplit) {
  const Shard s = ParseShard("2/4");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 4);
  // the blocks cover every index once
  int covered = 0;
  for (int i = 0; i < 3; ++i) {
    const Shard part{i, 3};
    EXPECT_EQ(part.begin(10), covered);
    covered = part.end(10);
  }
  EXPECT_EQ(covered, 10);
  for (const char* bad : {"5/4", "0/4", "1/0", "4", "/4", "1/", "a/b", "1/2/3", "-1/4", ""}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
}

// ---------------------------------------------------------------- replays

struct Docking {
  Scenario scenario;
  Plan plan;
};

const Docking& GetDocking() {
  static const Docking d = [] {
    Docking d;
    d.plan = PlanScenarioFile(
        std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-collision.yaml", &d.scenario);
    return d;
  }();
  return d;
}

TEST(RunValidation, SameNumbersWhateverTheThreadsAndShards) {
  const Docking& d = GetDocking();
  ValidationOptions o;
  o.samples = 6;
  o.seed = 11;
  o.jobs = 1;
  const ValidationRun one = RunValidation(d.scenario, d.plan, "plan.json", o);
  o.jobs = 3;
  const ValidationRun three = RunValidation(d.scenario, d.plan, "plan.json", o);
  const std::string json = ValidationToJson(one);
  EXPECT_EQ(json, ValidationToJson(three));
  ASSERT_EQ(one.results.size(), 6u);
  EXPECT_EQ(one.results[0].trace.size(), three.results[0].trace.size());
  EXPECT_FALSE(one.results[0].trace.empty());
  // samples differ from each other (the perturbations are drawn)
  EXPECT_NE(one.results[0].max_position_error_m, one.results[1].max_position_error_m);

  // 3 shards merged give the whole run's file, byte for byte, also read back
  TempDir tmp;
  std::vector<ValidationRun> shards;
  std::vector<std::string> paths;
  o.jobs = 2;
  for (int i = 2; i >= 0; --i) {  // any order
    o.shard = Shard{i, 3};
    const ValidationRun part = RunValidation(d.scenario, d.plan, "plan.json", o);
    paths.push_back(tmp.Write("shard" + std::to_string(i) + ".json", ValidationToJson(part)));
    shards.push_back(ReadValidationJson(paths.back()));
  }
  const ValidationRun merged = MergeValidationRuns(shards, paths);
  EXPECT_EQ(ValidationToJson(merged), json);
  // a whole run read back writes the same text
  EXPECT_EQ(ValidationToJson(ReadValidationJson(tmp.Write("one.json", json))), json);

  // shards of different runs are refused, naming the file
  ValidationRun other = shards[1];
  other.seed = 12;
  std::vector<ValidationRun> mixed = {shards[0], other, shards[2]};
  try {
    MergeValidationRuns(mixed, paths);
    ADD_FAILURE() << "merged shards of different seeds";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(paths[1]), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("seed"), std::string::npos) << e.what();
  }
  std::vector<ValidationRun> missing = {shards[0], shards[1]};
  EXPECT_THROW(MergeValidationRuns(missing, {paths[0], paths[1]}), InputError);
  std::vector<ValidationRun> twice = {shards[0], shards[0], shards[1]};
  EXPECT_THROW(MergeValidationRuns(twice, paths), InputError);
}

// the scenario's nominal validation block (scenarios/tt-dock-collision.yaml):
// at least 99 % of its samples replay feasibly
TEST(RunValidation, NominalDistributionOfTheDockingPlanSucceeds) {
  const Docking& d = GetDocking();
  ASSERT_TRUE(d.scenario.validation.friction) << "the scenario has no validation block";
  ValidationOptions o;
  o.samples = 100;
  o.seed = d.scenario.validation.seed;
  o.jobs = 2;
  const ValidationRun run = RunValidation(d.scenario, d.plan, "plan.json", o);
  const ValidationSummary s = Summarize(run);
  EXPECT_EQ(s.evaluated, 100);
  EXPECT_GE(s.success_probability, 0.99) << ValidationToJson(run).substr(0, 2000);
  EXPECT_LE(s.interval_lo, s.success_probability);
  EXPECT_GE(s.interval_hi, s.success_probability);
}

TEST(RunValidation, BadOptions) {
  const Docking& d = GetDocking();
  ValidationOptions o;
  o.samples = 0;
  EXPECT_THROW(RunValidation(d.scenario, d.plan, "p", o), std::invalid_argument);
  o.samples = 4;
  o.jobs = 0;
  EXPECT_THROW(RunValidation(d.scenario, d.plan, "p", o), std::invalid_argument);
  o.jobs = 1;
  o.shard = Shard{4, 4};
  EXPECT_THROW(RunValidation(d.scenario, d.plan, "p", o), std::invalid_argument);
}

TEST(ReadValidationJson, BadFilesNameTheKey) {
  TempDir tmp;
  const auto error_of = [&](const std::string& text) -> std::string {
    try {
      ReadValidationJson(tmp.Write("v.json", text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("{").find("malformed JSON"), std::string::npos);
  EXPECT_NE(error_of(R"({"format": "x"})").find("format"), std::string::npos);
  EXPECT_NE(error_of(R"({"format": "pathwarp-validation/1", "plan": "p"})").find("scenario"),
            std::string::npos);
}

}  // namespace
}  // namespace pathwarp
