// The summary `pathwarp batch` writes: summary.json, summary.csv and the
// table on the terminal.
#ifndef PATHWARP_TOOLS_BATCH_SUMMARY_H_
#define PATHWARP_TOOLS_BATCH_SUMMARY_H_

#include <string>
#include <vector>

#include "pathwarp/tools/batch_row.h"

namespace pathwarp {

// The summary as text: summary.json {format: "pathwarp-batch/1", passed,
// scenarios [{file, scenario, error, status, iterations, solve_time_ms,
// end_point_error, max_violation, replayed, tracking_error_m, final_error_m,
// slip_mps, collisions, feasible, verdict, passed}]} (non-finite numbers as
// null), summary.csv (one row per scenario, same fields) and the table
// printed on the terminal (lengths in mm, speeds in mm/s).
std::string BatchSummaryJson(const std::vector<BatchRow>& rows);
std::string BatchSummaryCsv(const std::vector<BatchRow>& rows);
std::string BatchSummaryTable(const std::vector<BatchRow>& rows);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_BATCH_SUMMARY_H_
