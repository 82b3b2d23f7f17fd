#include "pathwarp/tools/batch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/plan_io.h"
#include "tools/car_scenario.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

using ::pathwarp::testing::TempDir;

std::string Car(const std::string& guess) { return testing::CarScenarioYaml(guess); }

const std::string kSegments = "[{until: 1.0, speed: 10, steering_rate: 0}]";

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not an InputError: ") + e.what();
  }
  return "";
}

TEST(CollectScenarioFilesTest, SortsFolderFilesAndDropsRepeats) {
  TempDir dir;
  const std::string b = dir.Write("b.yaml", Car(kSegments));
  const std::string a = dir.Write("a.yaml", Car(kSegments));
  dir.Write("notes.txt", "not a scenario");
  const std::vector<std::string> files = CollectScenarioFiles({dir.path().string(), a});
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0], a);
  EXPECT_EQ(files[1], b);
}

TEST(CollectScenarioFilesTest, NamesAMissingPathAndAnEmptyFolder) {
  TempDir dir;
  const std::string missing = (dir.path() / "nope.yaml").string();
  EXPECT_EQ(Message([&] { CollectScenarioFiles({missing}); }),
            missing + ": no such file or folder");
  EXPECT_EQ(Message([&] { CollectScenarioFiles({dir.path().string()}); }),
            dir.path().string() + ": no *.yaml scenario files in this folder");
}

TEST(RunBatchTest, RowsInFileOrderWithErrorsAndChains) {
  TempDir dir;
  const std::string a = dir.Write("a.yaml", Car(kSegments));
  const std::string b = dir.Write("b.yaml", Car("{from: a}"));
  const std::string bad = dir.Write("bad.yaml", "units: furlong\n");
  const std::string c = dir.Write("c.yaml", Car("{from: d}"));
  const std::string d = dir.Write("d.yaml", Car("{from: c}"));

  std::vector<std::string> finished;
  std::mutex mutex;
  BatchOptions options;
  options.jobs = 2;
  int last_done = 0;
  options.on_done = [&](const BatchRow& row, int done, int total) {
    std::lock_guard<std::mutex> lock(mutex);
    finished.push_back(row.scenario);
    EXPECT_EQ(total, 5);
    EXPECT_EQ(done, last_done + 1);
    last_done = done;
  };
  // b first: its source a still runs before it
  const std::vector<BatchRow> rows = RunBatch({b, a, bad, c, d}, options);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(finished.size(), 5u);

  EXPECT_EQ(rows[0].scenario, "b");
  EXPECT_EQ(rows[1].scenario, "a");
  EXPECT_TRUE(rows[0].error.empty()) << rows[0].error;
  EXPECT_EQ(rows[0].status, "converged");
#ifdef PATHWARP_HAVE_SIM
  EXPECT_TRUE(rows[0].replayed);
#endif
  const auto a_at = std::find(finished.begin(), finished.end(), "a");
  const auto b_at = std::find(finished.begin(), finished.end(), "b");
  EXPECT_LT(a_at, b_at);
  // the batch's cached guess plans b as PlanScenarioFile does
  const Plan b_alone = PlanScenarioFile(b);
  EXPECT_EQ(rows[0].iterations, b_alone.summary.iterations);
  EXPECT_DOUBLE_EQ(rows[0].end_point_error, b_alone.summary.end_point_error);

  // a bad file and a cycle are rows with their error, not exceptions
  EXPECT_EQ(rows[2].scenario, "bad");
  EXPECT_EQ(rows[2].status, "error");
  EXPECT_NE(rows[2].error.find(bad), std::string::npos) << rows[2].error;
  EXPECT_FALSE(rows[2].Passed());
  for (int i : {3, 4}) {
    EXPECT_EQ(rows[i].status, "error");
    EXPECT_NE(rows[i].error.find("cycle of initial guesses"), std::string::npos) << rows[i].error;
  }
}

// BatchOptions::adjust (batch --optimize): every scenario runs the
// optimization stage, and a scenario whose `from` is in the batch starts from
// that scenario's optimized plan
TEST(RunBatchTest, AdjustmentReachesEveryScenarioAndChainsStartFromItsPlans) {
  TempDir dir;
  // forward, then back: a plan with a cusp that the descent shortens
  const std::string a = dir.Write("a.yaml", Car("[{until: 0.5, speed: 30, steering_rate: 0.5}, "
                                                "{until: 1.0, speed: -10, steering_rate: -0.5}]"));
  const std::string b = dir.Write("b.yaml", Car("{from: a}"));
  BatchOptions options;
  options.jobs = 2;
  options.output_dir = (dir.path() / "out").string();
  int adjusted = 0;
  std::mutex mutex;
  options.adjust = [&](Scenario* s) {
    std::lock_guard<std::mutex> lock(mutex);
    ++adjusted;
    s->planner.objective.length = 1;
    s->planner.objective.restarts = 0;
    s->planner.objective.time_budget = 600;  // no clock: the descent stops on its own criteria
  };
  const std::vector<BatchRow> rows = RunBatch({a, b}, options);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_GE(adjusted, 2);
  for (const BatchRow& r : rows) {
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_TRUE(r.optimized) << r.scenario;
    EXPECT_DOUBLE_EQ(r.cost_before, 1.0) << r.scenario;  // the length weight: 1 at the start
    EXPECT_LT(r.cost_after, r.cost_before) << r.scenario;
  }
  const Plan plan_a = ReadPlanJson((dir.path() / "out" / "a" / "plan.json").string());
  const Plan plan_b = ReadPlanJson((dir.path() / "out" / "b" / "plan.json").string());
  // a's optimization moved its plan; b's feasibility-only plan is a's optimized one (the
  // same start and goal: the refinement keeps it), not a's feasibility-only one
  EXPECT_GT((plan_a.coefficients - plan_a.feasible_coefficients).norm(), 1e-3);
  EXPECT_LT((plan_b.feasible_coefficients - plan_a.coefficients).norm(), 1e-6);
  // the summary records the stage's cost, as plan.json does
  const nlohmann::json summary = nlohmann::json::parse(BatchSummaryJson(rows));
  EXPECT_DOUBLE_EQ(summary["scenarios"][0]["cost"]["before"].get<double>(), 1.0);

  // without the adjustment neither runs the stage, and the summary has no cost
  const std::vector<BatchRow> plain = RunBatch({a, b}, {});
  for (const BatchRow& r : plain) EXPECT_FALSE(r.optimized) << r.scenario;
  EXPECT_FALSE(nlohmann::json::parse(BatchSummaryJson(plain))["scenarios"][0].contains("cost"));

  // an adjustment that leaves a scenario invalid is each row's error, naming the file
  options.adjust = [](Scenario* s) { s->planner.objective.length = -1; };
  const std::vector<BatchRow> bad = RunBatch({a, b}, options);
  for (size_t i = 0; i < bad.size(); ++i) {
    EXPECT_EQ(bad[i].status, "error");
    EXPECT_NE(bad[i].error.find(i == 0 ? a : b), std::string::npos) << bad[i].error;
    EXPECT_NE(bad[i].error.find("planner.objective"), std::string::npos) << bad[i].error;
  }

  // when only the source fails, its dependent does not fall back on the
  // source's file: its row names the source that failed in this batch
  options.adjust = [](Scenario* s) {
    if (s->name == "a") s->planner.objective.length = -1;
  };
  const std::vector<BatchRow> source_failed = RunBatch({b, a}, options);
  EXPECT_NE(source_failed[1].error.find("planner.objective"), std::string::npos)
      << source_failed[1].error;
  EXPECT_EQ(source_failed[0].status, "error");
  EXPECT_EQ(source_failed[0].error,
            b + ": planner.initial_guess.from: the scenario it starts from, " + a +
                ", failed in this batch (see its row)");
}

TEST(RunBatchTest, RejectsInvalidOptions) {
  BatchOptions options;
  options.jobs = -1;
  EXPECT_THROW(RunBatch({}, options), std::invalid_argument);
}

BatchRow Row(const std::string& name) {
  BatchRow r;
  r.file = name + ".yaml";
  r.scenario = name;
  r.planned = true;
  r.status = "converged";
  r.iterations = 10;
  r.replayed = true;
  r.tracking_error_m = 0.002;
  r.final_error_m = 0.001;
  r.slip_mps = 0.004;
  r.collisions = 0;
  r.feasible = true;
  r.verdict = "feasible";
  return r;
}

TEST(SummaryTest, JsonCsvAndTable) {
  BatchRow failed;
  failed.file = "x, \"y\".yaml";
  failed.scenario = "x";
  failed.status = "error";
  failed.error = "x.yaml: units: expected inch or m";
  const std::vector<BatchRow> rows = {Row("a"), failed};

  const nlohmann::json j = nlohmann::json::parse(BatchSummaryJson(rows));
  EXPECT_EQ(j["format"], "pathwarp-batch/1");
  EXPECT_EQ(j["passed"], false);
  ASSERT_EQ(j["scenarios"].size(), 2u);
  EXPECT_EQ(j["scenarios"][0]["passed"], true);
  EXPECT_DOUBLE_EQ(j["scenarios"][0]["tracking_error_m"].get<double>(), 0.002);
  EXPECT_TRUE(j["scenarios"][1]["iterations"].is_null());
  EXPECT_EQ(j["scenarios"][1]["error"], failed.error);

  const std::string csv = BatchSummaryCsv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "file,scenario,status,iterations,solve_time_ms,end_point_error,max_violation,"
            "tracking_error_m,final_error_m,slip_mps,collisions,feasible,verdict,passed,error,"
            "cost_before,cost_after");
  EXPECT_NE(csv.find("\"x, \"\"y\"\".yaml\",x,error,"), std::string::npos) << csv;
  // the optimization stage's cost: the last two columns, empty when it did not run
  EXPECT_NE(csv.find(",x.yaml: units: expected inch or m,,\n"), std::string::npos) << csv;
  BatchRow optimized = Row("o");
  optimized.optimized = true;
  optimized.cost_before = 1.75;
  optimized.cost_after = 1.25;
  const std::string optimized_csv = BatchSummaryCsv({optimized});
  EXPECT_EQ(optimized_csv.substr(optimized_csv.size() - 11), ",1.75,1.25\n") << optimized_csv;

  const std::string table = BatchSummaryTable(rows);
  EXPECT_NE(table.find("error: " + failed.error), std::string::npos) << table;
  EXPECT_NE(table.find("1 of 2 scenarios"), std::string::npos) << table;
}

TEST(BaselineTest, EqualRowsPass) {
  const std::vector<BatchRow> rows = {Row("a"), Row("b")};
  const BaselineComparison c = CompareWithBaseline(MakeBaseline(rows), rows);
  EXPECT_TRUE(c.Passed());
  EXPECT_TRUE(c.notes.empty());
}

TEST(BaselineTest, ToleranceIsTheLargerOfAbsoluteAndRelative) {
  const Baseline baseline = MakeBaseline({Row("a")});
  BatchRow r = Row("a");
  r.tracking_error_m = 0.002 + 0.00029;  // within 15 % of 2 mm
  r.iterations = 12;                     // within 2
  r.slip_mps = 0.004 + 0.00059;          // within 15 % of 4 mm/s
  EXPECT_TRUE(CompareWithBaseline(baseline, {r}).Passed());

  r.tracking_error_m = 0.00231;  // beyond 15 %
  r.iterations = 13;
  const BaselineComparison c = CompareWithBaseline(baseline, {r});
  ASSERT_EQ(c.regressions.size(), 2u);
  EXPECT_EQ(c.regressions[0].ToString(),
            "regression: a: iterations: baseline 10, now 13 "
            "(allowed <= 12)");
  EXPECT_EQ(c.regressions[1].ToString(),
            "regression: a: tracking_error_m: baseline 0.002 m, "
            "now 0.00231 m (allowed <= 0.0023 m)");

  // small values: the 0.05 mm floor dominates
  BatchRow small = Row("s");
  small.final_error_m = 0.0001;
  const Baseline small_baseline = MakeBaseline({small});
  small.final_error_m = 0.000149;
  EXPECT_TRUE(CompareWithBaseline(small_baseline, {small}).Passed());
  small.final_error_m = 0.000151;
  const BaselineComparison f = CompareWithBaseline(small_baseline, {small});
  ASSERT_EQ(f.regressions.size(), 1u);
  EXPECT_EQ(f.regressions[0].metric, "final_error_m");

  // large values: 20 % dominates
  BatchRow big = Row("b");
  big.iterations = 50;
  const Baseline big_baseline = MakeBaseline({big});
  big.iterations = 60;
  EXPECT_TRUE(CompareWithBaseline(big_baseline, {big}).Passed());
  big.iterations = 61;
  EXPECT_FALSE(CompareWithBaseline(big_baseline, {big}).Passed());
}

TEST(BaselineTest, VerdictAndCollisionsMustMatchExactly) {
  BatchRow was = Row("a");
  was.verdict = "infeasible: max_slip collision";
  was.feasible = false;
  was.collisions = 2;
  was.status = "max_iterations";
  const Baseline baseline = MakeBaseline({was});

  // better figures are notes; a better verdict or fewer collisions are
  // changes the baseline must record
  BatchRow better = was;
  better.status = "converged";
  better.tracking_error_m = 0.0001;
  BaselineComparison c = CompareWithBaseline(baseline, {better});
  EXPECT_TRUE(c.Passed());
  EXPECT_EQ(c.notes.size(), 2u);  // status, tracking error
  better.verdict = "infeasible: collision";
  better.collisions = 1;
  c = CompareWithBaseline(baseline, {better});
  ASSERT_EQ(c.regressions.size(), 2u);
  EXPECT_EQ(c.regressions[0].ToString(),
            "regression: a: verdict: baseline \"infeasible: max_slip collision\", now "
            "\"infeasible: collision\"; now passing: max_slip (--update-baseline records it)");
  EXPECT_EQ(c.regressions[1].ToString(),
            "regression: a: collisions: baseline 2, now 1 (allowed == 2)");

  BatchRow worse = was;
  worse.verdict = "infeasible: max_slip hitch_range";
  worse.collisions = 3;
  c = CompareWithBaseline(baseline, {worse});
  ASSERT_EQ(c.regressions.size(), 2u);
  EXPECT_EQ(c.regressions[0].ToString(),
            "regression: a: verdict: baseline \"infeasible: max_slip collision\", now "
            "\"infeasible: max_slip hitch_range\"; now failing: hitch_range; now passing: "
            "collision");
  EXPECT_EQ(c.regressions[1].ToString(),
            "regression: a: collisions: baseline 2, now 3 (allowed == 2)");

  // a converged scenario must stay converged; an error always regresses
  const Baseline converged = MakeBaseline({Row("a")});
  BatchRow stalled = Row("a");
  stalled.status = "stalled";
  c = CompareWithBaseline(converged, {stalled});
  ASSERT_EQ(c.regressions.size(), 1u);
  EXPECT_EQ(c.regressions[0].ToString(), "regression: a: status: baseline converged, now stalled");
}

TEST(BaselineTest, DivergedReplaysAreRecordedByVerdictOnly) {
  BatchRow was = Row("a");
  was.verdict = "infeasible: simulation_stable max_slip";
  was.feasible = false;
  was.tracking_error_m = 1.3;
  was.collisions = 430;
  const Baseline baseline = MakeBaseline({was});
  const BaselineEntry& entry = baseline.scenarios.at("a");
  EXPECT_TRUE(std::isnan(entry.tracking_error_m));
  EXPECT_TRUE(std::isnan(entry.final_error_m));
  EXPECT_TRUE(std::isnan(entry.slip_mps));
  EXPECT_EQ(entry.collisions, -1);
  // chaotic figures do not matter ...
  BatchRow now = was;
  now.tracking_error_m = 2.0;
  now.collisions = 9;
  BaselineComparison c = CompareWithBaseline(baseline, {now});
  EXPECT_TRUE(c.Passed());
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_NE(c.notes[0].find("diverged"), std::string::npos);
  // ... status, iterations and the failed checks do
  now.iterations = 20;
  EXPECT_FALSE(CompareWithBaseline(baseline, {now}).Passed());
  now = was;
  now.verdict = "infeasible: simulation_stable max_slip collision";
  c = CompareWithBaseline(baseline, {now});
  ASSERT_EQ(c.regressions.size(), 1u);
  EXPECT_EQ(c.regressions[0].metric, "verdict");
  // a replay that newly diverges is compared in full
  const Baseline stable = MakeBaseline({Row("a")});
  c = CompareWithBaseline(stable, {was});
  ASSERT_FALSE(c.Passed());
  EXPECT_EQ(c.regressions[0].metric, "verdict");
  EXPECT_EQ(c.regressions[1].metric, "tracking_error_m");
  // and one that no longer diverges differs in its verdict
  c = CompareWithBaseline(baseline, {Row("a")});
  ASSERT_EQ(c.regressions.size(), 1u);
  EXPECT_EQ(c.regressions[0].metric, "verdict");
}

TEST(BaselineTest, NewAndMissingScenariosAreNotes) {
  const Baseline baseline = MakeBaseline({Row("a")});
  const BaselineComparison c = CompareWithBaseline(baseline, {Row("b")});
  EXPECT_TRUE(c.Passed());
  ASSERT_EQ(c.notes.size(), 2u);
  EXPECT_NE(c.notes[0].find("b (b.yaml) is not in the baseline"), std::string::npos);
  EXPECT_NE(c.notes[1].find("a is in the baseline, not in this batch"), std::string::npos);
}

TEST(BaselineTest, JsonRoundTrip) {
  TempDir dir;
  BatchRow unreplayed = Row("u");
  unreplayed.replayed = false;
  BaselineTolerances tolerances;
  tolerances.slip_mps = {0.002, 0.5};
  BatchRow diverged = Row("d");
  diverged.verdict = "infeasible: simulation_stable collision";
  diverged.feasible = false;
  diverged.collisions = 12;
  const Baseline baseline = MakeBaseline({Row("a"), unreplayed, diverged}, tolerances);
  const std::string text = BaselineToJson(baseline);
  const std::string path = dir.Write("baseline.json", text);
  const Baseline read = ReadBaseline(path);
  EXPECT_DOUBLE_EQ(read.tolerances.slip_mps.absolute, 0.002);
  EXPECT_DOUBLE_EQ(read.tolerances.slip_mps.relative, 0.5);
  ASSERT_EQ(read.scenarios.size(), 3u);
  EXPECT_DOUBLE_EQ(read.scenarios.at("a").tracking_error_m, 0.002);
  EXPECT_TRUE(std::isnan(read.scenarios.at("u").tracking_error_m));
  EXPECT_EQ(read.scenarios.at("d").collisions, -1);
  EXPECT_TRUE(std::isnan(read.scenarios.at("d").slip_mps));
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_TRUE(j["scenarios"]["d"]["collisions"].is_null());
  EXPECT_TRUE(j["scenarios"]["d"]["tracking_error_m"].is_null());
  EXPECT_EQ(j["scenarios"]["d"]["verdict"], "infeasible: simulation_stable collision");
  EXPECT_TRUE(CompareWithBaseline(read, {Row("a"), unreplayed, diverged}).Passed());
}

TEST(BaselineTest, ReadErrorsNameTheFileAndKey) {
  TempDir dir;
  const std::string missing = (dir.path() / "none.json").string();
  EXPECT_EQ(Message([&] { ReadBaseline(missing); }), missing + ": cannot open the baseline file");
  const std::string format = dir.Write("f.json", R"({"format": "x", "scenarios": {}})");
  EXPECT_EQ(Message([&] { ReadBaseline(format); }),
            format + ": format: expected \"pathwarp-baseline/1\", got \"x\"");
  const std::string key = dir.Write(
      "k.json", R"({"format": "pathwarp-baseline/1", "scenarios": {"a": {"status": "converged",
      "verdict": "feasible", "iterations": 1.5}}})");
  EXPECT_EQ(Message([&] { ReadBaseline(key); }),
            key + ": scenarios.a.iterations: expected an integer, got 1.5");
}

}  // namespace
}  // namespace pathwarp
