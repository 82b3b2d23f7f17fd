// Planning and replaying many scenario files at once (`pathwarp batch`) on a
// pool of worker threads. The rows it returns (batch_row.h), the summary it
// writes (batch_summary.h) and the comparison with a committed baseline
// (baseline.h) have headers of their own, included here for the callers of
// all three.
#ifndef PATHWARP_TOOLS_BATCH_H_
#define PATHWARP_TOOLS_BATCH_H_

#include <functional>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/tools/baseline.h"
#include "pathwarp/tools/batch_row.h"
#include "pathwarp/tools/batch_summary.h"

namespace pathwarp {

struct BatchOptions {
  // worker threads; 0: std::thread::hardware_concurrency()
  int jobs = 0;
#ifdef PATHWARP_HAVE_SIM
  // options of every replay (compare_open_loop is off by default here: the
  // summary has no open-loop figures)
  ReplayOptions replay = [] {
    ReplayOptions o;
    o.compare_open_loop = false;
    return o;
  }();
#endif
  // when not empty, each scenario's files (scenario_outputs.h: plan, figures,
  // report.json, series.csv, replay still) go to output_dir/<scenario name>/;
  // a file that cannot be written becomes the row's error
  std::string output_dir;
  // when set, changes every scenario of the batch after it is loaded and
  // before it is planned (a scenario it leaves invalid is that row's error),
  // as PlanScenarioFile's `adjust` (plan_chain.h): `pathwarp batch
  // --optimize`. A scenario whose {from: X} is in the batch starts from X's
  // plan as made here (adjusted too); a `from` scenario outside the batch
  // (with --shard: outside the shard) is planned as its file says. Called
  // once per file before any planning, and again on worker threads (several
  // at once, each on its own copy) where PlanScenarioFile reloads a file: it
  // must be thread-safe and change a scenario the same way every time.
  std::function<void(Scenario*)> adjust;
  // called after each scenario finished (`done` of `total`), from one thread
  // at a time (any worker)
  std::function<void(const BatchRow& row, int done, int total)> on_done;

  bool IsValid(std::string* error = nullptr) const;
};

// The scenario files named by `paths`: a file as given, a folder's *.yaml
// files (not recursive), sorted by name within each folder, each file once.
// Throws InputError for a path that does not exist or a folder without any
// *.yaml file.
std::vector<std::string> CollectScenarioFiles(const std::vector<std::string>& paths);

// Plans and replays every file, on options.jobs threads; one row per file in
// the order of `files`. A scenario whose initial guess is {from: X}, with X
// among `files`, starts from the plan made for X in this batch (and is run
// after it; when X failed, its row is an error naming X); otherwise
// PlanScenarioFile plans its chain itself. Problems with
// one scenario become that row's error, never an exception. Throws
// std::invalid_argument for invalid options.
std::vector<BatchRow> RunBatch(const std::vector<std::string>& files,
                               const BatchOptions& options = {});

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_BATCH_H_
