// Batch shards (batch_shards.h): a shard's summary.json read back, shards
// merged into the whole run's rows (summary.json text equal to a single
// run's), and the refusals naming the file.
#include "pathwarp/tools/batch_shards.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pathwarp/tools/input_error.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

using ::pathwarp::testing::TempDir;

std::vector<BatchRow> Rows(int n) {
  std::vector<BatchRow> rows;
  for (int i = 0; i < n; ++i) {
    BatchRow r;
    r.file = std::string("s/") + std::to_string(i) + ".yaml";
    r.scenario = std::string("s") + std::to_string(i);
    r.planned = true;
    r.status = "converged";
    r.iterations = i + 1;
    r.solve_time_ms = 1.5 * i;
    r.end_point_error = 1e-3 / (i + 1);
    r.max_violation = 0;
    r.replayed = i != 2;
    r.tracking_error_m = 1e-4 * i;
    r.final_error_m = 2e-5 * i;
    r.slip_mps = 3e-4;
    r.collisions = i == 2 ? 0 : i % 2;
    r.feasible = i % 2 == 0;
    r.verdict = r.replayed ? (r.feasible ? "feasible" : "infeasible: collision") : "";
    if (i % 3 == 1) {  // planner.objective's stage ran (batch --optimize)
      r.optimized = true;
      r.cost_before = 1.75;
      r.cost_after = 1.25 + 0.01 * i;
    }
    if (i == 4) {
      r = BatchRow{};
      r.file = "s/bad.yaml";
      r.scenario = "bad";
      r.status = "error";
      r.error = "s/bad.yaml: units: expected inch or m";
    }
    rows.push_back(r);
  }
  return rows;
}

TEST(BatchShards, MergedShardsGiveTheSingleRunsSummary) {
  TempDir tmp;
  const std::vector<BatchRow> rows = Rows(7);
  std::vector<BatchSummary> shards;
  std::vector<std::string> paths;
  for (int i : {2, 0, 1}) {  // any order
    const Shard shard{i, 3};
    const std::vector<BatchRow> part(rows.begin() + shard.begin(7), rows.begin() + shard.end(7));
    paths.push_back(tmp.Write("s" + std::to_string(i) + ".json", ShardSummaryJson(part, shard, 7)));
    shards.push_back(ReadBatchSummaryJson(paths.back()));
    ASSERT_TRUE(shards.back().shard);
    EXPECT_EQ(shards.back().shard->index, i);
  }
  EXPECT_EQ(BatchSummaryJson(MergeBatchSummaries(shards, paths)), BatchSummaryJson(rows));

  // refusals
  const auto error_of = [](const std::vector<BatchSummary>& s,
                           const std::vector<std::string>& p) -> std::string {
    try {
      MergeBatchSummaries(s, p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of({shards[0], shards[0], shards[1]}, paths).find("given twice"),
            std::string::npos);
  EXPECT_NE(error_of({shards[0], shards[1]}, {paths[0], paths[1]}).find("missing"),
            std::string::npos);
  BatchSummary other = shards[1];
  other.files = 8;
  const std::string e = error_of({shards[0], other, shards[2]}, paths);
  EXPECT_NE(e.find(paths[1]), std::string::npos) << e;
  BatchSummary whole;
  whole.rows = rows;
  EXPECT_NE(error_of({whole}, {"whole.json"}).find("not a shard output"), std::string::npos);
}

TEST(BatchShards, BadFilesNameTheKey) {
  TempDir tmp;
  const auto error_of = [&](const std::string& text) -> std::string {
    try {
      ReadBatchSummaryJson(tmp.Write("summary.json", text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("{").find("malformed JSON"), std::string::npos);
  EXPECT_NE(error_of(R"({"format": "x"})").find("format"), std::string::npos);
  EXPECT_NE(error_of(R"({"format": "pathwarp-batch/1", "scenarios": [{"file": 3}]})")
                .find("scenarios[0].file"),
            std::string::npos);
  const std::string row =
      R"({"file": "a.yaml", "scenario": "a", "error": null, "status": "converged",
          "iterations": 1, "solve_time_ms": 1, "end_point_error": 0, "max_violation": 0,
          "replayed": false, "tracking_error_m": null, "final_error_m": null, "slip_mps": null,
          "collisions": null, "feasible": false, "verdict": "", "passed": false, )";
  EXPECT_EQ(error_of(R"({"format": "pathwarp-batch/1", "scenarios": [)" + row + R"("cost": 3}]})"),
            tmp.path().string() +
                "/summary.json: scenarios[0].cost: expected an object "
                "{before, after}");
  EXPECT_NE(error_of(R"({"format": "pathwarp-batch/1", "scenarios": [)" + row +
                     R"("cost": {"before": 1}}]})")
                .find("scenarios[0].cost.after: missing"),
            std::string::npos);
}

}  // namespace
}  // namespace pathwarp
