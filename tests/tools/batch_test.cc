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
            "tracking_error_m,final_error_m,slip_mps,collisions,feasible,verdict,passed,error");
  EXPECT_NE(csv.find("\"x, \"\"y\"\".yaml\",x,error,"), std::string::npos) << csv;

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
  r.tracking_error_m = 0.002 + 0.00099;  // within 1 mm
  r.iterations = 12;                     // within 2
  r.slip_mps = 0.004 + 0.00099;
  EXPECT_TRUE(CompareWithBaseline(baseline, {r}).Passed());

  r.tracking_error_m = 0.0031;  // beyond 1 mm (and 20 %)
  r.iterations = 13;
  const BaselineComparison c = CompareWithBaseline(baseline, {r});
  ASSERT_EQ(c.regressions.size(), 2u);
  EXPECT_EQ(c.regressions[0].ToString(),
            "regression: a: iterations: baseline 10, now 13 "
            "(allowed <= 12)");
  EXPECT_EQ(c.regressions[1].ToString(),
            "regression: a: tracking_error_m: baseline 0.002 m, "
            "now 0.0031 m (allowed <= 0.003 m)");

  // large values: 20 % dominates
  BatchRow big = Row("b");
  big.iterations = 50;
  const Baseline big_baseline = MakeBaseline({big});
  big.iterations = 60;
  EXPECT_TRUE(CompareWithBaseline(big_baseline, {big}).Passed());
  big.iterations = 61;
  EXPECT_FALSE(CompareWithBaseline(big_baseline, {big}).Passed());
}

TEST(BaselineTest, ExactMetricsAndImprovements) {
  BatchRow was = Row("a");
  was.verdict = "infeasible: max_slip collision";
  was.feasible = false;
  was.collisions = 2;
  was.status = "max_iterations";
  const Baseline baseline = MakeBaseline({was});

  BatchRow better = was;
  better.verdict = "infeasible: collision";  // fewer failed checks
  better.collisions = 1;
  better.status = "converged";
  better.tracking_error_m = 0.0001;
  BaselineComparison c = CompareWithBaseline(baseline, {better});
  EXPECT_TRUE(c.Passed());
  EXPECT_EQ(c.notes.size(), 4u);  // status, verdict, tracking error, collisions

  BatchRow worse = was;
  worse.verdict = "infeasible: max_slip hitch_range";
  worse.collisions = 3;
  c = CompareWithBaseline(baseline, {worse});
  ASSERT_EQ(c.regressions.size(), 2u);
  EXPECT_EQ(c.regressions[0].metric, "verdict");
  EXPECT_EQ(c.regressions[1].ToString(),
            "regression: a: collisions: baseline 2, now 3 (allowed <= 2)");

  // a converged scenario must stay converged; an error always regresses
  const Baseline converged = MakeBaseline({Row("a")});
  BatchRow stalled = Row("a");
  stalled.status = "stalled";
  c = CompareWithBaseline(converged, {stalled});
  ASSERT_EQ(c.regressions.size(), 1u);
  EXPECT_EQ(c.regressions[0].ToString(), "regression: a: status: baseline converged, now stalled");
}

TEST(BaselineTest, DivergedReplaysCompareOnlyStatusVerdictAndIterations) {
  BatchRow was = Row("a");
  was.verdict = "infeasible: simulation_stable max_slip";
  was.feasible = false;
  const Baseline baseline = MakeBaseline({was});
  BatchRow now = was;
  now.tracking_error_m = 2.0;
  now.collisions = 9;
  BaselineComparison c = CompareWithBaseline(baseline, {now});
  EXPECT_TRUE(c.Passed());
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_NE(c.notes[0].find("diverged"), std::string::npos);
  now.iterations = 20;
  EXPECT_FALSE(CompareWithBaseline(baseline, {now}).Passed());
  // a replay that newly diverges is compared in full
  const Baseline stable = MakeBaseline({Row("a")});
  now = was;
  c = CompareWithBaseline(stable, {now});
  ASSERT_FALSE(c.Passed());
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
  const Baseline baseline = MakeBaseline({Row("a"), unreplayed}, tolerances);
  const std::string path = dir.Write("baseline.json", BaselineToJson(baseline));
  const Baseline read = ReadBaseline(path);
  EXPECT_DOUBLE_EQ(read.tolerances.slip_mps.absolute, 0.002);
  EXPECT_DOUBLE_EQ(read.tolerances.slip_mps.relative, 0.5);
  ASSERT_EQ(read.scenarios.size(), 2u);
  EXPECT_DOUBLE_EQ(read.scenarios.at("a").tracking_error_m, 0.002);
  EXPECT_TRUE(std::isnan(read.scenarios.at("u").tracking_error_m));
  EXPECT_TRUE(CompareWithBaseline(read, {Row("a"), unreplayed}).Passed());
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

#ifdef PATHWARP_HAVE_SIM
// The committed baseline catches a deliberately degraded tracking controller:
// LQR state tolerances 1000 times larger weaken the gains, and the docking's
// tracking error grows beyond the baseline's tolerance.
TEST(BaselineTest, DegradedControllerGainFailsTheCommittedBaseline) {
  const std::string root = PATHWARP_SOURCE_DIR;
  const Baseline baseline = ReadBaseline(root + "/tests/regression/baseline.json");
  const std::string file = root + "/scenarios/tt-dock-collision.yaml";

  BatchOptions healthy;
  const std::vector<BatchRow> rows = RunBatch({file}, healthy);
  ASSERT_TRUE(rows[0].error.empty()) << rows[0].error;
  const BaselineComparison ok = CompareWithBaseline(baseline, rows);
  for (const Regression& r : ok.regressions) ADD_FAILURE() << r.ToString();

  BatchOptions degraded;
  degraded.replay.weights.position *= 1000;
  degraded.replay.weights.steering *= 1000;
  degraded.replay.weights.heading *= 1000;
  const std::vector<BatchRow> worse = RunBatch({file}, degraded);
  const BaselineComparison c = CompareWithBaseline(baseline, worse);
  ASSERT_FALSE(c.Passed());
  bool tracking = false;
  for (const Regression& r : c.regressions) {
    EXPECT_EQ(r.scenario, "tt-dock-collision");
    if (r.metric != "tracking_error_m") continue;
    tracking = true;
    EXPECT_NE(r.ToString().find("regression: tt-dock-collision: tracking_error_m: baseline "),
              std::string::npos)
        << r.ToString();
    EXPECT_NE(r.ToString().find(", now "), std::string::npos);
  }
  EXPECT_TRUE(tracking);
}
#endif  // PATHWARP_HAVE_SIM

}  // namespace
}  // namespace pathwarp
