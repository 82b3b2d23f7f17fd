// The files one scenario leaves in its output folder when planned and
// replayed by `pathwarp batch` (and read back by `pathwarp report`):
//   plan.json, plan.csv                 the plan (plan_io.h)
//   path.svg/.png, angles.svg/.png      its figures (figures.h)
//   report.json                         the replay's report (report_io.h)
//   series.csv                          tracking error and slip over time
//   replay_final.png                    the replay's last frame, from above
#ifndef PATHWARP_TOOLS_SCENARIO_OUTPUTS_H_
#define PATHWARP_TOOLS_SCENARIO_OUTPUTS_H_

#include <string>
#include <vector>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#ifdef PATHWARP_HAVE_SIM
#include "pathwarp/sim/recording.h"
#include "pathwarp/sim/replay.h"
#endif

namespace pathwarp {

// The header row of series.csv.
inline constexpr const char* kSeriesHeader = "time_s,position_error_m,slip_mps";

// Writes DIR/plan.json, DIR/plan.csv and the four figures, each atomically,
// creating `dir`. Throws std::runtime_error naming the file that could not
// be written, and as WritePlanFigures for a plan it cannot draw.
void WritePlanOutputs(const Scenario& scenario, const Plan& plan, const std::string& dir);

#ifdef PATHWARP_HAVE_SIM
// series.csv text: kSeriesHeader, then one row per recorded frame: recording
// time (s, the first settle included), the tractor rear axle's position error
// (m) and the largest wheel slip until the next frame (m/s).
std::string SeriesToCsv(const ReplayRecording& recording);

// Writes DIR/report.json (naming DIR/plan.json as its plan), DIR/series.csv
// and, when the recording has frames, DIR/replay_final.png (640x480, top
// camera), each atomically. Throws std::runtime_error naming the file that
// could not be written or rendered.
void WriteReplayOutputs(const Scenario& scenario, const ReplayReport& report,
                        const ReplayRecording& recording, const std::string& dir);
#endif

// One row of series.csv.
struct SeriesPoint {
  double time_s = 0;
  double position_error_m = 0;
  double slip_mps = 0;
};

// Reads series.csv. Throws InputError naming `path` (and the line) for a
// missing file, another header or a row that is not three numbers.
std::vector<SeriesPoint> ReadSeriesCsv(const std::string& path);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_SCENARIO_OUTPUTS_H_
