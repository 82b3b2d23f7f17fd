// report.html (html_report.h) from batch folders written by hand, and the
// series.csv reader and writer (scenario_outputs.h).
#include "pathwarp/tools/html_report.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "pathwarp/tools/batch.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/scenario_outputs.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

using ::pathwarp::testing::ReadAll;
using ::pathwarp::testing::TempDir;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::vector<BatchRow> Rows() {
  BatchRow ok;
  ok.file = "a/good.yaml";
  ok.scenario = "good";
  ok.planned = true;
  ok.status = "converged";
  ok.iterations = 7;
  ok.solve_time_ms = 12.5;
  ok.replayed = true;
  ok.tracking_error_m = 0.004;
  ok.final_error_m = 0.002;
  ok.slip_mps = 0.001;
  ok.feasible = true;
  ok.verdict = "feasible";
  BatchRow bad = ok;
  bad.file = "a/<bad>.yaml";
  bad.scenario = "<bad> & co";
  bad.feasible = false;
  bad.verdict = "infeasible: collision";
  bad.collisions = 2;
  BatchRow broken;
  broken.file = "a/broken.yaml";
  broken.scenario = "broken";
  broken.status = "error";
  broken.error = "a/broken.yaml: units: expected inch or m, got \"parsec\"";
  return {ok, bad, broken};
}

TEST(BatchSummaryReadTest, ReadsWhatBatchSummaryJsonWrote) {
  TempDir tmp;
  const std::vector<BatchRow> rows = Rows();
  const std::string path = tmp.Write("summary.json", BatchSummaryJson(rows));
  const std::vector<BatchRow> back = ReadBatchSummary(path);
  ASSERT_EQ(back.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].scenario, rows[i].scenario);
    EXPECT_EQ(back[i].error, rows[i].error);
    EXPECT_EQ(back[i].planned, rows[i].planned);
    EXPECT_EQ(back[i].iterations, rows[i].iterations);
    EXPECT_EQ(back[i].replayed, rows[i].replayed);
    EXPECT_EQ(back[i].verdict, rows[i].verdict);
    EXPECT_EQ(back[i].Passed(), rows[i].Passed());
  }
  EXPECT_DOUBLE_EQ(back[0].tracking_error_m, 0.004);
  EXPECT_EQ(back[1].collisions, 2);
}

TEST(BatchSummaryReadTest, NamesTheFileAndKey) {
  TempDir tmp;
  const std::string wrong = tmp.Write("a.json", R"({"format": "pathwarp-batch/2"})");
  try {
    ReadBatchSummary(wrong);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), wrong);
    EXPECT_EQ(e.key(), "format");
  }
  const std::string missing =
      tmp.Write("b.json", R"({"format": "pathwarp-batch/1", "scenarios": [{"file": "x.yaml"}]})");
  try {
    ReadBatchSummary(missing);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "scenarios[0].scenario");
  }
  EXPECT_THROW(ReadBatchSummary((tmp.path() / "none.json").string()), InputError);
}

TEST(HtmlReportTest, OneEscapedRowPerScenarioColouredByOutcome) {
  TempDir tmp;
  tmp.Write("summary.json", BatchSummaryJson(Rows()));
  const std::string html = BatchReportHtml(tmp.path().string());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(Count(html, "<tr class=\"pass\""), 1);
  EXPECT_EQ(Count(html, "<tr class=\"fail\""), 1);
  EXPECT_EQ(Count(html, "<tr class=\"error\""), 1);
  EXPECT_EQ(Count(html, "<section id="), 3);
  EXPECT_NE(html.find("&lt;bad&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(html.find("<bad>"), std::string::npos);
  EXPECT_NE(html.find("expected inch or m, got &quot;parsec&quot;"), std::string::npos);
  // mm in the table
  EXPECT_NE(html.find("<td>4</td>"), std::string::npos);
  // nothing from the network, no script
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

// the optimization stage's cost (batch --optimize): read back, and a column
// only when some plan ran it
TEST(HtmlReportTest, ShowsTheOptimizedCostWhenAPlanRanTheStage) {
  TempDir tmp;
  std::vector<BatchRow> rows = Rows();
  tmp.Write("summary.json", BatchSummaryJson(rows));
  EXPECT_EQ(BatchReportHtml(tmp.path().string()).find("optimized cost"), std::string::npos);
  rows[0].optimized = true;
  rows[0].cost_before = 1.75;
  rows[0].cost_after = 1.25;
  const std::string path = tmp.Write("summary.json", BatchSummaryJson(rows));
  const std::vector<BatchRow> back = ReadBatchSummary(path);
  ASSERT_EQ(back.size(), rows.size());
  EXPECT_TRUE(back[0].optimized);
  EXPECT_DOUBLE_EQ(back[0].cost_before, 1.75);
  EXPECT_DOUBLE_EQ(back[0].cost_after, 1.25);
  EXPECT_FALSE(back[1].optimized);
  const std::string html = BatchReportHtml(tmp.path().string());
  EXPECT_EQ(Count(html, "<th>optimized cost</th>"), 1);
  EXPECT_EQ(Count(html, "<td>1.75 &rarr; 1.25</td>"), 1);
  const std::string bad =
      tmp.Write("summary.json",
                std::string(R"({"format": "pathwarp-batch/1", "scenarios": [)") +
                    R"({"file": "x.yaml", "scenario": "x", "error": null, "status": "e",)" +
                    R"( "iterations": null, "solve_time_ms": null, "end_point_error": null,)" +
                    R"( "max_violation": null, "replayed": false, "tracking_error_m": null,)" +
                    R"( "final_error_m": null, "slip_mps": null, "collisions": null,)" +
                    R"( "feasible": false, "verdict": "", "cost": [1, 2]}]})");
  try {
    ReadBatchSummary(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "scenarios[0].cost");
  }
}

TEST(HtmlReportTest, EmbedsFiguresPlotsSeriesAndLinksVideos) {
  TempDir tmp;
  tmp.Write("summary.json", BatchSummaryJson({Rows()[0]}));
  tmp.Write("good/path.png", "\x89PNG fake");
  tmp.Write("good/angles.svg", "<svg xmlns='http://www.w3.org/2000/svg'/>");
  tmp.Write("good/histogram_tracking.svg", "<svg xmlns='http://www.w3.org/2000/svg'/>");
  tmp.Write("good/replay.mp4", "video");
  tmp.Write("good/series.csv",
            std::string(kSeriesHeader) + "\n0,0,0\n0.5,0.003,0.001\n1,0.002,0\n");
  tmp.Write("good/report.json",
            R"({"checks": [{"name": "max_position_error", "threshold": 0.05},
                           {"name": "max_slip", "threshold": 0.02}]})");
  tmp.Write("good/validation.json",
            R"({"format": "pathwarp-validation/1", "success_probability": 0.97,
                "success_interval_95": [0.93, 0.99]})");
  const std::string html = BatchReportHtml(tmp.path().string());
  EXPECT_EQ(Count(html, "src=\"data:image/png;base64,"), 1);
  EXPECT_EQ(Count(html, "src=\"data:image/svg+xml;base64,"), 2);  // angles, histogram
  EXPECT_NE(html.find("histogram_tracking"), std::string::npos);
  EXPECT_NE(html.find("href=\"good/replay.mp4\""), std::string::npos);
  EXPECT_EQ(Count(html, "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\""), 2);
  EXPECT_NE(html.find("threshold 50 (off the scale)"), std::string::npos);  // mm, data 3 mm
  EXPECT_NE(html.find("threshold 20"), std::string::npos);                  // mm/s
  EXPECT_NE(html.find("97.0 %"), std::string::npos);
  EXPECT_NE(html.find("93.0 % &ndash; 99.0 %"), std::string::npos);
}

TEST(HtmlReportTest, ComparesWithTheBaselineOfTheRun) {
  TempDir tmp;
  std::vector<BatchRow> rows = Rows();
  Baseline baseline = MakeBaseline(rows);
  baseline.scenarios["good"].iterations = 3;  // now 7: a regression
  baseline.scenarios.erase("<bad> & co");
  tmp.Write("summary.json", BatchSummaryJson(rows));
  tmp.Write("baseline.json", BaselineToJson(baseline));
  const std::string html = BatchReportHtml(tmp.path().string());
  EXPECT_NE(html.find("<th>against the baseline</th>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"text regressed\">iterations: 3 &rarr; 7"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"text new\">not in the baseline</td>"), std::string::npos);
  EXPECT_NE(html.find("1 regression."), std::string::npos);
}

TEST(HtmlReportTest, AValidationFolderIsOneRow) {
  TempDir tmp;
  tmp.Write("validation.json", R"({"scenario": "dock", "success_probability": 0.5})");
  tmp.Write("histogram.png", "\x89PNG fake");
  const std::string html = BatchReportHtml(tmp.path().string());
  EXPECT_EQ(Count(html, "<tr class="), 1);
  EXPECT_NE(html.find("data-scenario=\"dock\""), std::string::npos);
  EXPECT_NE(html.find("success probability 50.0 %"), std::string::npos);
  EXPECT_EQ(Count(html, "src=\"data:image/png;base64,"), 1);
}

TEST(HtmlReportTest, WritesReportHtmlAndNamesAFolderWithoutResults) {
  TempDir tmp;
  try {
    BatchReportHtml(tmp.path().string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), tmp.path().string());
    EXPECT_NE(std::string(e.what()).find("no summary.json"), std::string::npos);
  }
  EXPECT_THROW(BatchReportHtml((tmp.path() / "none").string()), InputError);
  tmp.Write("summary.json", BatchSummaryJson(Rows()));
  const std::string path = WriteBatchReport(tmp.path().string());
  EXPECT_EQ(path, (tmp.path() / "report.html").string());
  EXPECT_EQ(ReadAll(path), BatchReportHtml(tmp.path().string()));
}

TEST(CmdReportTest, WritesTheFileOrNamesTheProblemInOneLine) {
  TempDir tmp;
  const std::string bin = std::string(PATHWARP_BINARY_DIR) + "/bin/pathwarp report ";
  const std::string err = (tmp.path() / "err.txt").string();
  const std::string missing = (tmp.path() / "none").string();
  const std::string out = (tmp.path() / "out.txt").string();
  int status = std::system((bin + missing + " > " + out + " 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_EQ(ReadAll(err), missing + ": no such folder\n");
  EXPECT_EQ(ReadAll(out), "");  // nothing claimed written
  tmp.Write("bad/summary.json", R"({"format": "x"})");
  status = std::system((bin + (tmp.path() / "bad").string() + " > " + out + " 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_EQ(ReadAll(out), "");
  EXPECT_NE(ReadAll(err).find("summary.json: format: expected"), std::string::npos) << ReadAll(err);
  tmp.Write("out/summary.json", BatchSummaryJson(Rows()));
  status = std::system((bin + (tmp.path() / "out").string() + " > /dev/null 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0) << ReadAll(err);
  EXPECT_EQ(ReadAll((tmp.path() / "out" / "report.html").string()),
            BatchReportHtml((tmp.path() / "out").string()));
}

TEST(SeriesCsvTest, ReadsRowsAndNamesBadLines) {
  TempDir tmp;
  const std::string good =
      tmp.Write("s.csv", std::string(kSeriesHeader) + "\n0,0.5,1e-3\n0.1,0.25,2\n");
  const std::vector<SeriesPoint> points = ReadSeriesCsv(good);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_DOUBLE_EQ(points[1].time_s, 0.1);
  EXPECT_DOUBLE_EQ(points[1].position_error_m, 0.25);
  EXPECT_DOUBLE_EQ(points[0].slip_mps, 1e-3);
  const std::string bad = tmp.Write("b.csv", std::string(kSeriesHeader) + "\n0,0.5,1\n0,x,1\n");
  try {
    ReadSeriesCsv(bad);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
  }
  EXPECT_THROW(ReadSeriesCsv(tmp.Write("h.csv", "t,e,s\n")), InputError);
}

#ifdef PATHWARP_HAVE_SIM
TEST(SeriesCsvTest, WritesOneRowPerFrame) {
  ReplayRecording rec;
  rec.frames.resize(3);
  for (int i = 0; i < 3; ++i) {
    rec.frames[i].time_s = i / 30.0;
    rec.frames[i].position_error_m = 0.001 * i;
    rec.frames[i].slip_mps = 0.002 * i;
  }
  TempDir tmp;
  const std::vector<SeriesPoint> back = ReadSeriesCsv(tmp.Write("s.csv", SeriesToCsv(rec)));
  ASSERT_EQ(back.size(), 3u);
  EXPECT_NEAR(back[2].time_s, 2 / 30.0, 1e-6);
  EXPECT_DOUBLE_EQ(back[2].position_error_m, 0.002);
  EXPECT_DOUBLE_EQ(back[2].slip_mps, 0.004);
}
#endif

}  // namespace
}  // namespace pathwarp
