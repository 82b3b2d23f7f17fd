// The angles figure (figures.h, RenderAnglesFigure): steering, jackknife and
// trailer-steering angles against normalized time, with their limits.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "figure_canvas.h"
#include "figure_plan.h"
#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/tools/figures.h"

namespace pathwarp {
namespace figure {
namespace {

constexpr double kDeg = kDegPerRad;

struct AngleSeries {
  std::string label;
  FigureColor color;
  std::vector<double> degrees;  // one per path point (may be non-finite)
  std::optional<double> limit;  // degrees
  int limit_group = 0;          // series sharing a limit line: 0 steering, 1 jackknife, 2 trailer
};

// the series: steering, the jackknife angle at each hitch, each steerable
// trailer's wheel angle
std::vector<AngleSeries> ComputeAngles(const Scenario& scenario, const Plan& plan) {
  const TractorTrailerModel model(scenario.vehicle);
  const int rows = static_cast<int>(plan.states.rows());
  const Limits& limits = scenario.limits;
  auto to_degrees = [](std::optional<double> a) -> std::optional<double> {
    if (!a) return std::nullopt;
    return *a * kDeg;
  };
  std::vector<AngleSeries> series;

  AngleSeries steering{"steering \u03c6", BodyColor(0), {}, to_degrees(limits.steering), 0};
  for (int i = 0; i < rows; ++i) {
    steering.degrees.push_back(plan.states(i, TractorTrailerModel::kSteering) * kDeg);
  }
  series.push_back(std::move(steering));

  for (int k = 1; k <= model.num_trailers(); ++k) {
    AngleSeries jackknife{
        "jackknife \u03b8" + std::to_string(k - 1) + " \u2212 \u03b8" + std::to_string(k),
        BodyColor(k),
        {},
        to_degrees(limits.jackknife),
        1};
    for (int i = 0; i < rows; ++i) {
      const double diff =
          plan.states(i, model.heading_index(k - 1)) - plan.states(i, model.heading_index(k));
      jackknife.degrees.push_back(WrapAngle(diff) * kDeg);
    }
    series.push_back(std::move(jackknife));
  }

  int steerable = 0;
  for (int k = 1; k <= model.num_trailers(); ++k) {
    const int index = model.trailer_steering_index(k);
    if (index < 0) continue;
    constexpr int kColors = sizeof(kTrailerSteeringColors) / sizeof(kTrailerSteeringColors[0]);
    AngleSeries wheels{"trailer " + std::to_string(k) + " steering \u03b1" + std::to_string(k),
                       kTrailerSteeringColors[steerable++ % kColors],
                       {},
                       to_degrees(limits.trailer_steering),
                       2};
    for (int i = 0; i < rows; ++i) wheels.degrees.push_back(plan.states(i, index) * kDeg);
    series.push_back(std::move(wheels));
  }
  return series;
}

std::string FormatDegrees(double deg) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.4g", deg);
  return std::string(buffer) + "\u00b0";
}

// a limit's sample: one dashed line in the colours of the curves it bounds
LegendSample LimitSample(const std::vector<FigureColor>& colors) {
  return [colors](cairo_t* cr, const SampleBox& s) {
    const int count = static_cast<int>(colors.size());
    for (int i = 0; i < count; ++i) {
      cairo_move_to(cr, s.x, s.y + s.h / 2);
      cairo_line_to(cr, s.x + s.w, s.y + s.h / 2);
      SetStroke(cr, kAngleLimit.In(colors[i]), s.u);
      SetInterleavedDash(cr, kLimitSampleDash, count, i, s.u);
      cairo_stroke(cr);
    }
  };
}

// the legend: the curves, then each limit once
std::vector<LegendEntry> AngleLegend(const std::vector<AngleSeries>& series) {
  std::vector<LegendEntry> entries;
  for (const AngleSeries& s : series) {
    entries.push_back({s.label, LineSample(kAngleCurve.In(s.color))});
  }
  const char* group_names[] = {"steering", "jackknife", "trailer steering"};
  for (int group = 0; group < 3; ++group) {
    std::vector<FigureColor> colors;
    std::optional<double> limit;
    for (const AngleSeries& s : series) {
      if (s.limit_group != group || !s.limit || !std::isfinite(*s.limit)) continue;
      colors.push_back(s.color);
      limit = std::abs(*s.limit);
    }
    if (!limit) continue;
    entries.push_back({std::string(group_names[group]) + " limit \u00b1" + FormatDegrees(*limit),
                       LimitSample(colors)});
  }
  return entries;
}

// the plot area's data range: the curves, the limits and zero
Frame AngleFrame(Frame f, const Plan& plan, const std::vector<AngleSeries>& series) {
  const int rows = static_cast<int>(plan.states.rows());
  double t0 = 0, t1 = 1;
  for (int i = 0; i < rows; ++i) {
    if (!std::isfinite(plan.t[i])) continue;
    t0 = std::min(t0, plan.t[i]);
    t1 = std::max(t1, plan.t[i]);
  }
  double lo = 0, hi = 0;
  for (const AngleSeries& s : series) {
    for (double v : s.degrees) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (s.limit && std::isfinite(*s.limit)) {
      lo = std::min(lo, -std::abs(*s.limit));
      hi = std::max(hi, std::abs(*s.limit));
    }
  }
  if (hi - lo < 1e-9) {
    lo = -1;
    hi = 1;
  }
  const double pad = 0.06 * (hi - lo);
  f.x0 = t0;
  f.x1 = t1;
  f.y0 = lo - pad;
  f.y1 = hi + pad;
  return f;
}

// the limits at +-limit: series sharing a limit interleave their dashes on
// one line
void DrawLimits(cairo_t* cr, const Frame& f, const std::vector<AngleSeries>& series, double u) {
  for (size_t i = 0; i < series.size(); ++i) {
    const AngleSeries& s = series[i];
    if (!s.limit || !std::isfinite(*s.limit)) continue;
    int group_size = 0, position = 0;
    for (size_t j = 0; j < series.size(); ++j) {
      if (series[j].limit_group != s.limit_group) continue;
      if (j < i) ++position;
      ++group_size;
    }
    SetStroke(cr, kAngleLimit.In(s.color), u);
    SetInterleavedDash(cr, kLimitDash, group_size, position, u);
    for (double sign : {-1.0, 1.0}) {
      cairo_move_to(cr, f.left, f.Y(sign * std::abs(*s.limit)));
      cairo_line_to(cr, f.right(), f.Y(sign * std::abs(*s.limit)));
      cairo_stroke(cr);
    }
  }
  cairo_set_dash(cr, nullptr, 0, 0);
}

// the curves; a non-finite value breaks the line
void DrawCurves(cairo_t* cr, const Frame& f, const Plan& plan,
                const std::vector<AngleSeries>& series, double u) {
  const int rows = static_cast<int>(plan.states.rows());
  for (const AngleSeries& s : series) {
    bool pen_down = false;
    for (int i = 0; i < rows; ++i) {
      const double v = s.degrees[i];
      if (!std::isfinite(v) || !std::isfinite(plan.t[i])) {
        pen_down = false;
        continue;
      }
      if (pen_down) {
        cairo_line_to(cr, f.X(plan.t[i]), f.Y(v));
      } else {
        cairo_move_to(cr, f.X(plan.t[i]), f.Y(v));
        pen_down = true;
      }
    }
    StrokeWith(cr, kAngleCurve.In(s.color), u);
  }
}

void DrawAngles(cairo_t* cr, const Scenario& scenario, const Plan& plan,
                const FigureOptions& options, const std::vector<AngleSeries>& series) {
  Layout layout(options);
  const double u = layout.u;

  // the legend, first: its width sets the plot's
  const std::vector<LegendEntry> entries = AngleLegend(series);
  std::string note;
  bool any_limit = false;
  for (const AngleSeries& s : series) any_limit = any_limit || s.limit.has_value();
  if (!any_limit) note = "no angle limits in this scenario";
  FitLegend(cr, entries, options, &layout);
  const Frame f = AngleFrame(layout.PlotArea(options), plan, series);
  const double x_step = NiceStep(f.x1 - f.x0, 10);
  const double y_step = NiceStep(f.y1 - f.y0, 8);

  FillBackground(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  DrawGrid(cr, f, x_step, y_step, layout);

  // the zero line, the limits and the curves, clipped to the plot
  ClipToPlot(cr, f);
  cairo_move_to(cr, f.left, f.Y(0));
  cairo_line_to(cr, f.right(), f.Y(0));
  StrokeWith(cr, kZeroLine, u);
  DrawLimits(cr, f, series, u);
  DrawCurves(cr, f, plan, series, u);
  cairo_restore(cr);

  DrawAxes(cr, f, x_step, y_step, "normalized time t", "angle [deg]", layout);
  DrawTitle(cr, ScenarioName(scenario, plan) + ": angles", StatusLine(scenario, plan), options,
            layout);
  DrawLegend(cr, f, entries, note, layout);
}

}  // namespace
}  // namespace figure

RenderedFigure RenderAnglesFigure(const Scenario& scenario, const Plan& plan,
                                  const FigureOptions& options) {
  figure::CheckInput(scenario, plan, options);
  const std::vector<figure::AngleSeries> series = figure::ComputeAngles(scenario, plan);
  return figure::Render(
      [&](cairo_t* cr) { figure::DrawAngles(cr, scenario, plan, options, series); }, options,
      "angles figure");
}

}  // namespace pathwarp
