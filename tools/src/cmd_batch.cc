// pathwarp batch PATH... [-j N] [-o DIR] [--baseline FILE] [--update-baseline] [--shard I/N]
//                [--no-report] [--optimize]
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "pathwarp/tools/atomic_file.h"
#include "pathwarp/tools/batch.h"
#include "pathwarp/tools/batch_shards.h"
#include "pathwarp/tools/html_report.h"
#include "pathwarp/tools/input_error.h"
#ifdef PATHWARP_HAVE_SIM
#include "pathwarp/sim/mujoco_model.h"
#endif

namespace pathwarp::cli {
namespace {

struct BatchCliOptions {
  std::vector<std::string> paths;
  int jobs = 0;
  std::string output_dir = "out/batch";
  std::string baseline;
  bool update_baseline = false;
  std::string shard;      // "I/N": only that block of the scenario files
  bool report = true;     // per-scenario folders and DIR/report.html
  bool optimize = false;  // planner.objective on, as pathwarp plan --optimize
};

// progress on stderr: a bar redrawn in place on a terminal, else one line per scenario
class Progress {
 public:
  Progress() : terminal_(isatty(fileno(stderr)) != 0) {}

  void Update(const BatchRow& row, int done, int total) {
    std::string what = row.scenario + ": ";
    if (!row.error.empty()) {
      what += "error";
    } else {
      what += row.status + (row.replayed ? ", " + row.verdict : "");
    }
    char time[32];
    std::snprintf(time, sizeof(time), " (%.1f s)", row.wall_time_s);
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = total > 0 ? kWidth * done / total : kWidth;
      std::string bar = "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "]";
      std::string line =
          bar + " " + std::to_string(done) + "/" + std::to_string(total) + " " + row.scenario;
      if (line.size() > 78) line.resize(78);
      std::cerr << "\r\033[K" << line << (done == total ? "\n" : "") << std::flush;
    } else {
      std::cerr << "[" << done << "/" << total << "] " << what << time << "\n" << std::flush;
    }
  }

 private:
  bool terminal_;
};

// the --shard I/N option (none without it)
std::optional<Shard> ParseShardOption(const std::string& text) {
  if (text.empty()) return std::nullopt;
  try {
    return ParseShard(text);
  } catch (const std::invalid_argument& e) {
    throw InputError("--shard", "", e.what());
  }
}

// reads the --baseline file before the long run, so a bad file fails at
// once; false when there is none (or --update-baseline starts a new one)
bool ReadBaselineOption(const BatchCliOptions& options, Baseline* baseline) {
  if (options.baseline.empty()) return false;
  std::error_code ec;
  if (options.update_baseline && !std::filesystem::exists(options.baseline, ec)) {
    return false;  // a new baseline with the default tolerances
  }
  *baseline = ReadBaseline(options.baseline);
  return true;
}

// plans and replays the files, showing the progress
std::vector<BatchRow> RunWithProgress(const BatchCliOptions& options,
                                      const std::vector<std::string>& files) {
  BatchOptions batch;
  batch.jobs = options.jobs;
  if (options.report) batch.output_dir = options.output_dir;
  if (options.optimize) batch.adjust = OptimizeAdjustment();
#ifdef PATHWARP_HAVE_SIM
  const ScopedMujocoWarningHandler warnings(MujocoWarningToStderr);  // restored on return
#endif
  Progress progress;
  batch.on_done = [&progress](const BatchRow& row, int done, int total) {
    progress.Update(row, done, total);
  };
  return RunBatch(files, batch);
}

// the summary table, DIR/summary.json and .csv, and the report
void WriteSummaries(const BatchCliOptions& options, const std::vector<BatchRow>& rows,
                    const std::optional<Shard>& shard, int all_files, const Baseline* baseline) {
  std::cout << BatchSummaryTable(rows);
  for (const BatchRow& row : rows) {
    if (!row.error.empty()) std::cout << "error: " << row.scenario << ": " << row.error << "\n";
  }
  const std::filesystem::path dir(options.output_dir);
  WriteFileAtomically((dir / "summary.json").string(),
                      shard ? ShardSummaryJson(rows, *shard, all_files) : BatchSummaryJson(rows));
  WriteFileAtomically((dir / "summary.csv").string(), BatchSummaryCsv(rows));
  std::cout << "wrote " << (dir / "summary.json").string() << " and "
            << (dir / "summary.csv").string() << "\n";
  if (!options.report) return;
  // the report compares with the baseline this run was compared with
  std::error_code ec;
  if (baseline != nullptr) {
    WriteFileAtomically((dir / "baseline.json").string(), BaselineToJson(*baseline));
  } else {
    std::filesystem::remove(dir / "baseline.json", ec);
  }
  const std::string report = WriteBatchReport(dir.string());  // before any output
  std::cout << "wrote " << report << "\n";
}

// with a baseline, the comparison decides: known failures are recorded in
// it (status, verdict), and anything worse than it regresses
int CompareWithBaselineFile(const std::string& path, const Baseline& baseline,
                            const std::vector<BatchRow>& rows, bool all_passed) {
  const BaselineComparison comparison = CompareWithBaseline(baseline, rows);
  for (const std::string& note : comparison.notes) std::cout << note << "\n";
  for (const Regression& r : comparison.regressions) std::cout << r.ToString() << "\n";
  if (comparison.Passed()) {
    std::cout << "baseline " << path << ": no regressions"
              << (all_passed ? "" : " (the failures above are recorded in the baseline)") << "\n";
    return kExitSuccess;
  }
  std::cout << "baseline " << path << ": " << comparison.regressions.size()
            << (comparison.regressions.size() == 1 ? " regression" : " regressions") << "\n";
  return kExitInfeasible;
}

int RunBatchCommand(const BatchCliOptions& options) {
  if (options.update_baseline && options.baseline.empty()) {
    std::cerr << "pathwarp batch: --update-baseline needs --baseline FILE\n";
    return kExitBadInput;
  }
  std::vector<std::string> files = CollectScenarioFiles(options.paths);
  // a shard: its block of the files; the baseline is compared after the merge
  const int all_files = static_cast<int>(files.size());
  const std::optional<Shard> shard = ParseShardOption(options.shard);
  if (shard) {
    if (!options.baseline.empty()) {
      std::cerr << "pathwarp batch: --shard does not take --baseline (compare the merged run)\n";
      return kExitBadInput;
    }
    files = std::vector<std::string>(files.begin() + shard->begin(all_files),
                                     files.begin() + shard->end(all_files));
  }
  Baseline baseline;
  const bool have_baseline = ReadBaselineOption(options, &baseline);

  const std::vector<BatchRow> rows = RunWithProgress(options, files);
  WriteSummaries(options, rows, shard, all_files, have_baseline ? &baseline : nullptr);
  bool all_passed = true;
  for (const BatchRow& row : rows) all_passed = all_passed && row.Passed();
  if (options.update_baseline) {
    const Baseline updated =
        MakeBaseline(rows, have_baseline ? baseline.tolerances : BaselineTolerances{});
    WriteFileAtomically(options.baseline, BaselineToJson(updated));
    std::cout << "wrote baseline " << options.baseline << " (" << rows.size()
              << " scenarios); review its diff\n";
    return kExitSuccess;
  }
  if (!have_baseline) return all_passed ? kExitSuccess : kExitInfeasible;
  return CompareWithBaselineFile(options.baseline, baseline, rows, all_passed);
}

}  // namespace

Command AddBatchCommand(CLI::App& app) {
  auto options = std::make_shared<BatchCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "batch",
      "Plan and replay many scenarios; print a summary, write DIR/summary.json and "
      "DIR/summary.csv and DIR/report.html; compare with a baseline (exit 2 on a failure or "
      "regression)");
  sub->add_option("paths", options->paths, "Scenario files or folders of *.yaml")->required();
  sub->add_option("-j,--jobs", options->jobs, "Worker threads (default: the hardware concurrency)")
      ->check(CLI::PositiveNumber);
  sub->add_option("-o,--output", options->output_dir, "Output folder (default: out/batch/)");
  sub->add_option("--baseline", options->baseline,
                  "Compare the metrics with this baseline file; with a baseline the exit code "
                  "is 2 only for regressions against it");
  sub->add_flag("--update-baseline", options->update_baseline,
                "Rewrite the --baseline file with this run's metrics (keeps its tolerances)");
  sub->add_option("--shard", options->shard,
                  "Run only block I of N of the scenario files (1-based); combine the folders "
                  "with pathwarp merge");
  sub->add_flag("--optimize", options->optimize,
                "Run the optimization stage on every scenario, as pathwarp plan --optimize "
                "(a scenario's planner.objective weights, else the defaults)");
  sub->add_flag("!--no-report", options->report,
                "Skip the per-scenario folders (plan, figures, report.json, series.csv, replay "
                "still) and DIR/report.html");
  return {sub, [options] { return RunBatchCommand(*options); }};
}

}  // namespace pathwarp::cli
