// pathwarp validate PLAN.json --samples N [--seed S] [-j J] [-o DIR] [--shard I/N]
//                   [--scenario FILE] [--no-figures]
// pathwarp merge DIR... [-o DIR]
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/tools/atomic_file.h"
#include "pathwarp/tools/batch.h"
#include "pathwarp/tools/batch_shards.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_io.h"
#include "pathwarp/tools/scenario_loader.h"
#ifdef PATHWARP_HAVE_SIM
#include <mujoco/mujoco.h>

#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/tools/validation.h"
#endif

namespace pathwarp::cli {
namespace {

namespace fs = std::filesystem;

struct ValidateCliOptions {
  std::string plan;
  std::optional<int> samples;    // default: the scenario's validation.samples
  std::optional<uint64_t> seed;  // default: validation.seed
  int jobs = 1;
  std::string output_dir;  // default: beside the plan
  std::string shard;       // "I/N"
  std::string scenario;    // default: the plan's scenario_file
  bool figures = true;
};

struct MergeCliOptions {
  std::vector<std::string> dirs;
  std::string output_dir;  // default: the first DIR's parent / merged
};

#ifdef PATHWARP_HAVE_SIM
void PrintSummary(const ValidationRun& run, const std::string& path) {
  const ValidationSummary s = Summarize(run);
  std::cout << run.scenario << ": " << s.successes << "/" << s.evaluated << " samples feasible, "
            << "success " << FormatNumber(s.success_probability, "%.3g") << " (95 % interval "
            << FormatNumber(s.interval_lo, "%.3g") << " .. " << FormatNumber(s.interval_hi, "%.3g")
            << "), required " << FormatNumber(run.min_success, "%.3g")
            << (run.shard  ? ""
                : s.passed ? ": passed"
                           : ": FAILED")
            << "\n";
  std::map<std::string, int> failures;
  for (const SampleResult& r : run.results) {
    for (const std::string& name : r.failed) ++failures[name];
  }
  for (const std::string& name : run.checks) {
    if (failures[name] > 0) std::cout << "  " << name << " failed in " << failures[name] << "\n";
  }
  std::cout << "  wrote " << path << "\n";
}

int RunValidate(const ValidateCliOptions& options) {
  const Plan plan = ReadPlanJson(options.plan);
  Scenario scenario;
  if (!options.scenario.empty()) {
    scenario = LoadScenario(options.scenario);
  } else {
    if (plan.scenario_file.empty()) {
      throw InputError(options.plan, "scenario_file",
                       "missing: the plan does not name its scenario file (give --scenario FILE)");
    }
    std::error_code ec;
    if (!fs::is_regular_file(plan.scenario_file, ec)) {
      throw InputError(
          options.plan, "scenario_file",
          "cannot read the scenario file '" + plan.scenario_file + "' (give --scenario FILE)");
    }
    scenario = LoadScenario(plan.scenario_file);
  }
  ValidationOptions vo;
  vo.samples = options.samples.value_or(scenario.validation.samples);
  vo.seed = options.seed.value_or(scenario.validation.seed);
  vo.jobs = options.jobs;
  if (!options.shard.empty()) {
    try {
      vo.shard = ParseShard(options.shard);
    } catch (const std::invalid_argument& e) {
      throw InputError("--shard", "", e.what());
    }
  }
  const fs::path plan_dir = fs::path(options.plan).parent_path();
  fs::path dir = plan_dir.empty() ? fs::path(".") : plan_dir;
  if (!options.output_dir.empty()) dir = options.output_dir;

  const ScopedMujocoWarningHandler warnings(MujocoWarningToStderr);  // restored on return
  ValidationRun run;
  try {
    run = RunValidation(scenario, plan, options.plan, vo);
  } catch (const std::invalid_argument& e) {
    throw InputError(options.plan, "", e.what());
  }
  const std::string path = (dir / "validation.json").string();
  WriteFileAtomically(path, ValidationToJson(run));
  WriteTracesCsv(run, (dir / "validation_traces.csv").string());
  if (options.figures) WriteValidationFigures(scenario, plan, run, dir.string());
  PrintSummary(run, path);
  if (run.shard) return kExitSuccess;  // the verdict belongs to the merge
  return Summarize(run).passed ? kExitSuccess : kExitInfeasible;
}

// batch shards: DIR/summary.json of pathwarp batch --shard
int RunBatchMerge(const MergeCliOptions& options) {
  std::vector<BatchSummary> shards;
  std::vector<std::string> paths;
  for (const std::string& d : options.dirs) {
    const std::string path = (fs::path(d) / "summary.json").string();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "no such file");
    shards.push_back(ReadBatchSummaryJson(path));
    paths.push_back(path);
  }
  const std::vector<BatchRow> rows = MergeBatchSummaries(shards, paths);
  const fs::path dir = options.output_dir.empty()
                           ? fs::path(options.dirs[0]).parent_path() / "merged"
                           : fs::path(options.output_dir);
  WriteFileAtomically((dir / "summary.json").string(), BatchSummaryJson(rows));
  WriteFileAtomically((dir / "summary.csv").string(), BatchSummaryCsv(rows));
  std::cout << BatchSummaryTable(rows) << "wrote " << (dir / "summary.json").string() << "\n";
  bool passed = true;
  for (const BatchRow& r : rows) passed = passed && r.Passed();
  return passed ? kExitSuccess : kExitInfeasible;
}

int RunMerge(const MergeCliOptions& options) {
  {
    // the first folder decides: validation or batch shards
    std::error_code ec;
    const fs::path first(options.dirs[0]);
    if (!fs::is_regular_file(first / "validation.json", ec) &&
        fs::is_regular_file(first / "summary.json", ec)) {
      return RunBatchMerge(options);
    }
  }
  std::vector<ValidationRun> shards;
  std::vector<std::string> paths;
  for (const std::string& d : options.dirs) {
    const std::string path = (fs::path(d) / "validation.json").string();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path, "", "no such file");
    shards.push_back(ReadValidationJson(path));
    paths.push_back(path);
  }
  ValidationRun run = MergeValidationRuns(shards, paths);
  for (const std::string& d : options.dirs) {
    ReadTracesCsv((fs::path(d) / "validation_traces.csv").string(), &run);
  }
  fs::path dir = options.output_dir.empty() ? fs::path(options.dirs[0]).parent_path() / "merged"
                                            : fs::path(options.output_dir);
  const std::string path = (dir / "validation.json").string();
  WriteFileAtomically(path, ValidationToJson(run));
  // figures need the scenario and the plan the shards name
  try {
    const Plan plan = ReadPlanJson(run.plan);
    const Scenario scenario = LoadScenario(plan.scenario_file);
    WriteValidationFigures(scenario, plan, run, dir.string());
  } catch (const InputError& e) {
    std::cerr << "pathwarp merge: no figures: " << e.what() << "\n";
  }
  PrintSummary(run, path);
  return Summarize(run).passed ? kExitSuccess : kExitInfeasible;
}
#endif

}  // namespace

Command AddValidateCommand(CLI::App& app) {
  auto options = std::make_shared<ValidateCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "validate",
      "Monte Carlo validation of a plan under the scenario's validation.perturbations; write "
      "DIR/validation.json and figures (exit 2 below validation.min_success)");
  sub->add_option("plan", options->plan, "Plan file (plan.json)")->required();
  sub->add_option("--samples", options->samples,
                  "Number of samples (default: the scenario's validation.samples, 100)")
      ->check(CLI::Range(1, 100000000));
  sub->add_option("--seed", options->seed, "Base seed (default: the scenario's validation.seed)")
      ->check(SeedValidator());
  sub->add_option("-j,--jobs", options->jobs, "Threads (default 1); results do not depend on it")
      ->check(CLI::Range(1, 1024));
  sub->add_option("-o,--output", options->output_dir, "Output folder (default: beside the plan)");
  sub->add_option("--shard", options->shard,
                  "Run only shard I of N (1-based, contiguous blocks of samples); combine the "
                  "shards' folders with pathwarp merge");
  sub->add_option("--scenario", options->scenario,
                  "Scenario file (default: the plan's scenario_file)");
  sub->add_flag("!--no-figures", options->figures, "Skip the figures");
#ifdef PATHWARP_HAVE_SIM
  return {sub, [options] { return RunValidate(*options); }};
#else
  return {sub, [] { return WithoutSim("validate"); }};
#endif
}

Command AddMergeCommand(CLI::App& app) {
  auto options = std::make_shared<MergeCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "merge",
      "Combine the folders of pathwarp validate --shard (or batch --shard) runs into the "
      "validation.json (summary.json) a single run gives (exit 2 below validation.min_success, "
      "or when a scenario failed)");
  sub->add_option("dirs", options->dirs, "Shard output folders")->required();
  sub->add_option("-o,--output", options->output_dir,
                  "Output folder (default: 'merged' beside the first folder)");
#ifdef PATHWARP_HAVE_SIM
  return {sub, [options] { return RunMerge(*options); }};
#else
  return {sub, [] { return WithoutSim("merge"); }};
#endif
}

}  // namespace pathwarp::cli
