// Planning and replaying many scenario files at once (`pathwarp batch`), the
// summary it writes (summary.json, summary.csv) and the comparison of its
// metrics with a committed baseline (tests/regression/baseline.json).
// Replay needs the sim library (PATHWARP_HAVE_SIM); without it the rows hold
// only the planner's figures.
#ifndef PATHWARP_TOOLS_BATCH_H_
#define PATHWARP_TOOLS_BATCH_H_

#include <functional>
#include <map>
#include <string>
#include <vector>

#ifdef PATHWARP_HAVE_SIM
#include "pathwarp/sim/replay.h"
#endif

namespace pathwarp {

// One row of the summary: what happened to one scenario file.
struct BatchRow {
  std::string file;      // the scenario file as found
  std::string scenario;  // its name; the file's stem when it could not be read
  // "" when the scenario was planned (and replayed); otherwise one line: the
  // problem that stopped it (a bad file, a cycle of initial guesses, a plan
  // the replay rejects)
  std::string error;

  // planner (scenario units and radians)
  bool planned = false;
  std::string status;  // SolverStatusName, or "error"
  int iterations = 0;
  double solve_time_ms = 0;
  double end_point_error = 0;
  double max_violation = 0;

  // replay (SI)
  bool replayed = false;
  double tracking_error_m = 0;  // max rear-axle position error against the plan
  double final_error_m = 0;     // rear-axle position error at the end
  double slip_mps = 0;          // max of lateral and longitudinal slip, any wheel
  int collisions = 0;           // contact episodes with obstacles
  bool feasible = false;
  std::string verdict;     // ReplayReport::Verdict(), or "" when not replayed
  double wall_time_s = 0;  // this row's planning + replay, wall clock

  // converged, replayed and feasible
  bool Passed() const;
};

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
// after it); otherwise PlanScenarioFile plans its chain itself. Problems with
// one scenario become that row's error, never an exception. Throws
// std::invalid_argument for invalid options.
std::vector<BatchRow> RunBatch(const std::vector<std::string>& files,
                               const BatchOptions& options = {});

// The summary as text: summary.json {format: "pathwarp-batch/1", passed,
// scenarios [{file, scenario, error, status, iterations, solve_time_ms,
// end_point_error, max_violation, replayed, tracking_error_m, final_error_m,
// slip_mps, collisions, feasible, verdict, passed}]} (non-finite numbers as
// null), summary.csv (one row per scenario, same fields) and the table
// printed on the terminal (lengths in mm, speeds in mm/s).
std::string BatchSummaryJson(const std::vector<BatchRow>& rows);
std::string BatchSummaryCsv(const std::vector<BatchRow>& rows);
std::string BatchSummaryTable(const std::vector<BatchRow>& rows);

// ---------------------------------------------------------------------------
// Baseline comparison.

// How much worse than the baseline a metric may get before it counts as a
// regression: a value v against baseline b regresses when
// v > b + max(absolute, relative * |b|). Improvements never regress.
struct Tolerance {
  double absolute = 0;
  double relative = 0;
};

// The defaults sit just above what a sound change moves: the feasible
// replays' tracking and final errors are 0.2-1 mm, and weakening the gains
// 3x, a 1 deg steering bias or a heading error left unwrapped each move one
// of them by more than 15 % (docs/testing.md has the measurements).
struct BaselineTolerances {
  Tolerance iterations{2, 0.2};
  Tolerance tracking_error_m{5e-5, 0.15};
  Tolerance final_error_m{5e-5, 0.15};
  Tolerance slip_mps{1e-4, 0.15};
  // status, verdict and the collision count are compared exactly: a
  // converged scenario that no longer converges (or any that now fails with
  // an error), a verdict that differs in any failed check (better or worse:
  // --update-baseline records an improvement) and a different number of
  // collisions regress. A replay that diverged (failed simulation_stable) is
  // recorded by its status, iterations and verdict only: its tracking, slip
  // and collision figures are those of a vehicle off its path.
};

// The metrics of one scenario as committed.
struct BaselineEntry {
  std::string status;
  std::string verdict;
  int iterations = 0;
  double tracking_error_m = 0;
  double final_error_m = 0;
  double slip_mps = 0;
  // the figures of a diverged replay are not recorded: NaN (null in the
  // file) and collisions -1
  int collisions = 0;
};

struct Baseline {
  BaselineTolerances tolerances;
  std::map<std::string, BaselineEntry> scenarios;  // by scenario name
};

// A metric of one scenario that got worse than the baseline allows.
struct Regression {
  std::string scenario;
  std::string metric;
  std::string baseline;  // the value as committed, formatted
  std::string current;   // the new value, formatted
  std::string allowed;   // what was allowed, e.g. "<= 0.0012"; may be empty

  // "regression: SCENARIO: METRIC: baseline B, now C (allowed A)"
  std::string ToString() const;
};

// The result of CompareWithBaseline.
struct BaselineComparison {
  std::vector<Regression> regressions;
  // one line each for improvements beyond the tolerance, scenarios not in
  // the baseline and baseline scenarios not in the batch (none of them
  // fails the comparison)
  std::vector<std::string> notes;

  bool Passed() const { return regressions.empty(); }
};

BaselineComparison CompareWithBaseline(const Baseline& baseline, const std::vector<BatchRow>& rows);

// The baseline that `rows` would make, with `tolerances`.
Baseline MakeBaseline(const std::vector<BatchRow>& rows, const BaselineTolerances& tolerances = {});

// baseline.json text: {format: "pathwarp-baseline/1", tolerances {iterations
// {absolute, relative}, tracking_error_m {...}, final_error_m {...}, slip_mps
// {...}}, scenarios {NAME: {status, verdict, iterations, tracking_error_m,
// final_error_m, slip_mps, collisions}}}, scenarios sorted by name; the
// figures of a diverged replay are null.
std::string BaselineToJson(const Baseline& baseline);

// Reads baseline.json; a missing "tolerances" (or one of its keys) takes the
// defaults. Throws InputError naming `path` and the key for a missing or
// unreadable file, invalid JSON, a wrong format tag, missing keys or wrong
// types.
Baseline ReadBaseline(const std::string& path);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_BATCH_H_
