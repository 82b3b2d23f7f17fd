// figures.h: the options, the body colours and the plan's figure files. The
// figures are drawn in figure_path.cc, figure_angles.cc, figure_histograms.cc
// and figure_traces.cc on the canvas of figure_canvas.h.
#include "pathwarp/tools/figures.h"

#include <filesystem>
#include <string>

#include "figure_canvas.h"
#include "pathwarp/planner/is_valid.h"
#include "pathwarp/tools/atomic_file.h"

namespace pathwarp {

bool FigureOptions::IsValid(std::string* error) const {
  if (width < 200 || width > 10000) {
    return Invalid(error, "width: expected 200 to 10000 px, got " + std::to_string(width));
  }
  if (height < 200 || height > 10000) {
    return Invalid(error, "height: expected 200 to 10000 px, got " + std::to_string(height));
  }
  if (outline_interval < 1) {
    return Invalid(
        error, "outline_interval: expected at least 1, got " + std::to_string(outline_interval));
  }
  return true;
}

FigureColor BodyColor(int body) {
  constexpr int kCount = sizeof(figure::kBodyColors) / sizeof(figure::kBodyColors[0]);
  return figure::kBodyColors[((body % kCount) + kCount) % kCount];
}

void WritePlanFigures(const Scenario& scenario, const Plan& plan, const std::string& dir,
                      const FigureOptions& options) {
  const RenderedFigure path = RenderPathFigure(scenario, plan, options);
  const RenderedFigure angles = RenderAnglesFigure(scenario, plan, options);
  const std::filesystem::path base(dir);
  WriteFileAtomically((base / "path.svg").string(), path.svg);
  WriteFileAtomically((base / "path.png").string(), path.png);
  WriteFileAtomically((base / "angles.svg").string(), angles.svg);
  WriteFileAtomically((base / "angles.png").string(), angles.png);
}

}  // namespace pathwarp
