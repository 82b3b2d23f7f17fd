// The path figure (figures.h, RenderPathFigure): the top view of the plan.
#include <cairo.h>

#include <Eigen/Core>
#include <algorithm>
#include <string>
#include <vector>

#include "figure_canvas.h"
#include "figure_plan.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/tools/figures.h"

namespace pathwarp {
namespace figure {
namespace {

// the axle-midpoint traces' sample: the tractor's and, with trailers, the
// first trailer's
void AxleTracesSample(cairo_t* cr, const SampleBox& s, int num_bodies) {
  const int count = std::min(num_bodies, 2);
  for (int b = 0; b < count; ++b) {
    const double yy = count == 1 ? s.y + s.h / 2 : s.y + s.h * (b == 0 ? 0.3 : 0.7);
    cairo_move_to(cr, s.x, yy);
    cairo_line_to(cr, s.x + s.w, yy);
    StrokeWith(cr, kAxleTrace.In(BodyColor(b)), s.u);
  }
}

// the direction-of-motion sample: a trace ending in an arrowhead
void ArrowSample(cairo_t* cr, const SampleBox& s) {
  const double u = s.u;
  const double yy = s.y + s.h / 2;
  cairo_move_to(cr, s.x, yy);
  cairo_line_to(cr, s.x + s.w - 6 * u, yy);
  StrokeWith(cr, kAxleTrace.In(BodyColor(0)), u);
  cairo_move_to(cr, s.x + s.w, yy);
  cairo_line_to(cr, s.x + s.w - kArrowLength * u, yy - kArrowHalfWidth * u);
  cairo_line_to(cr, s.x + s.w - kArrowLength * u, yy + kArrowHalfWidth * u);
  cairo_close_path(cr);
  SetColor(cr, BodyColor(0));
  cairo_fill(cr);
}

// the legend: each body, the traces, the arrows, start, goal and obstacles
std::vector<LegendEntry> PathLegend(const Scenario& scenario, const PathFigureData& d) {
  std::vector<LegendEntry> entries;
  for (int b = 0; b < d.num_bodies; ++b) {
    const std::string name = b > 0               ? "trailer " + std::to_string(b)
                             : d.num_bodies == 1 ? "car"
                                                 : "tractor";
    entries.push_back({name, BoxSample(kBodySample.In(BodyColor(b)))});
  }
  entries.push_back(
      {"axle midpoint paths", [bodies = d.num_bodies](cairo_t* cr, const SampleBox& s) {
         AxleTracesSample(cr, s, bodies);
       }});
  if (!d.feasible_traces.empty()) {
    entries.push_back({"before optimization", LineSample(kFeasibleTrace.In(BodyColor(0)))});
  }
  if (!d.arrows.empty()) entries.push_back({"direction of motion", ArrowSample});
  entries.push_back({"start", BoxSample(kStartFill, kStartEdge)});
  entries.push_back({"goal", BoxSample(kGoalSample)});
  if (!scenario.obstacles.empty()) {
    entries.push_back({"obstacle", BoxSample(kObstacleFill, kObstacleEdge)});
  }
  return entries;
}

// the start pose, filled lightly
void DrawStart(cairo_t* cr, const Frame& f, const PathFigureData& d, double u) {
  for (const Polygon& p : d.start) {
    if (!AllFinite(p)) continue;
    PolygonPath(cr, f, p);
    FillAndStroke(cr, kStartFill, kStartEdge, u);
  }
}

// the feasibility-only plan's traces, faint and dashed, then the final ones
void DrawTraces(cairo_t* cr, const Frame& f, const PathFigureData& d, double u) {
  for (size_t b = 0; b < d.feasible_traces.size(); ++b) {
    PolylinePath(cr, f, d.feasible_traces[b]);
    StrokeWith(cr, kFeasibleTrace.In(BodyColor(static_cast<int>(b))), u);
  }
  for (int b = 0; b < d.num_bodies; ++b) {
    PolylinePath(cr, f, d.traces[b]);
    StrokeWith(cr, kAxleTrace.In(BodyColor(b)), u);
  }
}

// outlines at intervals, fainter early on so that the direction of motion
// shows; the last one wide and filled
void DrawOutlines(cairo_t* cr, const Frame& f, const PathFigureData& d, double u) {
  const int rows = static_cast<int>(d.outlines.size());
  for (int i : d.outline_rows) {
    const double progress = rows > 1 ? static_cast<double>(i) / (rows - 1) : 1.0;
    const bool last = i == rows - 1;
    for (int b = 0; b < d.num_bodies; ++b) {
      const Polygon& p = d.outlines[i][b];
      if (!AllFinite(p)) continue;
      PolygonPath(cr, f, p);
      if (last) {
        SetFill(cr, {BodyColor(b), kLastOutlineFillAlpha});
        cairo_fill_preserve(cr);
      }
      Stroke outline = (last ? kLastOutline : kOutline).In(BodyColor(b));
      outline.alpha = 0.3 + 0.7 * progress;
      StrokeWith(cr, outline, u);
    }
  }
}

// the goal, dashed and narrower than the last outline: when the plan
// reaches it, the red dashes run along the middle of that outline
void DrawGoal(cairo_t* cr, const Frame& f, const PathFigureData& d, double u) {
  for (const Polygon& p : d.goal) {
    if (!AllFinite(p)) continue;
    PolygonPath(cr, f, p);
    StrokeWith(cr, kGoalEdge, u);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
}

// direction-of-motion arrowheads on the tractor's trace
void DrawArrows(cairo_t* cr, const Frame& f, const PathFigureData& d, double u) {
  for (const auto& [p, e] : d.arrows) {
    const Eigen::Vector2d tip(f.X(p.x()), f.Y(p.y()));
    const Eigen::Vector2d along(e.x(), -e.y());  // device frame: y down
    const Eigen::Vector2d across(-along.y(), along.x());
    const double length = kArrowLength * u, half_width = kArrowHalfWidth * u;
    const Eigen::Vector2d front = tip + 0.5 * length * along;
    const Eigen::Vector2d back = tip - 0.5 * length * along;
    cairo_move_to(cr, front.x(), front.y());
    cairo_line_to(cr, back.x() + half_width * across.x(), back.y() + half_width * across.y());
    cairo_line_to(cr, back.x() - half_width * across.x(), back.y() - half_width * across.y());
    cairo_close_path(cr);
    SetColor(cr, BodyColor(0));
    cairo_fill(cr);
  }
}

void DrawPath(cairo_t* cr, const Scenario& scenario, const Plan& plan, const FigureOptions& options,
              const PathFigureData& d) {
  Layout layout(options);
  const double u = layout.u;
  const int rows = static_cast<int>(plan.states.rows());

  // the legend, first: its width sets the plot's
  const std::vector<LegendEntry> entries = PathLegend(scenario, d);
  const std::string note = "outlines at " + std::to_string(d.outline_rows.size()) + " of " +
                           std::to_string(rows) +
                           " path points, fainter earlier; the last one wide";
  FitLegend(cr, entries, options, &layout);
  const Frame f = EqualAspectFrame(layout.PlotArea(options), d.frame);
  const double step = NiceStep(std::max(f.x1 - f.x0, f.y1 - f.y0), 9);

  FillBackground(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  DrawGrid(cr, f, step, step, layout);

  // everything in data coordinates, bottom to top
  ClipToPlot(cr, f);
  DrawObstacles(cr, f, scenario.obstacles, u);
  DrawStart(cr, f, d, u);
  DrawTraces(cr, f, d, u);
  DrawOutlines(cr, f, d, u);
  DrawGoal(cr, f, d, u);
  DrawArrows(cr, f, d, u);
  cairo_restore(cr);

  const std::string unit = LengthUnitName(scenario.units);
  DrawAxes(cr, f, step, step, "x [" + unit + "]", "y [" + unit + "]", layout);
  DrawTitle(cr, ScenarioName(scenario, plan) + ": path", StatusLine(scenario, plan), options,
            layout);
  DrawLegend(cr, f, entries, note, layout);
}

}  // namespace
}  // namespace figure

RenderedFigure RenderPathFigure(const Scenario& scenario, const Plan& plan,
                                const FigureOptions& options) {
  figure::CheckInput(scenario, plan, options);
  const figure::PathFigureData data = figure::ComputePathData(scenario, plan, options);
  return figure::Render([&](cairo_t* cr) { figure::DrawPath(cr, scenario, plan, options, data); },
                        options, "path figure");
}

}  // namespace pathwarp
