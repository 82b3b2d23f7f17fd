// `pathwarp report DIR`: one self-contained report.html for the folder of a
// batch run (summary.json and a folder per scenario, scenario_outputs.h) or
// of a validation run (validation.json). Everything is inline (figures as
// data: URIs, plots as inline SVG) except links to videos, which are
// relative; the page loads nothing from the network and runs no script.
#ifndef PATHWARP_TOOLS_HTML_REPORT_H_
#define PATHWARP_TOOLS_HTML_REPORT_H_

#include <string>
#include <vector>

#include "pathwarp/tools/batch.h"

namespace pathwarp {

// Reads the rows of a summary.json written by BatchSummaryJson (wall_time_s
// is not in the file and reads as 0; null numbers read as NaN). Throws
// InputError naming `path` and the key for a missing or unreadable file,
// invalid JSON, a wrong format tag, missing keys or wrong types.
std::vector<BatchRow> ReadBatchSummary(const std::string& path);

// The report for `dir` as HTML:
// - a summary table, one row per scenario (class "pass", "fail" or "error"):
//   scenario, verdict, planner status, iterations, solve time, tracking
//   error, final error, slip, collisions and, when DIR/baseline.json exists
//   (the baseline the batch was compared with), the change against it,
//   coloured by the comparison (CompareWithBaseline);
// - per scenario, what its folder DIR/<scenario>/ holds: the path and angle
//   figures, the replay still, links to videos (*.mp4), tracking error and
//   slip over time (series.csv) as SVG plots with the report's thresholds,
//   the figures of a validation (validation.json: success probability and
//   every other image in the folder, e.g. Monte Carlo histograms).
// A folder with validation.json and no summary.json is reported as one
// scenario: the folder itself. Throws InputError naming `dir` when it has
// neither summary.json nor validation.json, and as ReadBatchSummary.
std::string BatchReportHtml(const std::string& dir);

// Writes BatchReportHtml(dir) to DIR/report.html atomically; returns its path.
std::string WriteBatchReport(const std::string& dir);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_HTML_REPORT_H_
