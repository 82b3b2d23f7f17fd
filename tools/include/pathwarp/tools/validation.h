// Monte Carlo validation of a plan under model error (`pathwarp validate`,
// INTERFACES.md section 6): samples of the scenario's validation.perturbations
// (scenario.h ValidationSettings) replayed in MuJoCo (replay.h Replayer), and
// their statistics in validation.json. Available with the sim library.
//
// Determinism: sample i draws its perturbation from its own seed
// SampleSeed(seed, i) (random.h), so the results do not depend on the number
// of threads, and a shard (a contiguous block of sample indices) holds
// exactly the samples a whole run has at those indices. validation.json
// holds no timings, so equal inputs give byte-identical files and merging
// shards gives the file of a whole run.
#ifndef PATHWARP_TOOLS_VALIDATION_H_
#define PATHWARP_TOOLS_VALIDATION_H_

#ifdef PATHWARP_HAVE_SIM

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/model_error.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/tools/shard.h"

namespace pathwarp {

inline constexpr const char* kValidationFormat = "pathwarp-validation/1";

// The perturbation of one sample: every distribution of `v` drawn in a fixed
// order from Random(sample_seed); normals clipped to the valid range.
ModelError SampleModelError(const ValidationSettings& v, int num_bodies, uint64_t sample_seed);

struct SampleResult {
  int index = 0;
  uint64_t seed = 0;  // SampleSeed(run seed, index)
  bool feasible = false;
  std::vector<std::string> failed;  // failed check names, in report order
  double max_position_error_m = 0;  // the max_position_error check's value (any axle)
  double final_position_error_m = 0;
  double max_heading_error_deg = 0;
  double max_slip_mps = 0;
  std::optional<double> min_clearance_m;  // unset without obstacles
  double score = 0;  // largest value / threshold of the tracking and slip checks
  ModelError error;
  std::vector<Eigen::Vector2d> trace;  // tractor rear axle (m), for the overlay figure
};

struct ValidationRun {
  std::string plan;  // path as given
  std::string scenario;
  std::string controller;
  uint64_t seed = 0;
  int samples = 0;             // of the whole run
  std::optional<Shard> shard;  // set in a shard's output
  double min_success = 0.95;
  std::vector<std::string> checks;    // check names of a replay, in report order
  std::vector<SampleResult> results;  // by index
};

struct ValidationOptions {
  int samples = 100;
  uint64_t seed = 1;
  int jobs = 1;
  std::optional<Shard> shard;
  double trace_interval_s = 0.2;  // axle trace spacing (simulated s)
};

// Replays the samples of `options` (all, or the shard's) of plan in scenario
// with `jobs` threads. Throws std::invalid_argument for bad options and as
// Replayer does.
ValidationRun RunValidation(const Scenario& scenario, const Plan& plan,
                            const std::string& plan_path, const ValidationOptions& options);

struct ValidationSummary {
  int evaluated = 0;
  int successes = 0;
  double success_probability = 0;
  double interval_lo = 0, interval_hi = 0;  // Wilson score interval, 95 %
  bool passed = false;                      // success_probability >= min_success
};
ValidationSummary Summarize(const ValidationRun& run);

// Wilson score interval of k successes in n trials at z (1.96: 95 %).
void WilsonInterval(int k, int n, double z, double* lo, double* hi);

// validation.json text: format, plan, scenario, controller, seed, samples,
// shard {index (1-based), count} (shard outputs only), evaluated, successes,
// min_success, success_probability, success_interval_95 [lo, hi], passed,
// checks [], failures {check: count}, percentiles {max_position_error_m,
// final_position_error_m, max_heading_error_deg, max_slip_mps:
// {p50, p95, max}; min_clearance_m: {p50, p95, max, p5, min}} (nearest-rank),
// worst [up to 5 samples: failed ones first, then by score], results [every sample].
std::string ValidationToJson(const ValidationRun& run);

// Reads validation.json back (results included; traces are not in it).
// Throws InputError naming the file and key.
ValidationRun ReadValidationJson(const std::string& path);

// Combines shard outputs of one run (same plan, scenario, seed, samples,
// checks; shards of the same count, each once, all present) into the run a
// single machine gives. Throws InputError naming the offending file.
ValidationRun MergeValidationRuns(const std::vector<ValidationRun>& shards,
                                  const std::vector<std::string>& paths);

// validation_traces.csv: one row per trace point: sample index, x, y (m).
// Written atomically beside validation.json; ReadTracesCsv fills the traces
// of run's samples found in the file (a missing file is ignored).
void WriteTracesCsv(const ValidationRun& run, const std::string& path);
void ReadTracesCsv(const std::string& path, ValidationRun* run);

// Writes the figures into dir: validation_histograms.{png,svg} (tracking
// error, slip and clearance over the samples) and validation_traces.{png,svg}
// (every sample's tractor trace on the top view). Atomic writes.
void WriteValidationFigures(const Scenario& scenario, const Plan& plan, const ValidationRun& run,
                            const std::string& dir);

}  // namespace pathwarp

#endif  // PATHWARP_HAVE_SIM

#endif  // PATHWARP_TOOLS_VALIDATION_H_
