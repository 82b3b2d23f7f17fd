// The traces figure (figures.h, RenderTracesFigure): the top view with many
// driven traces of a validation.
#include <cairo.h>

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "figure_canvas.h"
#include "figure_plan.h"
#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/tools/figures.h"

namespace pathwarp {
namespace figure {
namespace {

using Traces = std::vector<std::vector<Eigen::Vector2d>>;

// the driven traces, feasible first, the infeasible ones on top
void DrawSampleTraces(cairo_t* cr, const Frame& f, const Traces& traces,
                      const std::vector<bool>& feasible, double u) {
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < traces.size(); ++i) {
      if (feasible[i] != (pass == 0) || traces[i].size() < 2) continue;
      PolylinePath(cr, f, traces[i]);
      StrokeWith(cr, pass == 0 ? kFeasibleSampleTrace : kInfeasibleSampleTrace, u);
    }
  }
}

// the plan's tractor trace, thin and dashed
void DrawPlanTrace(cairo_t* cr, const Frame& f, const Plan& plan, double u) {
  std::vector<Eigen::Vector2d> trace;
  for (int i = 0; i < plan.states.rows(); ++i)
    trace.emplace_back(plan.states(i, 0), plan.states(i, 1));
  PolylinePath(cr, f, trace);
  StrokeWith(cr, kPlanTrace, u);
  cairo_set_dash(cr, nullptr, 0, 0);
}

// the start and goal positions as dots
void DrawEndpoints(cairo_t* cr, const Frame& f, const Scenario& scenario, double u) {
  for (const auto& [fill, state] :
       {std::pair{kStartDot, &scenario.start}, std::pair{kGoalDot, &scenario.goal}}) {
    SetFill(cr, fill);
    cairo_arc(cr, f.X((*state)[0]), f.Y((*state)[1]), kEndpointDotRadius * u, 0, 2 * kPi);
    cairo_fill(cr);
  }
}

void DrawTracesFigure(cairo_t* cr, const Scenario& scenario, const Plan& plan,
                      const Eigen::AlignedBox2d& box, const Traces& traces,
                      const std::vector<bool>& feasible, const std::string& subtitle,
                      const FigureOptions& options) {
  Layout layout(options);
  const double u = layout.u;
  FillBackground(cr);

  // the legend and the title, then the frame in the space left
  const std::vector<LegendEntry> entries = {
      {"plan", LineSample(kPlanTrace)},
      {"feasible sample", LineSample(kFeasibleSampleLegend)},
      {"infeasible sample", LineSample(kInfeasibleSampleLegend)}};
  FitLegend(cr, entries, options, &layout);
  DrawTitle(cr, ScenarioName(scenario, plan) + ": sampled traces", subtitle, options, layout);
  const Frame f = EqualAspectFrame(layout.PlotArea(options), box);
  const double step = NiceStep(std::max(f.x1 - f.x0, f.y1 - f.y0), 8);
  DrawGrid(cr, f, step, step, layout);

  // everything in data coordinates, bottom to top
  ClipToPlot(cr, f);
  DrawObstacles(cr, f, scenario.obstacles, u);
  DrawSampleTraces(cr, f, traces, feasible, u);
  DrawPlanTrace(cr, f, plan, u);
  DrawEndpoints(cr, f, scenario, u);
  cairo_restore(cr);

  DrawAxes(cr, f, step, step, std::string("x (") + LengthUnitName(scenario.units) + ")",
           std::string("y (") + LengthUnitName(scenario.units) + ")", layout);
  DrawLegend(cr, f, entries, "", layout);
}

}  // namespace
}  // namespace figure

RenderedFigure RenderTracesFigure(const Scenario& scenario, const Plan& plan,
                                  const std::vector<std::vector<Eigen::Vector2d>>& traces,
                                  const std::vector<bool>& feasible, const std::string& subtitle,
                                  const FigureOptions& options) {
  figure::CheckInput(scenario, plan, options);
  if (feasible.size() != traces.size()) {
    throw std::invalid_argument("RenderTracesFigure: one feasible flag per trace expected");
  }
  // the path figure's frame, widened to hold the traces
  Eigen::AlignedBox2d box = figure::ComputePathData(scenario, plan, options).frame;
  for (const auto& trace : traces) {
    for (const Eigen::Vector2d& q : trace) {
      if (q.allFinite()) box.extend(q);
    }
  }
  return figure::Render(
      [&](cairo_t* cr) {
        figure::DrawTracesFigure(cr, scenario, plan, box, traces, feasible, subtitle, options);
      },
      options, "traces figure");
}

}  // namespace pathwarp
