#include "pathwarp/tools/figures.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/tools/atomic_file.h"

namespace pathwarp {
namespace {

constexpr double kDeg = kDegPerRad;

constexpr FigureColor kStartColor{0.17, 0.63, 0.17};
constexpr FigureColor kGoalColor{0.84, 0.11, 0.11};
constexpr FigureColor kObstacleFill{0.78, 0.78, 0.78};
constexpr FigureColor kObstacleEdge{0.25, 0.25, 0.25};
constexpr FigureColor kText{0.10, 0.10, 0.10};
constexpr FigureColor kMutedText{0.40, 0.40, 0.40};
constexpr FigureColor kGrid{0.90, 0.90, 0.90};
constexpr FigureColor kAxis{0.30, 0.30, 0.30};

constexpr FigureColor kBodyColors[] = {
    {0.12, 0.38, 0.76},  // tractor: blue
    {0.93, 0.46, 0.05},  // orange
    {0.55, 0.25, 0.72},  // purple
    {0.05, 0.60, 0.60},  // teal
    {0.55, 0.35, 0.15},  // brown
};
constexpr FigureColor kTrailerSteeringColors[] = {
    {0.85, 0.15, 0.55},  // magenta
    {0.45, 0.55, 0.05},  // olive
    {0.35, 0.35, 0.35},  // grey
};

// cairo objects owned by unique_ptr
struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

[[noreturn]] void RenderFailure(const std::string& what, cairo_status_t status) {
  throw std::runtime_error("cannot render " + what + ": " + cairo_status_to_string(status));
}

using DrawFunction = std::function<void(cairo_t*)>;

// draws once on an SVG surface and once on an image surface
RenderedFigure Render(const DrawFunction& draw, const FigureOptions& options,
                      const std::string& what) {
  RenderedFigure figure;

  // svg: the stream is complete once the surface is finished
  {
    SurfacePtr surface(cairo_svg_surface_create_for_stream(AppendToString, &figure.svg,
                                                           options.width, options.height));
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      RenderFailure(what + " (svg)", cairo_surface_status(surface.get()));
    }
    ContextPtr cr(cairo_create(surface.get()));
    draw(cr.get());
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) {
      RenderFailure(what + " (svg)", cairo_status(cr.get()));
    }
    cr.reset();
    cairo_surface_finish(surface.get());
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      RenderFailure(what + " (svg)", cairo_surface_status(surface.get()));
    }
  }

  // png
  {
    SurfacePtr surface(
        cairo_image_surface_create(CAIRO_FORMAT_ARGB32, options.width, options.height));
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      RenderFailure(what + " (png)", cairo_surface_status(surface.get()));
    }
    ContextPtr cr(cairo_create(surface.get()));
    draw(cr.get());
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) {
      RenderFailure(what + " (png)", cairo_status(cr.get()));
    }
    cr.reset();
    cairo_surface_flush(surface.get());
    const cairo_status_t status =
        cairo_surface_write_to_png_stream(surface.get(), AppendToString, &figure.png);
    if (status != CAIRO_STATUS_SUCCESS) RenderFailure(what + " (png)", status);
  }
  return figure;
}

// ---------------------------------------------------------------------------
// drawing helpers; all sizes in device units (px / pt)

void SetColor(cairo_t* cr, const FigureColor& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

void SetFont(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

// width of `text` in the current font
double TextWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

// draws `text` in the current font, anchored at (x, y); vertical placement
// uses the font's ascent and descent so that labels line up
void DrawText(cairo_t* cr, const std::string& text, double x, double y, HAlign h, VAlign v) {
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double w = TextWidth(cr, text);
  double dx = 0;
  if (h == HAlign::kCenter) dx = -w / 2;
  if (h == HAlign::kRight) dx = -w;
  double dy = 0;
  if (v == VAlign::kTop) dy = fe.ascent;
  if (v == VAlign::kMiddle) dy = (fe.ascent - fe.descent) / 2;
  if (v == VAlign::kBottom) dy = -fe.descent;
  cairo_move_to(cr, x + dx, y + dy);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
}

// a "nice" tick step (1, 2 or 5 times a power of ten) giving about `count`
// intervals over `range`
double NiceStep(double range, double count) {
  if (!(range > 0) || !std::isfinite(range)) return 1.0;
  const double raw = range / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / power;
  const double nice = f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10;
  return nice * power;
}

// tick label with as many decimals as the step needs; a real minus sign
std::string FormatTick(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(value) < step * 1e-6) value = 0;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, std::abs(value));
  return (value < 0 ? "\u2212" : "") + std::string(buffer);
}

// a number for the title: 3 significant digits

// ticks within [lo, hi]
std::vector<double> Ticks(double lo, double hi, double step) {
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k += 1) {
    ticks.push_back(k * step);
  }
  return ticks;
}

// the plot rectangle and its data coordinates (y up)
struct Frame {
  double left = 0, top = 0, width = 1, height = 1;  // device
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;            // data
  double X(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double Y(double y) const { return top + (y1 - y) / (y1 - y0) * height; }
  double right() const { return left + width; }
  double bottom() const { return top + height; }
};

// sizes shared by both figures, scaled with the figure
struct Layout {
  double u = 1;  // scale: 1 at 1000 x 700
  double title_size = 18, subtitle_size = 13, label_size = 13, tick_size = 11.5;
  double legend_size = 12.5;
  double left = 72, right = 200, top = 66, bottom = 52;  // margins around the plot

  explicit Layout(const FigureOptions& o) {
    u = std::min(o.width / 1000.0, o.height / 700.0);
    title_size *= u;
    subtitle_size *= u;
    label_size *= u;
    tick_size *= u;
    legend_size *= u;
    left *= u;
    right *= u;
    top *= u;
    bottom *= u;
  }

  // the plot rectangle, data range still to be set
  Frame PlotArea(const FigureOptions& o) const {
    Frame f;
    f.left = left;
    f.top = top;
    f.width = o.width - left - right;
    f.height = o.height - top - bottom;
    return f;
  }
};

void FillBackground(cairo_t* cr) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
}

// grid lines (under the data)
void DrawGrid(cairo_t* cr, const Frame& f, double x_step, double y_step, const Layout& layout) {
  cairo_save(cr);
  SetColor(cr, kGrid);
  cairo_set_line_width(cr, 1.0 * layout.u);
  for (double x : Ticks(f.x0, f.x1, x_step)) {
    cairo_move_to(cr, f.X(x), f.top);
    cairo_line_to(cr, f.X(x), f.bottom());
  }
  for (double y : Ticks(f.y0, f.y1, y_step)) {
    cairo_move_to(cr, f.left, f.Y(y));
    cairo_line_to(cr, f.right(), f.Y(y));
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

// frame, ticks, tick labels and axis labels (over the data)
void DrawAxes(cairo_t* cr, const Frame& f, double x_step, double y_step, const std::string& x_label,
              const std::string& y_label, const Layout& layout) {
  cairo_save(cr);
  SetColor(cr, kAxis);
  cairo_set_line_width(cr, 1.2 * layout.u);
  cairo_rectangle(cr, f.left, f.top, f.width, f.height);
  cairo_stroke(cr);

  const double tick = 5 * layout.u;
  cairo_set_line_width(cr, 1.0 * layout.u);
  SetFont(cr, layout.tick_size);
  for (double x : Ticks(f.x0, f.x1, x_step)) {
    SetColor(cr, kAxis);
    cairo_move_to(cr, f.X(x), f.bottom());
    cairo_line_to(cr, f.X(x), f.bottom() + tick);
    cairo_stroke(cr);
    SetColor(cr, kText);
    DrawText(cr, FormatTick(x, x_step), f.X(x), f.bottom() + tick + 2 * layout.u, HAlign::kCenter,
             VAlign::kTop);
  }
  for (double y : Ticks(f.y0, f.y1, y_step)) {
    SetColor(cr, kAxis);
    cairo_move_to(cr, f.left, f.Y(y));
    cairo_line_to(cr, f.left - tick, f.Y(y));
    cairo_stroke(cr);
    SetColor(cr, kText);
    DrawText(cr, FormatTick(y, y_step), f.left - tick - 3 * layout.u, f.Y(y), HAlign::kRight,
             VAlign::kMiddle);
  }

  // axis labels
  SetFont(cr, layout.label_size);
  SetColor(cr, kText);
  DrawText(cr, x_label, f.left + f.width / 2, f.bottom() + layout.bottom - 4 * layout.u,
           HAlign::kCenter, VAlign::kBottom);
  cairo_save(cr);
  cairo_translate(cr, 14 * layout.u, f.top + f.height / 2);
  cairo_rotate(cr, -kPi / 2);
  DrawText(cr, y_label, 0, 0, HAlign::kCenter, VAlign::kMiddle);
  cairo_restore(cr);
  cairo_restore(cr);
}

void DrawTitle(cairo_t* cr, const std::string& title, const std::string& subtitle,
               const FigureOptions& options, const Layout& layout) {
  SetColor(cr, kText);
  SetFont(cr, layout.title_size, /*bold=*/true);
  DrawText(cr, title, options.width / 2.0, 10 * layout.u, HAlign::kCenter, VAlign::kTop);
  SetColor(cr, kMutedText);
  SetFont(cr, layout.subtitle_size);
  DrawText(cr, subtitle, options.width / 2.0, 36 * layout.u, HAlign::kCenter, VAlign::kTop);
}

// one legend row: a sample drawn by `sample` in a box, then the label
struct LegendEntry {
  std::string label;
  std::function<void(cairo_t*, double x, double y, double w, double h)> sample;
};

// the legend, in the margin right of the plot, starting at its top
void DrawLegend(cairo_t* cr, const Frame& f, const std::vector<LegendEntry>& entries,
                const std::string& note, const Layout& layout) {
  const double x = f.right() + 14 * layout.u;
  const double row = 22 * layout.u;
  const double sample_w = 26 * layout.u, sample_h = 12 * layout.u;
  double y = f.top + 4 * layout.u;
  SetFont(cr, layout.legend_size);
  for (const LegendEntry& e : entries) {
    cairo_save(cr);
    e.sample(cr, x, y + (row - sample_h) / 2, sample_w, sample_h);
    cairo_restore(cr);
    SetColor(cr, kText);
    SetFont(cr, layout.legend_size);
    DrawText(cr, e.label, x + sample_w + 8 * layout.u, y + row / 2, HAlign::kLeft, VAlign::kMiddle);
    y += row;
  }
  if (!note.empty()) {
    // the note may be long: break it at spaces to fit the margin
    SetColor(cr, kMutedText);
    SetFont(cr, layout.legend_size * 0.85);
    const double max_w = layout.right - 20 * layout.u;
    y += row * 0.5;
    std::string line;
    size_t start = 0;
    auto flush = [&] {
      DrawText(cr, line, x, y, HAlign::kLeft, VAlign::kTop);
      y += layout.legend_size * 1.2;
      line.clear();
    };
    while (start < note.size()) {
      size_t end = note.find(' ', start);
      if (end == std::string::npos) end = note.size();
      const std::string word = note.substr(start, end - start);
      const std::string candidate = line.empty() ? word : line + " " + word;
      if (!line.empty() && TextWidth(cr, candidate) > max_w) {
        flush();
        line = word;
      } else {
        line = candidate;
      }
      start = end + 1;
    }
    if (!line.empty()) flush();
  }
}

// widens layout->right so that the longest legend label fits, within 14% to
// 40% of the figure's width
void FitLegend(cairo_t* cr, const std::vector<LegendEntry>& entries, const FigureOptions& options,
               Layout* layout) {
  SetFont(cr, layout->legend_size);
  double text = 0;
  for (const LegendEntry& e : entries) text = std::max(text, TextWidth(cr, e.label));
  const double needed = (14 + 26 + 8 + 14) * layout->u + text;
  layout->right = std::clamp(needed, 0.14 * options.width, 0.4 * options.width);
}

// "converged, 9 iterations, end-point error 0.004, max violation 0 (inch)"
std::string StatusLine(const Scenario& scenario, const Plan& plan) {
  const SolverSummary& s = plan.summary;
  return std::string(SolverStatusName(s.status)) + ", " + std::to_string(s.iterations) +
         (s.iterations == 1 ? " iteration" : " iterations") + ", end-point error " +
         FormatNumber(s.end_point_error, "%.3g") + ", max violation " +
         FormatNumber(s.max_violation, "%.3g") + " (" + LengthUnitName(scenario.units) + ")";
}

std::string ScenarioName(const Scenario& scenario, const Plan& plan) {
  if (!scenario.name.empty()) return scenario.name;
  if (!plan.scenario.empty()) return plan.scenario;
  return "plan";
}

void CheckInput(const Scenario& scenario, const Plan& plan, const FigureOptions& options) {
  if (std::string problem; !options.IsValid(&problem))
    throw std::invalid_argument("figure options: " + problem);
  const int n = scenario.vehicle.num_states();
  auto shape = [](const Eigen::MatrixXd& m) {
    return std::to_string(m.rows()) + " x " + std::to_string(m.cols());
  };
  if (plan.t.size() < 1) throw std::invalid_argument("figures: the plan has no path points");
  if (plan.states.rows() != plan.t.size() || plan.states.cols() != n) {
    throw std::invalid_argument("figures: plan.states: expected " + std::to_string(plan.t.size()) +
                                " x " + std::to_string(n) + ", got " + shape(plan.states));
  }
  if (scenario.start.size() != n) {
    throw std::invalid_argument("figures: scenario.start: expected " + std::to_string(n) +
                                " states, got " + std::to_string(scenario.start.size()));
  }
  if (scenario.goal.size() != n) {
    throw std::invalid_argument("figures: scenario.goal: expected " + std::to_string(n) +
                                " states, got " + std::to_string(scenario.goal.size()));
  }
}

bool AllFinite(const Polygon& p) {
  for (const Eigen::Vector2d& q : p) {
    if (!q.allFinite()) return false;
  }
  return !p.empty();
}

// a polyline through `trace` (data coordinates) as the current path
void TracePath(cairo_t* cr, const Frame& f, const std::vector<Eigen::Vector2d>& trace) {
  for (size_t i = 0; i < trace.size(); ++i) {
    if (i == 0) {
      cairo_move_to(cr, f.X(trace[i].x()), f.Y(trace[i].y()));
    } else {
      cairo_line_to(cr, f.X(trace[i].x()), f.Y(trace[i].y()));
    }
  }
}

void PolygonPath(cairo_t* cr, const Frame& f, const Polygon& p) {
  for (size_t i = 0; i < p.size(); ++i) {
    if (i == 0) {
      cairo_move_to(cr, f.X(p[i].x()), f.Y(p[i].y()));
    } else {
      cairo_line_to(cr, f.X(p[i].x()), f.Y(p[i].y()));
    }
  }
  cairo_close_path(cr);
}

// ---------------------------------------------------------------------------
// the path figure

// everything the path figure shows, in data coordinates
struct PathFigureData {
  int num_bodies = 1;
  std::vector<int> outline_rows;                     // path points with an outline
  std::vector<std::vector<Polygon>> outlines;        // [row][body], empty polygon: not finite
  std::vector<std::vector<Eigen::Vector2d>> traces;  // [body]: finite axle midpoints
  // [body]: the feasibility-only plan's axle midpoints (plan.feasible_states,
  // when the optimization stage ran), drawn faint and dashed
  std::vector<std::vector<Eigen::Vector2d>> feasible_traces;
  // arrows on the tractor's trace: position and unit direction of motion
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> arrows;
  std::vector<Polygon> start, goal;  // [body]
  Eigen::AlignedBox2d frame;         // data range to show
};

PathFigureData ComputePathData(const Scenario& scenario, const Plan& plan,
                               const FigureOptions& options) {
  const TractorTrailerModel model(scenario.vehicle);
  const std::vector<BodyRectangle> rects = BodyRectangles(scenario.vehicle);
  const int n = model.num_states();
  const int rows = static_cast<int>(plan.states.rows());
  PathFigureData d;
  d.num_bodies = model.num_bodies();

  // outlines at every path point (for the swept area) and the traces
  Eigen::AlignedBox2d swept;
  d.outlines.resize(rows);
  d.traces.resize(d.num_bodies);
  Eigen::VectorXd x(n);
  for (int i = 0; i < rows; ++i) {
    x = plan.states.row(i).transpose();
    const bool finite = x.allFinite();
    d.outlines[i].resize(d.num_bodies);
    for (int b = 0; b < d.num_bodies && finite; ++b) {
      Polygon p = BodyOutline(model, rects[b], x, b);
      if (!AllFinite(p)) continue;
      for (const Eigen::Vector2d& q : p) swept.extend(q);
      d.outlines[i][b] = std::move(p);
      Eigen::Vector2d p_W;
      double heading = 0;
      model.BodyPose(x, b, &p_W, &heading);
      if (p_W.allFinite()) d.traces[b].push_back(p_W);
    }
  }
  if (plan.feasible_states.rows() > 0 && plan.feasible_states.cols() == n) {
    d.feasible_traces.resize(d.num_bodies);
    for (int i = 0; i < plan.feasible_states.rows(); ++i) {
      x = plan.feasible_states.row(i).transpose();
      for (int b = 0; b < d.num_bodies && x.allFinite(); ++b) {
        Eigen::Vector2d p_W;
        double heading = 0;
        model.BodyPose(x, b, &p_W, &heading);
        if (!p_W.allFinite()) continue;
        swept.extend(p_W);
        d.feasible_traces[b].push_back(p_W);
      }
    }
  }
  for (int i = 0; i < rows; i += options.outline_interval) d.outline_rows.push_back(i);
  if (d.outline_rows.back() != rows - 1) d.outline_rows.push_back(rows - 1);

  // direction arrows at every other outline, from central differences of the
  // tractor's axle midpoint; none where it stands still
  const int arrow_interval = std::max(2, options.outline_interval * 2);
  for (int i = arrow_interval / 2; i + 1 < rows; i += arrow_interval) {
    const Eigen::Vector2d a = plan.states.block<1, 2>(i - 1, 0).transpose();
    const Eigen::Vector2d b = plan.states.block<1, 2>(i + 1, 0).transpose();
    const Eigen::Vector2d p = plan.states.block<1, 2>(i, 0).transpose();
    const Eigen::Vector2d direction = b - a;
    if (!direction.allFinite() || !p.allFinite() || direction.norm() < 1e-9) continue;
    d.arrows.emplace_back(p, direction.normalized());
  }

  // start and goal poses
  for (int b = 0; b < d.num_bodies; ++b) {
    d.start.push_back(BodyOutline(model, rects[b], scenario.start, b));
    d.goal.push_back(BodyOutline(model, rects[b], scenario.goal, b));
    for (const Polygon* p : {&d.start.back(), &d.goal.back()}) {
      if (!AllFinite(*p)) continue;
      for (const Eigen::Vector2d& q : *p) swept.extend(q);
    }
  }

  // the vehicle's length: its extent when straight
  Eigen::AlignedBox2d straight;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  for (int b = 0; b < d.num_bodies; ++b) {
    for (const Eigen::Vector2d& q : BodyOutline(model, rects[b], zero, b)) straight.extend(q);
  }
  double length = straight.isEmpty() ? 1.0 : straight.sizes().maxCoeff();
  if (!(length > 0) || !std::isfinite(length)) length = 1.0;
  if (swept.isEmpty()) swept.extend(Eigen::Vector2d::Zero());

  // obstacles count as far as they lie within one vehicle length of the swept area
  Eigen::AlignedBox2d near = swept;
  near.min().array() -= length;
  near.max().array() += length;
  d.frame = swept;
  for (const Polygon& obstacle : scenario.obstacles) {
    const Eigen::AlignedBox2d box = BoundingBox(obstacle).intersection(near);
    if (!box.isEmpty()) d.frame.extend(box);
  }

  // a margin
  const double margin = std::max(0.04 * d.frame.sizes().maxCoeff(), 0.15 * length);
  d.frame.min().array() -= margin;
  d.frame.max().array() += margin;
  return d;
}

// fits `box` into the plot area with equal scaling, centred
Frame EqualAspectFrame(Frame f, const Eigen::AlignedBox2d& box) {
  const Eigen::Vector2d size = box.sizes();
  const Eigen::Vector2d c = box.center();
  const double scale = std::min(f.width / size.x(), f.height / size.y());  // device per unit
  const double half_w = f.width / scale / 2, half_h = f.height / scale / 2;
  f.x0 = c.x() - half_w;
  f.x1 = c.x() + half_w;
  f.y0 = c.y() - half_h;
  f.y1 = c.y() + half_h;
  return f;
}

void DrawPath(cairo_t* cr, const Scenario& scenario, const Plan& plan, const FigureOptions& options,
              const PathFigureData& d) {
  Layout layout(options);
  const double u = layout.u;
  const int rows = static_cast<int>(plan.states.rows());

  // the legend, first: its width sets the plot's
  std::vector<LegendEntry> entries;
  for (int b = 0; b < d.num_bodies; ++b) {
    const FigureColor c = BodyColor(b);
    const std::string name = b > 0               ? "trailer " + std::to_string(b)
                             : d.num_bodies == 1 ? "car"
                                                 : "tractor";
    entries.push_back({name, [c, u](cairo_t* cr, double x, double y, double w, double h) {
                         cairo_rectangle(cr, x + 0.5 * u, y, w - u, h);
                         SetColor(cr, c);
                         cairo_set_line_width(cr, 1.5 * u);
                         cairo_stroke(cr);
                       }});
  }
  entries.push_back(
      {"axle midpoint paths",
       [u, bodies = d.num_bodies](cairo_t* cr, double x, double y, double w, double h) {
         const int count = std::min(bodies, 2);
         for (int b = 0; b < count; ++b) {
           const double yy = count == 1 ? y + h / 2 : y + h * (b == 0 ? 0.3 : 0.7);
           cairo_move_to(cr, x, yy);
           cairo_line_to(cr, x + w, yy);
           SetColor(cr, BodyColor(b), 0.9);
           cairo_set_line_width(cr, 1.8 * u);
           cairo_stroke(cr);
         }
       }});
  if (!d.feasible_traces.empty()) {
    entries.push_back(
        {"before optimization", [u](cairo_t* cr, double x, double y, double w, double h) {
           const double dashes[] = {4 * u, 3 * u};
           cairo_move_to(cr, x, y + h / 2);
           cairo_line_to(cr, x + w, y + h / 2);
           SetColor(cr, BodyColor(0), 0.4);
           cairo_set_line_width(cr, 1.4 * u);
           cairo_set_dash(cr, dashes, 2, 0);
           cairo_stroke(cr);
           cairo_set_dash(cr, nullptr, 0, 0);
         }});
  }
  if (!d.arrows.empty()) {
    entries.push_back(
        {"direction of motion", [u](cairo_t* cr, double x, double y, double w, double h) {
           const double yy = y + h / 2;
           cairo_move_to(cr, x, yy);
           cairo_line_to(cr, x + w - 6 * u, yy);
           SetColor(cr, BodyColor(0), 0.9);
           cairo_set_line_width(cr, 1.8 * u);
           cairo_stroke(cr);
           cairo_move_to(cr, x + w, yy);
           cairo_line_to(cr, x + w - 11 * u, yy - 4.5 * u);
           cairo_line_to(cr, x + w - 11 * u, yy + 4.5 * u);
           cairo_close_path(cr);
           SetColor(cr, BodyColor(0));
           cairo_fill(cr);
         }});
  }
  entries.push_back({"start", [u](cairo_t* cr, double x, double y, double w, double h) {
                       cairo_rectangle(cr, x + 0.5 * u, y, w - u, h);
                       SetColor(cr, kStartColor, 0.25);
                       cairo_fill_preserve(cr);
                       SetColor(cr, kStartColor, 0.9);
                       cairo_set_line_width(cr, 1.5 * u);
                       cairo_stroke(cr);
                     }});
  entries.push_back({"goal", [u](cairo_t* cr, double x, double y, double w, double h) {
                       const double dashes[] = {5 * u, 3 * u};
                       cairo_rectangle(cr, x + 0.5 * u, y, w - u, h);
                       SetColor(cr, kGoalColor);
                       cairo_set_line_width(cr, 1.8 * u);
                       cairo_set_dash(cr, dashes, 2, 0);
                       cairo_stroke(cr);
                     }});
  if (!scenario.obstacles.empty()) {
    entries.push_back({"obstacle", [u](cairo_t* cr, double x, double y, double w, double h) {
                         cairo_rectangle(cr, x + 0.5 * u, y, w - u, h);
                         SetColor(cr, kObstacleFill);
                         cairo_fill_preserve(cr);
                         SetColor(cr, kObstacleEdge);
                         cairo_set_line_width(cr, 1.5 * u);
                         cairo_stroke(cr);
                       }});
  }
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

  // everything in data coordinates is clipped to the plot
  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top, f.width, f.height);
  cairo_clip(cr);

  // obstacles
  for (const Polygon& obstacle : scenario.obstacles) {
    if (obstacle.size() < 3) continue;
    PolygonPath(cr, f, obstacle);
    SetColor(cr, kObstacleFill);
    cairo_fill_preserve(cr);
    SetColor(cr, kObstacleEdge);
    cairo_set_line_width(cr, 1.5 * u);
    cairo_stroke(cr);
  }

  // the start pose, filled lightly
  for (const Polygon& p : d.start) {
    if (!AllFinite(p)) continue;
    PolygonPath(cr, f, p);
    SetColor(cr, kStartColor, 0.25);
    cairo_fill_preserve(cr);
    SetColor(cr, kStartColor, 0.9);
    cairo_set_line_width(cr, 1.5 * u);
    cairo_stroke(cr);
  }

  // the feasibility-only plan's traces, faint and dashed, under the final ones
  const double before_dashes[] = {4 * u, 3 * u};
  for (size_t b = 0; b < d.feasible_traces.size(); ++b) {
    const std::vector<Eigen::Vector2d>& trace = d.feasible_traces[b];
    TracePath(cr, f, trace);
    SetColor(cr, BodyColor(static_cast<int>(b)), 0.4);
    cairo_set_line_width(cr, 1.4 * u);
    cairo_set_dash(cr, before_dashes, 2, 0);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }

  // axle-midpoint traces
  for (int b = 0; b < d.num_bodies; ++b) {
    const std::vector<Eigen::Vector2d>& trace = d.traces[b];
    TracePath(cr, f, trace);
    SetColor(cr, BodyColor(b), 0.9);
    cairo_set_line_width(cr, 1.8 * u);
    cairo_stroke(cr);
  }

  // outlines at intervals, fainter early on so that the direction of motion
  // shows; the last one wide and filled
  for (int i : d.outline_rows) {
    const double progress = rows > 1 ? static_cast<double>(i) / (rows - 1) : 1.0;
    const bool last = i == rows - 1;
    for (int b = 0; b < d.num_bodies; ++b) {
      const Polygon& p = d.outlines[i][b];
      if (!AllFinite(p)) continue;
      PolygonPath(cr, f, p);
      if (last) {
        SetColor(cr, BodyColor(b), 0.12);
        cairo_fill_preserve(cr);
      }
      SetColor(cr, BodyColor(b), 0.3 + 0.7 * progress);
      cairo_set_line_width(cr, (last ? 3.2 : 1.2) * u);
      cairo_stroke(cr);
    }
  }

  // the goal, dashed and narrower than the last outline: when the plan
  // reaches it, the red dashes run along the middle of that outline
  const double dashes[] = {7 * u, 4 * u};
  for (const Polygon& p : d.goal) {
    if (!AllFinite(p)) continue;
    PolygonPath(cr, f, p);
    SetColor(cr, kGoalColor);
    cairo_set_line_width(cr, 1.6 * u);
    cairo_set_dash(cr, dashes, 2, 0);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);

  // direction-of-motion arrowheads on the tractor's trace
  for (const auto& [p, e] : d.arrows) {
    const Eigen::Vector2d tip(f.X(p.x()), f.Y(p.y()));
    const Eigen::Vector2d along(e.x(), -e.y());  // device frame: y down
    const Eigen::Vector2d across(-along.y(), along.x());
    const double length = 11 * u, half_width = 4.5 * u;
    const Eigen::Vector2d front = tip + 0.5 * length * along;
    const Eigen::Vector2d back = tip - 0.5 * length * along;
    cairo_move_to(cr, front.x(), front.y());
    cairo_line_to(cr, back.x() + half_width * across.x(), back.y() + half_width * across.y());
    cairo_line_to(cr, back.x() - half_width * across.x(), back.y() - half_width * across.y());
    cairo_close_path(cr);
    SetColor(cr, BodyColor(0));
    cairo_fill(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_restore(cr);

  const std::string unit = LengthUnitName(scenario.units);
  DrawAxes(cr, f, step, step, "x [" + unit + "]", "y [" + unit + "]", layout);
  DrawTitle(cr, ScenarioName(scenario, plan) + ": path", StatusLine(scenario, plan), options,
            layout);

  DrawLegend(cr, f, entries, note, layout);
}

// ---------------------------------------------------------------------------
// the angles figure

struct AngleSeries {
  std::string label;
  FigureColor color;
  std::vector<double> degrees;  // one per path point (may be non-finite)
  std::optional<double> limit;  // degrees
  int limit_group = 0;          // series sharing a limit line: 0 steering, 1 jackknife, 2 trailer
};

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

void DrawAngles(cairo_t* cr, const Scenario& scenario, const Plan& plan,
                const FigureOptions& options, const std::vector<AngleSeries>& series) {
  Layout layout(options);
  const double u = layout.u;

  // legend: the curves, then each limit once
  std::vector<LegendEntry> entries;
  for (const AngleSeries& s : series) {
    const FigureColor c = s.color;
    entries.push_back({s.label, [c, u](cairo_t* cr, double x, double y, double w, double h) {
                         cairo_move_to(cr, x, y + h / 2);
                         cairo_line_to(cr, x + w, y + h / 2);
                         SetColor(cr, c);
                         cairo_set_line_width(cr, 2.2 * u);
                         cairo_stroke(cr);
                       }});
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
                       [colors, u](cairo_t* cr, double x, double y, double w, double h) {
                         const double on = 6 * u, off = 3 * u;
                         const int count = static_cast<int>(colors.size());
                         for (int i = 0; i < count; ++i) {
                           const double dashes[] = {on, off + (count - 1) * (on + off)};
                           cairo_set_dash(cr, dashes, 2, -i * (on + off));
                           cairo_move_to(cr, x, y + h / 2);
                           cairo_line_to(cr, x + w, y + h / 2);
                           SetColor(cr, colors[i]);
                           cairo_set_line_width(cr, 1.6 * u);
                           cairo_stroke(cr);
                         }
                       }});
  }
  std::string note;
  bool any_limit = false;
  for (const AngleSeries& s : series) any_limit = any_limit || s.limit.has_value();
  if (!any_limit) note = "no angle limits in this scenario";
  FitLegend(cr, entries, options, &layout);
  Frame f = layout.PlotArea(options);
  const int rows = static_cast<int>(plan.states.rows());

  // data range: the curves, the limits and zero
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
  const double x_step = NiceStep(t1 - t0, 10);
  const double y_step = NiceStep(f.y1 - f.y0, 8);

  FillBackground(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  DrawGrid(cr, f, x_step, y_step, layout);

  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top, f.width, f.height);
  cairo_clip(cr);

  // zero line
  SetColor(cr, kAxis, 0.6);
  cairo_set_line_width(cr, 1.0 * u);
  cairo_move_to(cr, f.left, f.Y(0));
  cairo_line_to(cr, f.right(), f.Y(0));
  cairo_stroke(cr);

  // limits: series sharing a limit interleave their dashes on one line
  const double dash_on = 8 * u, gap = 5 * u;
  for (size_t i = 0; i < series.size(); ++i) {
    const AngleSeries& s = series[i];
    if (!s.limit || !std::isfinite(*s.limit)) continue;
    int group_size = 0, position = 0;
    for (size_t j = 0; j < series.size(); ++j) {
      if (series[j].limit_group != s.limit_group) continue;
      if (j < i) ++position;
      ++group_size;
    }
    const double dashes[] = {dash_on, gap + (group_size - 1) * (dash_on + gap)};
    cairo_set_dash(cr, dashes, 2, -position * (dash_on + gap));
    SetColor(cr, s.color);
    cairo_set_line_width(cr, 1.6 * u);
    for (double sign : {-1.0, 1.0}) {
      cairo_move_to(cr, f.left, f.Y(sign * std::abs(*s.limit)));
      cairo_line_to(cr, f.right(), f.Y(sign * std::abs(*s.limit)));
      cairo_stroke(cr);
    }
  }
  cairo_set_dash(cr, nullptr, 0, 0);

  // curves; a non-finite value breaks the line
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
    SetColor(cr, s.color);
    cairo_set_line_width(cr, 2.2 * u);
    cairo_stroke(cr);
  }
  cairo_restore(cr);

  DrawAxes(cr, f, x_step, y_step, "normalized time t", "angle [deg]", layout);
  DrawTitle(cr, ScenarioName(scenario, plan) + ": angles", StatusLine(scenario, plan), options,
            layout);

  DrawLegend(cr, f, entries, note, layout);
}

}  // namespace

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
  constexpr int kCount = sizeof(kBodyColors) / sizeof(kBodyColors[0]);
  return kBodyColors[((body % kCount) + kCount) % kCount];
}

RenderedFigure RenderPathFigure(const Scenario& scenario, const Plan& plan,
                                const FigureOptions& options) {
  CheckInput(scenario, plan, options);
  const PathFigureData data = ComputePathData(scenario, plan, options);
  return Render([&](cairo_t* cr) { DrawPath(cr, scenario, plan, options, data); }, options,
                "path figure");
}

RenderedFigure RenderAnglesFigure(const Scenario& scenario, const Plan& plan,
                                  const FigureOptions& options) {
  CheckInput(scenario, plan, options);
  const std::vector<AngleSeries> series = ComputeAngles(scenario, plan);
  return Render([&](cairo_t* cr) { DrawAngles(cr, scenario, plan, options, series); }, options,
                "angles figure");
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

// ---------------------------------------------------------------------------
// validation figures

RenderedFigure RenderHistogramsFigure(const std::string& title, const std::string& subtitle,
                                      const std::vector<HistogramPanel>& panels,
                                      const FigureOptions& options) {
  if (std::string problem; !options.IsValid(&problem)) {
    throw std::invalid_argument("FigureOptions: " + problem);
  }
  if (panels.empty()) throw std::invalid_argument("RenderHistogramsFigure: no panels");
  constexpr int kBins = 20;
  const FigureColor bar{0.25, 0.45, 0.75};
  return Render(
      [&](cairo_t* cr) {
        Layout layout(options);
        FillBackground(cr);
        DrawTitle(cr, title, subtitle, options, layout);
        const double gap = 30 * layout.u;
        const double panel_w =
            (options.width - layout.left - 20 * layout.u - gap * (panels.size() - 1)) /
            panels.size();
        for (size_t p = 0; p < panels.size(); ++p) {
          const HistogramPanel& panel = panels[p];
          std::vector<double> v;
          for (double x : panel.values) {
            if (std::isfinite(x)) v.push_back(x);
          }
          double lo = 0, hi = 1;
          if (!v.empty()) {
            lo = std::min(0.0, *std::min_element(v.begin(), v.end()));
            hi = *std::max_element(v.begin(), v.end());
          }
          if (panel.threshold) hi = std::max(hi, *panel.threshold * 1.05);
          if (!(hi > lo)) hi = lo + 1;
          std::vector<int> counts(kBins, 0);
          for (double x : v) {
            const int b = std::clamp(static_cast<int>((x - lo) / (hi - lo) * kBins), 0, kBins - 1);
            ++counts[b];
          }
          const int peak = std::max(1, *std::max_element(counts.begin(), counts.end()));
          Frame f;
          f.left = layout.left + p * (panel_w + gap);
          f.top = layout.top;
          f.width = panel_w;
          f.height = options.height - layout.top - layout.bottom;
          f.x0 = lo;
          f.x1 = hi;
          f.y0 = 0;
          f.y1 = peak * 1.1;
          const double x_step = NiceStep(hi - lo, 4), y_step = NiceStep(f.y1, 5);
          DrawGrid(cr, f, x_step, y_step, layout);
          SetColor(cr, bar, 0.85);
          for (int b = 0; b < kBins; ++b) {
            if (counts[b] == 0) continue;
            const double x0 = lo + (hi - lo) * b / kBins, x1 = lo + (hi - lo) * (b + 1) / kBins;
            cairo_rectangle(cr, f.X(x0), f.Y(counts[b]), f.X(x1) - f.X(x0),
                            f.Y(0) - f.Y(counts[b]));
          }
          cairo_fill(cr);
          if (panel.threshold) {
            cairo_save(cr);
            SetColor(cr, kGoalColor);
            const double dash = 6 * layout.u;
            cairo_set_dash(cr, &dash, 1, 0);
            cairo_set_line_width(cr, 1.5 * layout.u);
            cairo_move_to(cr, f.X(*panel.threshold), f.top);
            cairo_line_to(cr, f.X(*panel.threshold), f.bottom());
            cairo_stroke(cr);
            cairo_restore(cr);
          }
          DrawAxes(cr, f, x_step, y_step, panel.x_label, p == 0 ? "samples" : "", layout);
        }
      },
      options, "histograms figure");
}

RenderedFigure RenderTracesFigure(const Scenario& scenario, const Plan& plan,
                                  const std::vector<std::vector<Eigen::Vector2d>>& traces,
                                  const std::vector<bool>& feasible, const std::string& subtitle,
                                  const FigureOptions& options) {
  CheckInput(scenario, plan, options);
  if (feasible.size() != traces.size()) {
    throw std::invalid_argument("RenderTracesFigure: one feasible flag per trace expected");
  }
  PathFigureData d = ComputePathData(scenario, plan, options);
  for (const auto& trace : traces) {
    for (const Eigen::Vector2d& q : trace) {
      if (q.allFinite()) d.frame.extend(q);
    }
  }
  const FigureColor ok{0.20, 0.40, 0.80}, bad{0.85, 0.10, 0.10};
  return Render(
      [&](cairo_t* cr) {
        Layout layout(options);
        FillBackground(cr);
        const std::vector<LegendEntry> entries = {
            {"plan",
             [&](cairo_t* c, double x, double y, double w, double h) {
               SetColor(c, kText);
               cairo_set_line_width(c, 0.8 * layout.u);
               const double dash[] = {4 * layout.u, 3 * layout.u};
               cairo_set_dash(c, dash, 2, 0);
               cairo_move_to(c, x, y + h / 2);
               cairo_line_to(c, x + w, y + h / 2);
               cairo_stroke(c);
               cairo_set_dash(c, nullptr, 0, 0);
             }},
            {"feasible sample",
             [&](cairo_t* c, double x, double y, double w, double h) {
               SetColor(c, ok);
               cairo_set_line_width(c, 2 * layout.u);
               cairo_move_to(c, x, y + h / 2);
               cairo_line_to(c, x + w, y + h / 2);
               cairo_stroke(c);
             }},
            {"infeasible sample", [&](cairo_t* c, double x, double y, double w, double h) {
               SetColor(c, bad);
               cairo_set_line_width(c, 2 * layout.u);
               cairo_move_to(c, x, y + h / 2);
               cairo_line_to(c, x + w, y + h / 2);
               cairo_stroke(c);
             }}};
        FitLegend(cr, entries, options, &layout);
        DrawTitle(cr, ScenarioName(scenario, plan) + ": sampled traces", subtitle, options, layout);
        Frame f = EqualAspectFrame(layout.PlotArea(options), d.frame);
        const double step = NiceStep(std::max(f.x1 - f.x0, f.y1 - f.y0), 8);
        DrawGrid(cr, f, step, step, layout);
        cairo_save(cr);
        cairo_rectangle(cr, f.left, f.top, f.width, f.height);
        cairo_clip(cr);
        for (const Polygon& obstacle : scenario.obstacles) {
          if (obstacle.size() < 3) continue;
          PolygonPath(cr, f, obstacle);
          SetColor(cr, kObstacleFill);
          cairo_fill_preserve(cr);
          SetColor(cr, kObstacleEdge);
          cairo_set_line_width(cr, 1.5 * layout.u);
          cairo_stroke(cr);
        }
        // feasible first, the infeasible ones on top
        for (int pass = 0; pass < 2; ++pass) {
          for (size_t i = 0; i < traces.size(); ++i) {
            if (feasible[i] != (pass == 0) || traces[i].size() < 2) continue;
            SetColor(cr, pass == 0 ? ok : bad, pass == 0 ? 0.35 : 0.8);
            cairo_set_line_width(cr, 2.5 * layout.u);
            bool first = true;
            for (const Eigen::Vector2d& q : traces[i]) {
              if (!q.allFinite()) continue;
              if (first) {
                cairo_move_to(cr, f.X(q.x()), f.Y(q.y()));
              } else {
                cairo_line_to(cr, f.X(q.x()), f.Y(q.y()));
              }
              first = false;
            }
            cairo_stroke(cr);
          }
        }
        // the plan's tractor trace: thin and dashed, so that the samples
        // (often within millimetres of it) show on both sides
        SetColor(cr, kText);
        cairo_set_line_width(cr, 0.8 * layout.u);
        const double dash[] = {4 * layout.u, 3 * layout.u};
        cairo_set_dash(cr, dash, 2, 0);
        bool first = true;
        for (int i = 0; i < plan.states.rows(); ++i) {
          const double x = plan.states(i, 0), y = plan.states(i, 1);
          if (!std::isfinite(x) || !std::isfinite(y)) continue;
          if (first) {
            cairo_move_to(cr, f.X(x), f.Y(y));
          } else {
            cairo_line_to(cr, f.X(x), f.Y(y));
          }
          first = false;
        }
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
        for (const auto& [color, state] :
             {std::pair{kStartColor, &scenario.start}, std::pair{kGoalColor, &scenario.goal}}) {
          SetColor(cr, color);
          cairo_arc(cr, f.X((*state)[0]), f.Y((*state)[1]), 5 * layout.u, 0, 2 * kPi);
          cairo_fill(cr);
        }
        cairo_restore(cr);
        DrawAxes(cr, f, step, step, std::string("x (") + LengthUnitName(scenario.units) + ")",
                 std::string("y (") + LengthUnitName(scenario.units) + ")", layout);
        DrawLegend(cr, f, entries, "", layout);
      },
      options, "traces figure");
}

}  // namespace pathwarp
