#include "pathwarp/tools/plan_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "pathwarp/tools/input_error.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

namespace fs = std::filesystem;
using ::pathwarp::testing::ReadAll;
using ::pathwarp::testing::TempDir;

// a small tractor-trailer plan: n = 5 states, m = 2 inputs, K = 2, N = 4
Plan MakePlan() {
  Plan plan;
  plan.scenario = "tt-dock";
  plan.units = LengthUnit::kMeter;
  plan.state_names = {"x", "y", "steering", "heading", "trailer1_heading"};
  plan.input_names = {"speed", "steering_rate"};
  plan.harmonics = 2;
  plan.coefficients.resize(2, 5);
  // coefficients within the reader's limit (|c| <= 1e6, input_limits.h);
  // the extreme magnitudes are in the states below
  plan.coefficients << 0.1, 1.0 / 3, -2e-300, 7, 999999.99999999988,  //
      -0.5, 2.0 / 3, 0, 123456.789123456789, -1e-7;
  plan.t.resize(4);
  plan.t << 0, 1.0 / 3, 2.0 / 3, 1;
  plan.states.resize(4, 5);
  plan.inputs.resize(4, 2);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 5; ++j) plan.states(i, j) = std::sin(1.0 + i * 5 + j);
    for (int j = 0; j < 2; ++j) plan.inputs(i, j) = std::cos(0.5 + i * 2 + j) * 100;
  }
  plan.states(0, 0) = 1e300;
  plan.states(0, 1) = 123456789.123456789;
  SolverSummary& s = plan.summary;
  s.status = SolverStatus::kConverged;
  s.message = "converged: \"end-point\" error below tolerance";
  s.iterations = 2;
  s.solve_time_ms = 4.25;
  s.end_point_error = 0.004;
  s.max_violation = 0;
  s.history = {{0, 40.0, 12.1, 50.5, 0.0, false},
               {1, 3.5, 0.5, 4.25, 0.7, true},
               {2, 0.004, 0, 0.01, 1.0, false}};
  return plan;
}

void ExpectSamePlan(const Plan& a, const Plan& b) {
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.units, b.units);
  EXPECT_EQ(a.state_names, b.state_names);
  EXPECT_EQ(a.input_names, b.input_names);
  EXPECT_EQ(a.harmonics, b.harmonics);
  // exact: numbers are written with enough digits to read back
  EXPECT_EQ(a.coefficients, b.coefficients);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.states, b.states);
  EXPECT_EQ(a.inputs, b.inputs);
  EXPECT_EQ(a.summary.status, b.summary.status);
  EXPECT_EQ(a.summary.message, b.summary.message);
  EXPECT_EQ(a.summary.iterations, b.summary.iterations);
  EXPECT_EQ(a.summary.solve_time_ms, b.summary.solve_time_ms);
  EXPECT_EQ(a.summary.end_point_error, b.summary.end_point_error);
  EXPECT_EQ(a.summary.max_violation, b.summary.max_violation);
  ASSERT_EQ(a.summary.history.size(), b.summary.history.size());
  for (size_t i = 0; i < a.summary.history.size(); ++i) {
    const IterationRecord& x = a.summary.history[i];
    const IterationRecord& y = b.summary.history[i];
    EXPECT_EQ(x.iteration, y.iteration);
    EXPECT_EQ(x.end_point_error, y.end_point_error);
    EXPECT_EQ(x.max_violation, y.max_violation);
    EXPECT_EQ(x.residual_norm, y.residual_norm);
    EXPECT_EQ(x.step, y.step);
    EXPECT_EQ(x.damped, y.damped);
  }
}

// files in `dir` (names only)
std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// the message of the InputError that reading `path` throws ("" if none)
std::string ReadError(const std::string& path) {
  try {
    ReadPlanJson(path);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return "";
}

TEST(PlanIoTest, JsonRoundTrip) {
  TempDir dir;
  const Plan plan = MakePlan();
  const std::string path = (dir.path() / "out" / "tt" / "plan.json").string();
  WritePlanJson(plan, path);
  ExpectSamePlan(plan, ReadPlanJson(path));
  EXPECT_EQ(Listing(dir.path() / "out" / "tt"), std::vector<std::string>{"plan.json"});
}

TEST(PlanIoTest, OptimizationRoundTrip) {
  TempDir dir;
  Plan plan = MakePlan();
  OptimizeSummary& o = plan.optimization;
  o.ran = true;
  o.message = "the cost stopped improving";
  o.iterations = 12;
  o.accepted = 9;
  o.time_ms = 87.5;
  o.before = {262.1, 249.5, 4.7, 0.36, 12.9, 8.8, 1.75};
  o.after = {231.9, 230.2, 2.1, 0.02, 17.7, 9.2, 1.52};
  o.start = "length-search-1";
  OptimizeStart first;
  first.start = "feasible";
  first.descended = true;
  first.message = "no step length decreased the cost";
  first.cost = 1.61;
  first.accepted = 4;
  first.time_ms = 40.5;
  OptimizeStart second = first;
  second.start = "length-search-1";
  second.cost = 1.52;
  second.search_length = 240.5;
  OptimizeStart third;
  third.start = "length-search-2";
  third.message = "search: the time limit ran out";
  o.starts = {first, second, third};
  plan.feasible_coefficients = plan.coefficients * 0.5;
  plan.feasible_states = plan.states * 0.25;
  const std::string path = (dir.path() / "plan.json").string();
  WritePlanJson(plan, path);
  const nlohmann::json j = nlohmann::json::parse(ReadAll(path));
  EXPECT_EQ(j["optimization"]["before"]["length"], 262.1);
  EXPECT_EQ(j["optimization"]["after"]["cost"], 1.52);
  // INTERFACES.md section 6: cost {before, after} at the top level
  EXPECT_EQ(j["cost"]["before"], 1.75);
  EXPECT_EQ(j["cost"]["after"], 1.52);
  const Plan back = ReadPlanJson(path);
  ExpectSamePlan(plan, back);
  EXPECT_TRUE(back.optimization.ran);
  EXPECT_EQ(back.optimization.message, o.message);
  EXPECT_EQ(back.optimization.accepted, 9);
  EXPECT_EQ(back.optimization.before.trailer_length, 249.5);
  EXPECT_EQ(back.optimization.after.peak_steering_rate, 9.2);
  EXPECT_EQ(back.feasible_coefficients, plan.feasible_coefficients);
  EXPECT_EQ(back.feasible_states, plan.feasible_states);
  // the starts: the cost only where the descent ran
  EXPECT_EQ(j["optimization"]["start"], "length-search-1");
  ASSERT_EQ(j["optimization"]["starts"].size(), 3u);
  EXPECT_FALSE(j["optimization"]["starts"][0].contains("search_length"));
  EXPECT_FALSE(j["optimization"]["starts"][2].contains("cost"));
  EXPECT_EQ(back.optimization.start, "length-search-1");
  ASSERT_EQ(back.optimization.starts.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const OptimizeStart& a = o.starts[i];
    const OptimizeStart& b = back.optimization.starts[i];
    EXPECT_EQ(b.start, a.start);
    EXPECT_EQ(b.descended, a.descended);
    EXPECT_EQ(b.message, a.message);
    EXPECT_EQ(b.cost, a.cost);
    EXPECT_EQ(b.accepted, a.accepted);
    EXPECT_EQ(b.search_length, a.search_length);
    EXPECT_EQ(b.time_ms, a.time_ms);
  }
  // without the stage: no key
  EXPECT_FALSE(nlohmann::json::parse(PlanToJson(MakePlan())).contains("optimization"));
  EXPECT_FALSE(nlohmann::json::parse(PlanToJson(MakePlan())).contains("cost"));
}

TEST(PlanIoTest, JsonHasTheContractFields) {
  const nlohmann::json j = nlohmann::json::parse(PlanToJson(MakePlan()));
  EXPECT_EQ(j["format"], "pathwarp-plan/1");
  EXPECT_EQ(j["scenario"], "tt-dock");
  EXPECT_EQ(j["units"], "m");
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["iterations"], 2);
  EXPECT_EQ(j["solve_time_ms"], 4.25);
  EXPECT_EQ(j["end_point_error"], 0.004);
  EXPECT_EQ(j["max_violation"], 0.0);
  EXPECT_EQ(j["state_names"].size(), 5u);
  EXPECT_EQ(j["input_names"][1], "steering_rate");
  EXPECT_EQ(j["basis"]["type"], "fourier");
  EXPECT_EQ(j["basis"]["harmonics"], 2);
  ASSERT_EQ(j["coefficients"].size(), 2u);
  EXPECT_EQ(j["coefficients"][0].size(), 5u);
  EXPECT_EQ(j["t"].size(), 4u);
  ASSERT_EQ(j["states"].size(), 4u);  // one row per path point
  EXPECT_EQ(j["states"][0].size(), 5u);
  ASSERT_EQ(j["inputs"].size(), 4u);
  EXPECT_EQ(j["inputs"][0].size(), 2u);
  ASSERT_EQ(j["history"].size(), 3u);
  EXPECT_EQ(j["history"][1]["iteration"], 1);
  EXPECT_EQ(j["history"][1]["end_point_error"], 3.5);
  EXPECT_EQ(j["history"][1]["max_violation"], 0.5);
  EXPECT_EQ(j["history"][1]["step"], 0.7);
  EXPECT_EQ(j["history"][1]["damped"], true);
}

TEST(PlanIoTest, NonFiniteNumbersAreWrittenAsNull) {
  TempDir dir;
  Plan plan = MakePlan();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  plan.states(1, 2) = nan;
  plan.inputs(3, 0) = -inf;
  plan.summary.end_point_error = inf;
  plan.summary.history[0].residual_norm = nan;
  plan.summary.status = SolverStatus::kSingular;

  const std::string text = PlanToJson(plan);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(text);  // valid JSON
  EXPECT_TRUE(j["states"][1][2].is_null());
  EXPECT_TRUE(j["end_point_error"].is_null());
  EXPECT_EQ(j["status"], "singular");

  // null reads back as NaN
  const std::string path = (dir.path() / "plan.json").string();
  WritePlanJson(plan, path);
  const Plan back = ReadPlanJson(path);
  EXPECT_TRUE(std::isnan(back.states(1, 2)));
  EXPECT_TRUE(std::isnan(back.inputs(3, 0)));
  EXPECT_TRUE(std::isnan(back.summary.end_point_error));
  EXPECT_TRUE(std::isnan(back.summary.history[0].residual_norm));
  EXPECT_EQ(back.summary.status, SolverStatus::kSingular);
  EXPECT_EQ(back.states(0, 0), plan.states(0, 0));
}

TEST(PlanIoTest, CsvHeaderAndRows) {
  TempDir dir;
  Plan plan = MakePlan();
  plan.states(2, 1) = std::numeric_limits<double>::quiet_NaN();
  const std::string path = (dir.path() / "plan.csv").string();
  WritePlanCsv(plan, path);

  std::istringstream in(ReadAll(path));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "t,x,y,steering,heading,trailer1_heading,speed,steering_rate");
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(std::getline(in, line)) << "row " << i;
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    ASSERT_EQ(fields.size(), 8u) << line;
    EXPECT_EQ(std::stod(fields[0]), plan.t(i));
    for (int j = 0; j < 5; ++j) {
      if (i == 2 && j == 1) {
        EXPECT_EQ(fields[1 + j], "nan");
      } else {
        EXPECT_EQ(std::stod(fields[1 + j]), plan.states(i, j)) << "row " << i << " col " << j;
      }
    }
    for (int j = 0; j < 2; ++j) EXPECT_EQ(std::stod(fields[6 + j]), plan.inputs(i, j));
  }
  EXPECT_FALSE(std::getline(in, line));
}

TEST(PlanIoTest, InconsistentShapesAreRejectedOnWrite) {
  Plan plan = MakePlan();
  plan.states.conservativeResize(4, 4);
  EXPECT_THROW(PlanToJson(plan), std::invalid_argument);
  EXPECT_THROW(PlanToCsv(plan), std::invalid_argument);
}

TEST(PlanIoTest, ReadErrorsNameFileAndKey) {
  TempDir dir;
  const std::string good = PlanToJson(MakePlan());
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  };
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"{\"format\": ", ": invalid JSON: "},
      {"[1, 2]", ": expected a JSON object"},
      {edited("pathwarp-plan/1", "pathwarp-plan/9"),
       ": format: expected \"pathwarp-plan/1\", got \"pathwarp-plan/9\""},
      {edited("\"status\": \"converged\"", "\"status\": \"done\""), ": status: expected one of"},
      {edited("\"units\": \"m\"", "\"units\": \"ft\""), ": units: expected \"inch\" or \"m\""},
      {edited("\"iterations\": 2", "\"iterations\": \"two\""),
       ": iterations: expected an integer, got \"two\""},
      {edited("\"harmonics\": 2", "\"harmonics\": 3"),
       ": coefficients[0]: expected 7 numbers (2 * harmonics + 1), got 5"},
      {edited("\"t\": [0.0, ", "\"t\": ["), ": states: expected 3 rows"},
      {edited("\"input_names\": [\"speed\", \"steering_rate\"]", "\"input_names\": [\"speed\"]"),
       ": coefficients: expected 1 rows (one per input), got 2"},
      {edited("\"format\": \"pathwarp-plan/1\",", ""), ": format: missing required key"},
      {edited("\"step\": 0.7", "\"step\": true"), ": history[1].step: expected a number, got true"},
      // a number beyond a double: nlohmann's out_of_range, not a parse_error (found by fuzzing)
      {edited("\"step\": 0.7", "\"step\": 0.28e30860366694"), ": invalid JSON: number overflow"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.Write("bad.json", c.text);
    const std::string message = ReadError(path);
    EXPECT_EQ(message.rfind(path + ":", 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }

  const std::string missing = (dir.path() / "none.json").string();
  EXPECT_EQ(ReadError(missing).rfind(missing + ": cannot open", 0), 0u) << ReadError(missing);
}

}  // namespace
}  // namespace pathwarp
