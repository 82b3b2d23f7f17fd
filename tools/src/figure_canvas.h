// The cairo canvas the figures of figures.h draw on: one drawing rendered to
// SVG and PNG (the cairo surface and context owned by unique_ptr), the plot
// frame and the layout, text, ticks, grid, axes, title and legend, and the
// named colours and styles (fills, strokes, dashes) every figure draws with,
// each defined once. All sizes in device units (px / pt); style widths and
// dash lengths in units of Layout::u. Private to the tools library.
#ifndef PATHWARP_TOOLS_SRC_FIGURE_CANVAS_H_
#define PATHWARP_TOOLS_SRC_FIGURE_CANVAS_H_

#include <cairo.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "pathwarp/planner/polygon.h"
#include "pathwarp/tools/figures.h"

namespace pathwarp::figure {

// ---------------------------------------------------------------------------
// colours

inline constexpr FigureColor kStartColor{0.17, 0.63, 0.17};
inline constexpr FigureColor kGoalColor{0.84, 0.11, 0.11};
inline constexpr FigureColor kObstacleFillColor{0.78, 0.78, 0.78};
inline constexpr FigureColor kObstacleEdgeColor{0.25, 0.25, 0.25};
inline constexpr FigureColor kText{0.10, 0.10, 0.10};
inline constexpr FigureColor kMutedText{0.40, 0.40, 0.40};
inline constexpr FigureColor kGrid{0.90, 0.90, 0.90};
inline constexpr FigureColor kAxis{0.30, 0.30, 0.30};
inline constexpr FigureColor kHistogramBar{0.25, 0.45, 0.75};
inline constexpr FigureColor kFeasibleSample{0.20, 0.40, 0.80};
inline constexpr FigureColor kInfeasibleSample{0.85, 0.10, 0.10};

// BodyColor(body) cycles through these
inline constexpr FigureColor kBodyColors[] = {
    {0.12, 0.38, 0.76},  // tractor: blue
    {0.93, 0.46, 0.05},  // orange
    {0.55, 0.25, 0.72},  // purple
    {0.05, 0.60, 0.60},  // teal
    {0.55, 0.35, 0.15},  // brown
};
// the steerable trailers' wheel angles, in turn
inline constexpr FigureColor kTrailerSteeringColors[] = {
    {0.85, 0.15, 0.55},  // magenta
    {0.45, 0.55, 0.05},  // olive
    {0.35, 0.35, 0.35},  // grey
};

// ---------------------------------------------------------------------------
// styles

// a dash pattern, lengths in units of Layout::u
struct Dash {
  int count = 0;  // 0: solid, 1: on and off both `on`, 2: `on` then `off`
  double on = 0, off = 0;
};

// a fill: colour and opacity
struct Fill {
  FigureColor color;
  double alpha = 1.0;
};

// a stroke: colour, opacity, width and dash
struct Stroke {
  FigureColor color;
  double alpha = 1.0;
  double width = 1.0;  // in units of Layout::u
  Dash dash{};

  // the same stroke in colour `c` (styles drawn in each body's colour)
  constexpr Stroke In(const FigureColor& c) const {
    Stroke s = *this;
    s.color = c;
    return s;
  }
};

// axes
inline constexpr Stroke kGridLine{kGrid, 1.0, 1.0};
inline constexpr Stroke kFrameLine{kAxis, 1.0, 1.2};
inline constexpr Stroke kTickLine{kAxis, 1.0, 1.0};
inline constexpr Stroke kZeroLine{kAxis, 0.6, 1.0};

// top views: obstacles, start and goal
inline constexpr Fill kObstacleFill{kObstacleFillColor};
inline constexpr Stroke kObstacleEdge{kObstacleEdgeColor, 1.0, 1.5};
inline constexpr Fill kStartFill{kStartColor, 0.25};
inline constexpr Stroke kStartEdge{kStartColor, 0.9, 1.5};
inline constexpr Stroke kGoalEdge{kGoalColor, 1.0, 1.6, {2, 7, 4}};
inline constexpr Stroke kGoalSample{kGoalColor, 1.0, 1.8, {2, 5, 3}};  // legend: shorter dashes
inline constexpr Fill kStartDot{kStartColor};
inline constexpr Fill kGoalDot{kGoalColor};
inline constexpr double kEndpointDotRadius = 5;  // in units of Layout::u

// the path figure, in each body's colour (Stroke::In): outlines (the last one
// wide and lightly filled), axle-midpoint traces, the feasibility-only plan's
// traces and the direction arrows
inline constexpr Stroke kBodySample{{}, 1.0, 1.5};
inline constexpr Stroke kOutline{{}, 1.0, 1.2};
inline constexpr Stroke kLastOutline{{}, 1.0, 3.2};
inline constexpr double kLastOutlineFillAlpha = 0.12;
inline constexpr Stroke kAxleTrace{{}, 0.9, 1.8};
inline constexpr Stroke kFeasibleTrace{{}, 0.4, 1.4, {2, 4, 3}};
inline constexpr double kArrowLength = 11, kArrowHalfWidth = 4.5;  // in units of Layout::u

// the angles figure: curves and their limits, whose dashes interleave
// (SetInterleavedDash) where series share a limit
inline constexpr Stroke kAngleCurve{{}, 1.0, 2.2};
inline constexpr Stroke kAngleLimit{{}, 1.0, 1.6};
inline constexpr Dash kLimitDash{2, 8, 5};
inline constexpr Dash kLimitSampleDash{2, 6, 3};  // legend

// the validation figures: histogram bars and thresholds, driven traces and
// the plan's tractor trace (thin and dashed, so that the samples, often
// within millimetres of it, show on both sides)
inline constexpr Fill kHistogramFill{kHistogramBar, 0.85};
inline constexpr Stroke kThresholdLine{kGoalColor, 1.0, 1.5, {1, 6}};
inline constexpr Stroke kFeasibleSampleTrace{kFeasibleSample, 0.35, 2.5};
inline constexpr Stroke kInfeasibleSampleTrace{kInfeasibleSample, 0.8, 2.5};
inline constexpr Stroke kFeasibleSampleLegend{kFeasibleSample, 1.0, 2};
inline constexpr Stroke kInfeasibleSampleLegend{kInfeasibleSample, 1.0, 2};
inline constexpr Stroke kPlanTrace{kText, 1.0, 0.8, {2, 4, 3}};

void SetColor(cairo_t* cr, const FigureColor& c, double alpha = 1.0);
void SetFill(cairo_t* cr, const Fill& fill);
// colour, width and dash of `stroke` at scale u
void SetStroke(cairo_t* cr, const Stroke& stroke, double u);
// the current path stroked, then cleared
void StrokeWith(cairo_t* cr, const Stroke& stroke, double u);
// the current path filled, then outlined, then cleared
void FillAndStroke(cairo_t* cr, const Fill& fill, const Stroke& edge, double u);
// the dash of line `index` of `count` lines drawn over each other: each
// shows its own dashes in the others' gaps
void SetInterleavedDash(cairo_t* cr, const Dash& dash, int count, int index, double u);

// ---------------------------------------------------------------------------
// rendering

using DrawFunction = std::function<void(cairo_t*)>;

// draws once on an SVG surface and once on an image surface, each of
// options.width x options.height; throws std::runtime_error naming `what`
// when cairo fails
RenderedFigure Render(const DrawFunction& draw, const FigureOptions& options,
                      const std::string& what);

// ---------------------------------------------------------------------------
// text

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

void SetFont(cairo_t* cr, double size, bool bold = false);
// width of `text` in the current font
double TextWidth(cairo_t* cr, const std::string& text);
// draws `text` in the current font, anchored at (x, y); vertical placement
// uses the font's ascent and descent so that labels line up
void DrawText(cairo_t* cr, const std::string& text, double x, double y, HAlign h, VAlign v);

// ---------------------------------------------------------------------------
// frame, layout and axes

// a "nice" tick step (1, 2 or 5 times a power of ten) giving about `count`
// intervals over `range`
double NiceStep(double range, double count);

// the plot rectangle and its data coordinates (y up)
struct Frame {
  double left = 0, top = 0, width = 1, height = 1;  // device
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;            // data
  double X(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double Y(double y) const { return top + (y1 - y) / (y1 - y0) * height; }
  double right() const { return left + width; }
  double bottom() const { return top + height; }
};

// fits `box` (data coordinates) into the plot area with equal scaling, centred
Frame EqualAspectFrame(Frame f, const Eigen::AlignedBox2d& box);

// sizes shared by the figures, scaled with the figure
struct Layout {
  double u = 1;  // scale: 1 at 1000 x 700
  double title_size = 18, subtitle_size = 13, label_size = 13, tick_size = 11.5;
  double legend_size = 12.5;
  double left = 72, right = 200, top = 66, bottom = 52;  // margins around the plot

  explicit Layout(const FigureOptions& o);

  // the plot rectangle, data range still to be set
  Frame PlotArea(const FigureOptions& o) const;
};

void FillBackground(cairo_t* cr);
// everything drawn until the matching cairo_restore is clipped to the plot
void ClipToPlot(cairo_t* cr, const Frame& f);
// grid lines (under the data)
void DrawGrid(cairo_t* cr, const Frame& f, double x_step, double y_step, const Layout& layout);
// frame, ticks, tick labels and axis labels (over the data)
void DrawAxes(cairo_t* cr, const Frame& f, double x_step, double y_step, const std::string& x_label,
              const std::string& y_label, const Layout& layout);
// the title and, under it, the subtitle, centred over the figure
void DrawTitle(cairo_t* cr, const std::string& title, const std::string& subtitle,
               const FigureOptions& options, const Layout& layout);

// ---------------------------------------------------------------------------
// paths in data coordinates

// a polyline through the finite points of `points` as the current path
void PolylinePath(cairo_t* cr, const Frame& f, const std::vector<Eigen::Vector2d>& points);
// the closed polygon `p` as the current path
void PolygonPath(cairo_t* cr, const Frame& f, const Polygon& p);
// the obstacles with at least 3 corners, filled and outlined
void DrawObstacles(cairo_t* cr, const Frame& f, const std::vector<Polygon>& obstacles, double u);

// ---------------------------------------------------------------------------
// legend

// the box a legend sample is drawn in and the layout's scale
struct SampleBox {
  double x, y, w, h;
  double u;
};
using LegendSample = std::function<void(cairo_t*, const SampleBox&)>;

// one legend row: a sample drawn in a box, then the label
struct LegendEntry {
  std::string label;
  LegendSample sample;
};

// samples: a line across the box, the box outlined, the box filled and outlined
LegendSample LineSample(const Stroke& stroke);
LegendSample BoxSample(const Stroke& stroke);
LegendSample BoxSample(const Fill& fill, const Stroke& edge);
// the box as the current path, inset by half a unit left and right
void SampleBoxPath(cairo_t* cr, const SampleBox& b);

// widens layout->right so that the longest legend label fits, within 14% to
// 40% of the figure's width
void FitLegend(cairo_t* cr, const std::vector<LegendEntry>& entries, const FigureOptions& options,
               Layout* layout);
// the legend, in the margin right of the plot, starting at its top, with
// `note` (when not empty) under it
void DrawLegend(cairo_t* cr, const Frame& f, const std::vector<LegendEntry>& entries,
                const std::string& note, const Layout& layout);

}  // namespace pathwarp::figure

#endif  // PATHWARP_TOOLS_SRC_FIGURE_CANVAS_H_
