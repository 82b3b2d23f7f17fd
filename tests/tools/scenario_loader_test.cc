#include "pathwarp/tools/scenario_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_io.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

using ::pathwarp::testing::TempDir;

constexpr double kDeg = std::numbers::pi / 180.0;

// the paper's tractor-trailer, in inches
constexpr const char* kGood = R"(name: tt-test
units: inch
vehicle:
  tractor:
    wheelbase: 26.5
    length: 48
    width: 22
  trailers:
    - hitch_offset: 12.25
      length: 39
      width: 22
start: {x: 0, y: 0, heading: 0, trailers: [0]}
goal: {x: 60, y: 20, heading: 90, steering: 10, trailers: [80]}
limits:
  steering: 30
  jackknife: 60
obstacles:
  - [[-100, -40], [43, -40], [43, -10], [-100, -10]]
planner:
  harmonics: 5
  path_points: 51
  tolerance: 0.02
  max_iterations: 40
  rest_to_rest: false
  initial_guess:
    - {until: 0.5, speed: 150, steering_rate: 10}
    - {until: 1, speed: -150}
simulation:
  max_speed: 0.4
  controller: open-loop
  max_heading_error_deg: 3
)";

// kGood with the first occurrence of `from` replaced by `to`
std::string Edit(const std::string& from, const std::string& to) {
  std::string text = kGood;
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "not in the good scenario: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// the geometry of kGood with `num_trailers` trailers
VehicleGeometry PaperVehicle(int num_trailers) {
  VehicleGeometry v;
  v.tractor.wheelbase = 26.5;
  v.tractor.length = 48;
  v.tractor.width = 22;
  v.tractor.wheel_radius = 4;
  v.tractor.track = 18;
  for (int i = 0; i < num_trailers; ++i) {
    TrailerGeometry t;
    t.hitch_offset = 12.25;
    t.length = 39;
    t.width = 22;
    t.body_length = 39;
    t.wheel_radius = 4;
    t.track = 18;
    v.trailers.push_back(t);
  }
  return v;
}

// the message of the InputError that loading `path` throws ("" if none)
std::string LoadError(const std::string& path) {
  try {
    LoadScenario(path);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return "";
}

TEST(ScenarioLoaderTest, GoodScenarioParsesToTheRightNumbers) {
  TempDir dir;
  const std::string path = dir.Write("tt.yaml", kGood);
  const Scenario s = LoadScenario(path);

  EXPECT_EQ(s.name, "tt-test");
  EXPECT_EQ(s.source_path, path);
  EXPECT_EQ(s.units, LengthUnit::kInch);

  // tractor, with defaults
  const TractorGeometry& t = s.vehicle.tractor;
  EXPECT_DOUBLE_EQ(t.wheelbase, 26.5);
  EXPECT_DOUBLE_EQ(t.length, 48);
  EXPECT_DOUBLE_EQ(t.width, 22);
  EXPECT_DOUBLE_EQ(t.rear_overhang, (48 - 26.5) / 2);
  EXPECT_DOUBLE_EQ(t.wheel_radius, 0.18 * 22);
  EXPECT_DOUBLE_EQ(t.track, 0.8 * 22);
  EXPECT_TRUE(t.mesh.empty());

  // trailer, with defaults
  ASSERT_EQ(s.vehicle.num_trailers(), 1);
  const TrailerGeometry& r = s.vehicle.trailers[0];
  EXPECT_DOUBLE_EQ(r.hitch_offset, 12.25);
  EXPECT_DOUBLE_EQ(r.length, 39);
  EXPECT_DOUBLE_EQ(r.width, 22);
  EXPECT_DOUBLE_EQ(r.rear_overhang, 0);
  EXPECT_DOUBLE_EQ(r.body_length, 39);
  EXPECT_DOUBLE_EQ(r.wheel_radius, t.wheel_radius);
  EXPECT_DOUBLE_EQ(r.track, t.track);
  EXPECT_FALSE(r.steerable);

  // start and goal: x, y, steering, heading, trailer heading (radians)
  ASSERT_EQ(s.start.size(), 5);
  ASSERT_EQ(s.goal.size(), 5);
  EXPECT_EQ(s.start, Eigen::VectorXd::Zero(5));
  EXPECT_DOUBLE_EQ(s.goal(0), 60);
  EXPECT_DOUBLE_EQ(s.goal(1), 20);
  EXPECT_DOUBLE_EQ(s.goal(2), 10 * kDeg);
  EXPECT_DOUBLE_EQ(s.goal(3), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(s.goal(4), 80 * kDeg);

  // limits
  ASSERT_TRUE(s.limits.steering.has_value());
  EXPECT_DOUBLE_EQ(*s.limits.steering, 30 * kDeg);
  ASSERT_TRUE(s.limits.jackknife.has_value());
  EXPECT_DOUBLE_EQ(*s.limits.jackknife, 60 * kDeg);
  EXPECT_FALSE(s.limits.trailer_steering.has_value());

  // obstacles and collision points
  ASSERT_EQ(s.obstacles.size(), 1u);
  ASSERT_EQ(s.obstacles[0].size(), 4u);
  EXPECT_EQ(s.obstacles[0][1], Eigen::Vector2d(43, -40));
  EXPECT_EQ(s.collision_points, 28);

  // planner
  EXPECT_EQ(s.planner.harmonics, 5);
  EXPECT_EQ(s.planner.path_points, 51);
  EXPECT_DOUBLE_EQ(s.planner.tolerance, 0.02);
  EXPECT_EQ(s.planner.max_iterations, 40);
  EXPECT_FALSE(s.planner.rest_to_rest);
  const std::vector<GuessSegment>& g = s.planner.initial_guess.segments;
  ASSERT_EQ(g.size(), 2u);
  EXPECT_DOUBLE_EQ(g[0].until, 0.5);
  EXPECT_DOUBLE_EQ(g[0].speed, 150);
  EXPECT_DOUBLE_EQ(g[0].steering_rate, 10 * kDeg);
  EXPECT_DOUBLE_EQ(g[1].until, 1);
  EXPECT_DOUBLE_EQ(g[1].speed, -150);
  EXPECT_DOUBLE_EQ(g[1].steering_rate, 0);
  EXPECT_TRUE(g[1].trailer_steering_rates.empty());
  EXPECT_TRUE(s.planner.initial_guess.from_scenario.empty());
  EXPECT_TRUE(s.planner.initial_guess.from_plan.empty());

  // simulation: given keys and defaults
  EXPECT_DOUBLE_EQ(s.simulation.max_speed, 0.4);
  EXPECT_EQ(s.simulation.controller, Controller::kOpenLoop);
  EXPECT_DOUBLE_EQ(s.simulation.max_heading_error_deg, 3);
  EXPECT_DOUBLE_EQ(s.simulation.friction, SimulationSettings().friction);
  EXPECT_DOUBLE_EQ(s.simulation.timestep, SimulationSettings().timestep);
}

TEST(ScenarioLoaderTest, MinimalScenarioTakesTheDefaults) {
  TempDir dir;
  const std::string path = dir.Write("my-car.yaml", R"(units: m
vehicle: {tractor: {wheelbase: 2.5, length: 4, width: 1.8}}
start: {x: 0, y: 0, heading: 0}
goal: {x: 10, y: 2, heading: 30}
)");
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.name, "my-car");  // the file stem
  EXPECT_EQ(s.units, LengthUnit::kMeter);
  EXPECT_EQ(s.vehicle.num_trailers(), 0);
  ASSERT_EQ(s.goal.size(), 4);
  EXPECT_DOUBLE_EQ(s.goal(2), 0);
  EXPECT_DOUBLE_EQ(s.goal(3), 30 * kDeg);
  EXPECT_FALSE(s.limits.steering.has_value());
  EXPECT_TRUE(s.obstacles.empty());
  const PlannerSettings defaults;
  EXPECT_EQ(s.planner.harmonics, defaults.harmonics);
  EXPECT_EQ(s.planner.path_points, defaults.path_points);
  EXPECT_EQ(s.planner.rest_to_rest, defaults.rest_to_rest);
  EXPECT_TRUE(s.planner.initial_guess.segments.empty());
  // no optimization, the constant-scale schedule
  EXPECT_FALSE(s.planner.objective.enabled());
  EXPECT_EQ(s.simulation.max_acceleration, 0);
  EXPECT_EQ(s.simulation.max_steering_rate, 0);
}

TEST(ScenarioLoaderTest, ObjectiveAndScheduleKeys) {
  TempDir dir;
  const std::string path =
      dir.Write("opt.yaml", Edit("  max_iterations: 40\n",
                                 "  max_iterations: 40\n  objective: {length: 1, cusps: 0.5, "
                                 "steering_effort: 0.1, time_budget: 3, restarts: 1}\n") +
                                "  max_acceleration: 0.8\n  max_steering_rate: 45\n");
  const Scenario s = LoadScenario(path);
  EXPECT_TRUE(s.planner.objective.enabled());
  EXPECT_DOUBLE_EQ(s.planner.objective.length, 1);
  EXPECT_DOUBLE_EQ(s.planner.objective.cusps, 0.5);
  EXPECT_DOUBLE_EQ(s.planner.objective.steering_effort, 0.1);
  EXPECT_DOUBLE_EQ(s.planner.objective.trailer_length, 0);
  EXPECT_DOUBLE_EQ(s.planner.objective.time_budget, 3);
  EXPECT_EQ(s.planner.objective.restarts, 1);
  EXPECT_DOUBLE_EQ(s.simulation.max_acceleration, 0.8);
  EXPECT_DOUBLE_EQ(s.simulation.max_steering_rate, 45 * kDeg);
}

// INTERFACES.md section 6 names the steering effort's weight `effort`
TEST(ScenarioLoaderTest, EffortIsTheSteeringEffortWeight) {
  TempDir dir;
  const Scenario s = LoadScenario(
      dir.Write("effort.yaml", Edit("  max_iterations: 40\n",
                                    "  max_iterations: 40\n  objective: {length: 1, effort: 0.3, "
                                    "peak_steering_rate: 0.2}\n")));
  EXPECT_DOUBLE_EQ(s.planner.objective.steering_effort, 0.3);
  EXPECT_DOUBLE_EQ(s.planner.objective.peak_steering_rate, 0.2);
  EXPECT_DOUBLE_EQ(s.planner.objective.length, 1);
  // the largest weight allowed
  const Scenario most = LoadScenario(dir.Write(
      "most.yaml",
      Edit("  max_iterations: 40\n", "  max_iterations: 40\n  objective: {length: 1e6}\n")));
  EXPECT_DOUBLE_EQ(most.planner.objective.length, kMaxObjectiveWeight);
}

TEST(ScenarioLoaderTest, TrailersDefaultToTheTractorHeading) {
  TempDir dir;
  const Scenario s =
      LoadScenario(dir.Write("tt.yaml", Edit("goal: {x: 60, y: 20, heading: 90, steering: 10, "
                                             "trailers: [80]}",
                                             "goal: {x: 60, y: 20, heading: 90}")));
  EXPECT_DOUBLE_EQ(s.goal(2), 0);
  EXPECT_DOUBLE_EQ(s.goal(4), 90 * kDeg);
}

TEST(ScenarioLoaderTest, SteerableTrailerAnglesFollowTheHeadings) {
  TempDir dir;
  const std::string path = dir.Write("steer.yaml", R"(units: inch
vehicle:
  tractor: {wheelbase: 26.5, length: 48, width: 22, rear_overhang: 11, wheel_radius: 4, track: 18}
  trailers:
    - {hitch_offset: 12.25, length: 39, width: 22, rear_overhang: 8, body_length: 47}
    - {hitch_offset: -2, length: 30, width: 20, steerable: true, wheel_radius: 3, track: 15}
start: {x: 1, y: 2, heading: 10, trailers: [20, 30], trailer_steering: [5]}
goal: {x: 3, y: 4, heading: 0}
limits: {trailer_steering: 25, steering: null}
collision_points: 12
planner:
  initial_guess:
    - {until: 1, speed: 1, trailer_steering_rates: [2]}
)");
  const Scenario s = LoadScenario(path);
  const TractorGeometry& t = s.vehicle.tractor;
  EXPECT_DOUBLE_EQ(t.rear_overhang, 11);
  EXPECT_DOUBLE_EQ(t.wheel_radius, 4);
  EXPECT_DOUBLE_EQ(t.track, 18);
  ASSERT_EQ(s.vehicle.num_trailers(), 2);
  EXPECT_DOUBLE_EQ(s.vehicle.trailers[0].body_length, 47);
  EXPECT_DOUBLE_EQ(s.vehicle.trailers[1].hitch_offset, -2);
  EXPECT_DOUBLE_EQ(s.vehicle.trailers[1].body_length, 30);  // length + rear_overhang 0
  EXPECT_DOUBLE_EQ(s.vehicle.trailers[1].wheel_radius, 3);
  EXPECT_TRUE(s.vehicle.trailers[1].steerable);
  EXPECT_EQ(s.vehicle.num_steerable(), 1);

  // x, y, steering, heading, 2 trailer headings, 1 trailer wheel angle
  ASSERT_EQ(s.start.size(), 7);
  Eigen::VectorXd expected(7);
  expected << 1, 2, 0, 10 * kDeg, 20 * kDeg, 30 * kDeg, 5 * kDeg;
  EXPECT_TRUE(s.start.isApprox(expected)) << s.start.transpose();
  ASSERT_EQ(s.goal.size(), 7);
  EXPECT_DOUBLE_EQ(s.goal(6), 0);

  EXPECT_FALSE(s.limits.steering.has_value());
  EXPECT_DOUBLE_EQ(*s.limits.trailer_steering, 25 * kDeg);
  EXPECT_EQ(s.collision_points, 12);
  ASSERT_EQ(s.planner.initial_guess.segments.size(), 1u);
  ASSERT_EQ(s.planner.initial_guess.segments[0].trailer_steering_rates.size(), 1u);
  EXPECT_DOUBLE_EQ(s.planner.initial_guess.segments[0].trailer_steering_rates[0], 2 * kDeg);
}

TEST(ScenarioLoaderTest, NegativeLengthMessageNamesFileLineAndKey) {
  TempDir dir;
  const std::string path = dir.Write("x.yaml", Edit("length: 39", "length: -3"));
  EXPECT_EQ(LoadError(path),
            path + ":10: vehicle.trailers[0].length: expected a positive number, got -3");
}

TEST(ScenarioLoaderTest, MissingFile) {
  TempDir dir;
  const std::string path = (dir.path() / "nope.yaml").string();
  const std::string message = LoadError(path);
  EXPECT_EQ(message.rfind(path + ": cannot open", 0), 0u) << message;
}

TEST(ScenarioLoaderTest, DirectoryInsteadOfFile) {
  TempDir dir;
  const std::string message = LoadError(dir.path().string());
  EXPECT_NE(message.find(dir.path().string() + ":"), std::string::npos) << message;
  EXPECT_NE(message.find("directory"), std::string::npos) << message;
}

TEST(ScenarioLoaderTest, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root can read any file";
  TempDir dir;
  const std::string path = dir.Write("locked.yaml", kGood);
  std::filesystem::permissions(path, std::filesystem::perms::none);
  const std::string message = LoadError(path);
  EXPECT_EQ(message.rfind(path + ": cannot open", 0), 0u) << message;
}

// from_plan names a plan of another vehicle (a car, no trailer)
TEST(ScenarioLoaderTest, FromPlanOfAnotherVehicle) {
  TempDir dir;
  const VehicleGeometry car = PaperVehicle(0);
  Plan plan;
  plan.scenario = "car";
  plan.state_names = StateNames(car);
  plan.input_names = InputNames(car);
  plan.harmonics = 5;
  plan.coefficients = Eigen::MatrixXd::Ones(2, 11);
  WritePlanJson(plan, (dir.path() / "old" / "plan.json").string());

  const std::string path = dir.Write(
      "tt.yaml", Edit("  initial_guess:\n    - {until: 0.5, speed: 150, steering_rate: 10}\n"
                      "    - {until: 1, speed: -150}\n",
                      "  initial_guess: {from_plan: old/plan.json}\n"));
  const std::string message = LoadError(path);
  EXPECT_EQ(message.rfind(path + ":25: planner.initial_guess.from_plan: ", 0), 0u) << message;
  EXPECT_NE(message.find("another vehicle"), std::string::npos) << message;
}

TEST(ScenarioLoaderTest, FromPlanOfTheSameVehicleIsResolved) {
  TempDir dir;
  const VehicleGeometry tt = PaperVehicle(1);
  Plan plan;
  plan.state_names = StateNames(tt);
  plan.input_names = InputNames(tt);
  plan.harmonics = 5;
  plan.coefficients = Eigen::MatrixXd::Ones(2, 11);
  const std::string plan_path = (dir.path() / "old" / "plan.json").string();
  WritePlanJson(plan, plan_path);

  const std::string path = dir.Write(
      "sub/tt.yaml", Edit("  initial_guess:\n    - {until: 0.5, speed: 150, steering_rate: 10}\n"
                          "    - {until: 1, speed: -150}\n",
                          "  initial_guess: {from_plan: ../old/plan.json}\n"));
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(std::filesystem::path(s.planner.initial_guess.from_plan),
            std::filesystem::path(plan_path).lexically_normal());
  EXPECT_TRUE(s.planner.initial_guess.segments.empty());

  // other harmonics: rejected
  std::string text = Edit(
      "  initial_guess:\n    - {until: 0.5, speed: 150, steering_rate: 10}\n"
      "    - {until: 1, speed: -150}\n",
      "  initial_guess: {from_plan: ../old/plan.json}\n");
  text.replace(text.find("harmonics: 5"), 12, "harmonics: 6");
  const std::string other = dir.Write("sub/tt6.yaml", text);
  const std::string message = LoadError(other);
  EXPECT_NE(message.find("planner.initial_guess.from_plan: "), std::string::npos) << message;
  EXPECT_NE(message.find("harmonics"), std::string::npos) << message;
}

TEST(ScenarioLoaderTest, FromScenarioNeedsTheFile) {
  TempDir dir;
  const std::string guess =
      "  initial_guess:\n    - {until: 0.5, speed: 150, steering_rate: 10}\n"
      "    - {until: 1, speed: -150}\n";
  const std::string path = dir.Write("b.yaml", Edit(guess, "  initial_guess: {from: a}\n"));
  std::string message = LoadError(path);
  EXPECT_NE(message.find(path + ":25: planner.initial_guess.from: no scenario file"),
            std::string::npos)
      << message;

  dir.Write("a.yaml", kGood);
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.planner.initial_guess.from_scenario, "a");
}

// one bad edit of the good scenario and what the message must contain
struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* expected;  // "KEY: problem" part of the message
};

class BadScenarioTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenarioTest, ThrowsInputErrorNamingFileAndKey) {
  const BadCase& c = GetParam();
  TempDir dir;
  const std::string path = dir.Write("bad.yaml", Edit(c.from, c.to));
  const std::string message = LoadError(path);
  ASSERT_FALSE(message.empty()) << "no error for " << c.name;
  EXPECT_EQ(message.rfind(path + ":", 0), 0u) << message;
  EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

const BadCase kBadCases[] = {
    {"MissingRequiredKey", "    wheelbase: 26.5\n", "",
     ":5: vehicle.tractor.wheelbase: missing required key"},
    {"MissingTopLevelKey", "units: inch\n", "", ": units: missing required key"},
    {"MissingGoalHeading", "goal: {x: 60, y: 20, heading: 90,", "goal: {x: 60, y: 20,",
     "goal.heading: missing required key"},
    {"WrongTypeString", "    width: 22", "    width: wide",
     ":7: vehicle.tractor.width: expected a number, got \"wide\""},
    {"WrongTypeQuotedNumber", "    width: 22", "    width: \"22\"",
     "vehicle.tractor.width: expected a number, got \"22\""},
    {"WrongTypeList", "    width: 22", "    width: [22]",
     "vehicle.tractor.width: expected a number, got a list"},
    {"WrongTypeNull", "    width: 22",
     "    width:", "vehicle.tractor.width: expected a number, got null"},
    {"WrongTypeBool", "rest_to_rest: false", "rest_to_rest: 3",
     "planner.rest_to_rest: expected true or false, got 3"},
    {"StartNotAMapping", "start: {x: 0, y: 0, heading: 0, trailers: [0]}", "start: 3",
     ":12: start: expected a mapping, got 3"},
    {"UnknownKey", "    width: 22\n", "    width: 22\n    color: red\n",
     ":8: vehicle.tractor.color: unknown key"},
    {"UnknownTopLevelKey", "units: inch\n", "units: inch\nsurroundings: {mesh: a.obj}\n",
     ":3: surroundings: unknown key"},
    {"UnknownKeyInSegment", "{until: 1, speed: -150}", "{until: 1, speed: -150, sped: 1}",
     "planner.initial_guess[1].sped: unknown key"},
    {"DuplicateKey", "    width: 22\n", "    width: 22\n    width: 23\n",
     "vehicle.tractor.width: duplicate key"},
    {"NegativeLength", "length: 39", "length: -3",
     ":10: vehicle.trailers[0].length: expected a positive number, got -3"},
    {"ZeroWheelbase", "wheelbase: 26.5", "wheelbase: 0",
     "vehicle.tractor.wheelbase: expected a positive number, got 0"},
    {"NegativeRearOverhang", "      width: 22\n", "      width: 22\n      rear_overhang: -1\n",
     "vehicle.trailers[0].rear_overhang: expected a number >= 0, got -1"},
    {"NaN", "heading: 90", "heading: .nan", "goal.heading: expected a finite number, got .nan"},
    {"Infinity", "x: 60", "x: -.inf", "goal.x: expected a finite number, got -.inf"},
    {"NaNInList", "trailers: [80]", "trailers: [.NaN]",
     "goal.trailers[0]: expected a finite number"},
    {"TrailerCountMismatchStart", "trailers: [0]", "trailers: [0, 0]",
     ":12: start.trailers: expected 1 headings (one per trailer in vehicle.trailers), got 2"},
    {"TrailerCountMismatchEmpty", "trailers: [80]", "trailers: []",
     "goal.trailers: expected 1 headings"},
    {"TrailerSteeringWithoutSteerable", "trailers: [0]}", "trailers: [0], trailer_steering: [3]}",
     "start.trailer_steering: expected 0 angles"},
    {"MalformedYaml", "start: {x: 0, y: 0, heading: 0, trailers: [0]}",
     "start: {x: 0, y: 0, heading: 0, trailers: [0]", ": malformed YAML"},
    {"MalformedYamlIndent", "    width: 22\n", "    width: 22\n   oops: 1\n", ": malformed YAML"},
    {"BadUnits", "units: inch", "units: feet", ":2: units: expected inch or m, got \"feet\""},
    {"BadName", "name: tt-test", "name: a/b", "name: expected a name usable as a folder name"},
    {"NonIncreasingUntil", "{until: 0.5, speed: 150, steering_rate: 10}\n    - {until: 1,",
     "{until: 0.5, speed: 150, steering_rate: 10}\n    - {until: 0.4, speed: 1}\n"
     "    - {until: 1,",
     ":27: planner.initial_guess[1].until: expected a time in (0.5, 1] (increasing), got 0.4"},
    {"EqualUntil", "{until: 0.5, speed: 150, steering_rate: 10}\n    - {until: 1,",
     "{until: 0.5, speed: 150, steering_rate: 10}\n    - {until: 0.5, speed: 1}\n"
     "    - {until: 1,",
     "planner.initial_guess[1].until: expected a time in (0.5, 1]"},
    {"LastUntilNotOne", "{until: 1, speed: -150}", "{until: 0.9, speed: -150}",
     "planner.initial_guess[1].until: expected the last segment to end at 1, got 0.9"},
    {"UntilAboveOne", "{until: 1, speed: -150}", "{until: 1.5, speed: -150}",
     "planner.initial_guess[1].until: expected a time in (0.5, 1]"},
    {"MissingUntil", "{until: 1, speed: -150}", "{speed: -150}",
     "planner.initial_guess[1].until: missing required key"},
    {"EmptyGuess",
     "  initial_guess:\n    - {until: 0.5, speed: 150, steering_rate: 10}\n"
     "    - {until: 1, speed: -150}\n",
     "  initial_guess: []\n", "planner.initial_guess: expected at least one segment"},
    {"GuessBothFroms",
     "  initial_guess:\n    - {until: 0.5, speed: 150, steering_rate: 10}\n"
     "    - {until: 1, speed: -150}\n",
     "  initial_guess: {from: a, from_plan: b.json}\n",
     "planner.initial_guess: expected exactly one of from: NAME or from_plan: FILE"},
    {"FromPlanMissingFile",
     "  initial_guess:\n    - {until: 0.5, speed: 150, steering_rate: 10}\n"
     "    - {until: 1, speed: -150}\n",
     "  initial_guess: {from_plan: none/plan.json}\n", "planner.initial_guess.from_plan: "},
    {"FromWithSlash",
     "  initial_guess:\n    - {until: 0.5, speed: 150, steering_rate: 10}\n"
     "    - {until: 1, speed: -150}\n",
     "  initial_guess: {from: ../x}\n", "planner.initial_guess.from: expected the name of a"},
    {"HarmonicsZero", "harmonics: 5", "harmonics: 0",
     "planner.harmonics: expected an integer >= 1, got 0"},
    {"HarmonicsFraction", "harmonics: 5", "harmonics: 2.5",
     "planner.harmonics: expected an integer, got 2.5"},
    {"PathPointsOne", "path_points: 51", "path_points: 1",
     "planner.path_points: expected an integer >= 2, got 1"},
    {"ToleranceNegative", "tolerance: 0.02", "tolerance: -1",
     "planner.tolerance: expected a positive number, got -1"},
    {"SteeringLimitTooLarge", "steering: 30", "steering: 95",
     "limits.steering: expected an angle in (0, 90) degrees, got 95"},
    {"ObstacleTooFewPoints", "[[-100, -40], [43, -40], [43, -10], [-100, -10]]",
     "[[-100, -40], [43, -40]]", "obstacles[0]: expected a polygon of at least 3 points"},
    {"ObstaclePointSize", "[43, -10], [-100, -10]]", "[43, -10, 3], [-100, -10]]",
     "obstacles[0][2]: expected 2 coordinates [x, y], got 3"},
    {"BadController", "controller: open-loop", "controller: pid",
     "simulation.controller: expected tracking or open-loop, got \"pid\""},
    {"NegativeFriction", "  max_speed: 0.4\n", "  max_speed: 0.4\n  friction: -1\n",
     "simulation.friction: expected a positive number, got -1"},
    {"NegativeObjectiveWeight", "  max_iterations: 40\n",
     "  max_iterations: 40\n  objective: {length: -1}\n",
     "planner.objective.length: expected a number from 0 to 1e+06, got -1"},
    {"SteeringEffortWithoutLength", "  max_iterations: 40\n",
     "  max_iterations: 40\n  objective: {steering_effort: 1, cusps: 0.2}\n",
     "planner.objective: expected a length or trailer_length weight beside steering_effort and "
     "peak_steering_rate"},
    {"HugeObjectiveWeight", "  max_iterations: 40\n",
     "  max_iterations: 40\n  objective: {length: 1e308}\n",
     "planner.objective.length: expected a number from 0 to 1e+06, got 1e308"},
    {"EffortTwice", "  max_iterations: 40\n",
     "  max_iterations: 40\n  objective: {effort: 1, steering_effort: 1}\n",
     "planner.objective.effort: expected either effort or steering_effort (the same weight), got "
     "both"},
    {"UnknownObjectiveKey", "  max_iterations: 40\n",
     "  max_iterations: 40\n  objective: {lenght: 1}\n", "planner.objective.lenght: unknown key"},
    {"ZeroObjectiveBudget", "  max_iterations: 40\n",
     "  max_iterations: 40\n  objective: {length: 1, time_budget: 0}\n",
     "planner.objective.time_budget: expected a positive number, got 0"},
    {"TooManyRestarts", "  max_iterations: 40\n",
     "  max_iterations: 40\n  objective: {length: 1, restarts: 3}\n",
     "planner.objective.restarts: expected an integer from 0 to 2, got 3"},
    {"NegativeRestarts", "  max_iterations: 40\n",
     "  max_iterations: 40\n  objective: {length: 1, restarts: -1}\n",
     "planner.objective.restarts: expected an integer >= 0, got -1"},
    {"ZeroAcceleration", "  max_speed: 0.4\n", "  max_speed: 0.4\n  max_acceleration: 0\n",
     "simulation.max_acceleration: expected a positive number, got 0"},
    {"NegativeSteeringRate", "  max_speed: 0.4\n", "  max_speed: 0.4\n  max_steering_rate: -5\n",
     "simulation.max_steering_rate: expected a positive number, got -5"},
    {"MissingMesh", "    width: 22\n", "    width: 22\n    mesh: none.obj\n",
     "vehicle.tractor.mesh: no such file: "},
};

INSTANTIATE_TEST_SUITE_P(Bad, BadScenarioTest, ::testing::ValuesIn(kBadCases),
                         [](const ::testing::TestParamInfo<BadCase>& info) {
                           return std::string(info.param.name);
                         });

TEST(ScenarioLoaderTest, WholeFileProblems) {
  TempDir dir;
  for (const char* text : {"", "# only a comment\n", "- 1\n- 2\n", "just a string\n"}) {
    const std::string path = dir.Write("whole.yaml", text);
    const std::string message = LoadError(path);
    EXPECT_EQ(message.rfind(path + ":", 0), 0u) << "for \"" << text << "\": " << message;
  }
}

}  // namespace
}  // namespace pathwarp
