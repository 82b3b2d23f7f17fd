// The comparison of a batch's metrics with a committed baseline
// (tests/regression/baseline.json): tolerances, baseline.json reading and
// writing, and one comparison per metric.
#ifndef PATHWARP_TOOLS_BASELINE_H_
#define PATHWARP_TOOLS_BASELINE_H_

#include <map>
#include <string>
#include <vector>

#include "pathwarp/tools/batch_row.h"

namespace pathwarp {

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

#endif  // PATHWARP_TOOLS_BASELINE_H_
