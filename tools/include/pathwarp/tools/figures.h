// Figures of a plan, drawn with cairo (INTERFACES.md section 2, `pathwarp
// plan --figures`): a top view of the path with the vehicle outlines along it,
// and the steering, jackknife and trailer-steering angles against normalized
// time with their limits, in the spirit of Divelbiss & Wen 1997, Figs. 4-9.
#ifndef PATHWARP_TOOLS_FIGURES_H_
#define PATHWARP_TOOLS_FIGURES_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"

namespace pathwarp {

struct FigureOptions {
  int width = 1000;  // px (PNG) and pt (SVG), both figures
  int height = 700;
  // the vehicle is outlined at every outline_interval-th path point, and
  // always at the first and the last one
  int outline_interval = 5;

  // true when every field is in range; otherwise false, with "key: expected
  // X, got Y" in *error when not null (pathwarp/planner/is_valid.h).
  // (sizes from 200 to 10000, outline_interval >= 1).
  bool IsValid(std::string* error = nullptr) const;
};

// An sRGB colour, components in [0, 1].
struct FigureColor {
  double r = 0, g = 0, b = 0;
};

// Colour of body `body` (0: tractor, k: trailer k) in the path figure: its
// outlines and the trace of its axle midpoint. Distinct from the start
// (green) and goal (red) colours; repeats after a few trailers.
FigureColor BodyColor(int body);

// One figure in both formats.
struct RenderedFigure {
  std::string svg;  // a complete SVG document
  std::string png;  // PNG file contents, options.width x options.height
};

// The top view: obstacles (grey), the vehicle's body rectangles outlined along
// the path, the trace of each body's axle midpoint, the start pose (filled
// green) and scenario.goal (dashed red), with equal axis scaling in the
// scenario's length units, a title with the plan's status and a legend. The
// frame holds the swept area of the vehicle, the goal, and the obstacles
// within about one vehicle length of it.
//
// plan.states is N x n in planner order with n = scenario.vehicle.num_states()
// and N = plan.t.size() >= 1; scenario.start and scenario.goal have n entries.
// Rows with non-finite entries are left out. Throws std::invalid_argument for
// other shapes or invalid options, std::runtime_error when cairo fails.
RenderedFigure RenderPathFigure(const Scenario& scenario, const Plan& plan,
                                const FigureOptions& options = {});

// The angles against normalized time plan.t (0..1), in degrees: steering
// (state 2), the jackknife angle at every hitch (heading of body k-1 minus
// heading of body k, wrapped to (-180, 180]) and every steerable trailer's
// wheel angle, with scenario.limits drawn as dashed lines at +-limit in the
// colour of the curves they bound. Same preconditions and errors as
// RenderPathFigure.
RenderedFigure RenderAnglesFigure(const Scenario& scenario, const Plan& plan,
                                  const FigureOptions& options = {});

// Renders both figures and writes DIR/path.svg, DIR/path.png, DIR/angles.svg
// and DIR/angles.png, each atomically (WriteFileAtomically), creating `dir`
// when missing. Everything is rendered before the first file is written, so a
// rendering error writes nothing. Throws std::runtime_error naming the file
// that could not be written (earlier files of the four stay written), and as
// the Render functions for bad input.
void WritePlanFigures(const Scenario& scenario, const Plan& plan, const std::string& dir,
                      const FigureOptions& options = {});

// One panel of RenderHistogramsFigure: the values' histogram (non-finite
// values left out) with an optional threshold drawn as a dashed red line.
struct HistogramPanel {
  std::string x_label;
  std::vector<double> values;
  std::optional<double> threshold;
};

// Histograms side by side (validation statistics), 20 bins each over the
// values' range (and the threshold's). Throws std::invalid_argument for
// invalid options or no panels, std::runtime_error when cairo fails.
RenderedFigure RenderHistogramsFigure(const std::string& title, const std::string& subtitle,
                                      const std::vector<HistogramPanel>& panels,
                                      const FigureOptions& options = {});

// The top view with many driven traces (scenario units): obstacles, the
// plan's tractor trace, each trace thin and translucent (blue, red where
// `feasible` is false), start and goal positions. Same preconditions as
// RenderPathFigure; feasible.size() == traces.size().
RenderedFigure RenderTracesFigure(const Scenario& scenario, const Plan& plan,
                                  const std::vector<std::vector<Eigen::Vector2d>>& traces,
                                  const std::vector<bool>& feasible, const std::string& subtitle,
                                  const FigureOptions& options = {});

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_FIGURES_H_
