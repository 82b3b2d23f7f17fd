#include "pathwarp/tools/scenario_outputs.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/tools/atomic_file.h"
#include "pathwarp/tools/figures.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_io.h"
#include "pathwarp/tools/text_file.h"
#ifdef PATHWARP_HAVE_SIM
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/replay_video.h"
#include "pathwarp/tools/report_io.h"
#endif

namespace pathwarp {

namespace fs = std::filesystem;

void WritePlanOutputs(const Scenario& scenario, const Plan& plan, const std::string& dir) {
  WritePlanJson(plan, (fs::path(dir) / "plan.json").string());
  WritePlanCsv(plan, (fs::path(dir) / "plan.csv").string());
  WritePlanFigures(scenario, plan, dir);
}

#ifdef PATHWARP_HAVE_SIM
std::string SeriesToCsv(const ReplayRecording& recording) {
  std::string csv = std::string(kSeriesHeader) + "\n";
  char line[96];
  for (const RecordedFrame& f : recording.frames) {
    std::snprintf(line, sizeof(line), "%.6g,%.9g,%.9g\n", f.time_s, f.position_error_m, f.slip_mps);
    csv += line;
  }
  return csv;
}

void WriteReplayOutputs(const Scenario& scenario, const ReplayReport& report,
                        const ReplayRecording& recording, const std::string& dir) {
  const fs::path d(dir);
  WriteReportJson(report, (d / "plan.json").string(), (d / "report.json").string(),
                  scenario.source_path);
  WriteFileAtomically((d / "series.csv").string(), SeriesToCsv(recording));
  if (recording.frames.empty()) return;
  const std::string still = (d / "replay_final.png").string();
  try {
    const MjModelPtr model = LoadModelFromString(BuildMjcf(scenario), {}, nullptr);
    RenderOptions options;
    options.progress = ProgressMode::kNone;
    options.final_still = false;
    RenderStill(model.get(), recording, recording.frames.back().time_s, options, still);
  } catch (const std::exception& e) {
    throw std::runtime_error(still + ": " + e.what());
  }
}
#endif

std::vector<SeriesPoint> ReadSeriesCsv(const std::string& path) {
  std::istringstream in(ReadTextFile(path));
  std::string line;
  if (!std::getline(in, line) || line != kSeriesHeader) {
    throw InputError(path, "", std::string("expected the header row \"") + kSeriesHeader + "\"", 1);
  }
  std::vector<SeriesPoint> points;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    double v[3];
    const char* p = line.c_str();
    for (int k = 0; k < 3; ++k) {
      char* end = nullptr;
      errno = 0;
      v[k] = std::strtod(p, &end);
      const char expected = k < 2 ? ',' : '\0';
      if (end == p || errno == ERANGE || *end != expected) {
        throw InputError(
            path, "", "expected three numbers separated by commas, got \"" + line + "\"", number);
      }
      p = end + (k < 2 ? 1 : 0);
    }
    points.push_back({v[0], v[1], v[2]});
  }
  return points;
}

}  // namespace pathwarp
