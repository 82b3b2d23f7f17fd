#include "figure_canvas.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/planner/math_util.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/tools/figures.h"

namespace pathwarp::figure {
namespace {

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

void CheckSurface(cairo_surface_t* surface, const std::string& what) {
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    RenderFailure(what, cairo_surface_status(surface));
  }
}

// runs `draw` on a new context of `surface`, which is destroyed after
void DrawOn(cairo_surface_t* surface, const DrawFunction& draw, const std::string& what) {
  ContextPtr cr(cairo_create(surface));
  draw(cr.get());
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) RenderFailure(what, cairo_status(cr.get()));
}

// the SVG document: the stream is complete once the surface is finished
std::string RenderSvg(const DrawFunction& draw, const FigureOptions& options,
                      const std::string& what) {
  std::string svg;
  SurfacePtr surface(
      cairo_svg_surface_create_for_stream(AppendToString, &svg, options.width, options.height));
  CheckSurface(surface.get(), what);
  DrawOn(surface.get(), draw, what);
  cairo_surface_finish(surface.get());
  CheckSurface(surface.get(), what);
  return svg;
}

// the PNG file contents
std::string RenderPng(const DrawFunction& draw, const FigureOptions& options,
                      const std::string& what) {
  std::string png;
  SurfacePtr surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, options.width, options.height));
  CheckSurface(surface.get(), what);
  DrawOn(surface.get(), draw, what);
  cairo_surface_flush(surface.get());
  const cairo_status_t status =
      cairo_surface_write_to_png_stream(surface.get(), AppendToString, &png);
  if (status != CAIRO_STATUS_SUCCESS) RenderFailure(what, status);
  return png;
}

// tick label with as many decimals as the step needs; a real minus sign
std::string FormatTick(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(value) < step * 1e-6) value = 0;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, std::abs(value));
  return (value < 0 ? "\u2212" : "") + std::string(buffer);
}

// ticks within [lo, hi]
std::vector<double> Ticks(double lo, double hi, double step) {
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k += 1) {
    ticks.push_back(k * step);
  }
  return ticks;
}

// the tick marks and their labels along the bottom and the left of the plot
void DrawTicks(cairo_t* cr, const Frame& f, double x_step, double y_step, const Layout& layout) {
  const double tick = 5 * layout.u;
  SetStroke(cr, kTickLine, layout.u);
  SetFont(cr, layout.tick_size);
  for (double x : Ticks(f.x0, f.x1, x_step)) {
    SetColor(cr, kTickLine.color);
    cairo_move_to(cr, f.X(x), f.bottom());
    cairo_line_to(cr, f.X(x), f.bottom() + tick);
    cairo_stroke(cr);
    SetColor(cr, kText);
    DrawText(cr, FormatTick(x, x_step), f.X(x), f.bottom() + tick + 2 * layout.u, HAlign::kCenter,
             VAlign::kTop);
  }
  for (double y : Ticks(f.y0, f.y1, y_step)) {
    SetColor(cr, kTickLine.color);
    cairo_move_to(cr, f.left, f.Y(y));
    cairo_line_to(cr, f.left - tick, f.Y(y));
    cairo_stroke(cr);
    SetColor(cr, kText);
    DrawText(cr, FormatTick(y, y_step), f.left - tick - 3 * layout.u, f.Y(y), HAlign::kRight,
             VAlign::kMiddle);
  }
}

// the legend's note in muted text from (x, *y) down, broken at spaces to fit
// the margin; *y ends under it
void DrawNote(cairo_t* cr, const std::string& note, double x, double* y, const Layout& layout) {
  SetColor(cr, kMutedText);
  SetFont(cr, layout.legend_size * 0.85);
  const double max_w = layout.right - 20 * layout.u;
  std::string line;
  size_t start = 0;
  auto flush = [&] {
    DrawText(cr, line, x, *y, HAlign::kLeft, VAlign::kTop);
    *y += layout.legend_size * 1.2;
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

}  // namespace

// ---------------------------------------------------------------------------
// styles

void SetColor(cairo_t* cr, const FigureColor& c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void SetFill(cairo_t* cr, const Fill& fill) { SetColor(cr, fill.color, fill.alpha); }

void SetStroke(cairo_t* cr, const Stroke& stroke, double u) {
  SetColor(cr, stroke.color, stroke.alpha);
  cairo_set_line_width(cr, stroke.width * u);
  const double dashes[] = {stroke.dash.on * u, stroke.dash.off * u};
  cairo_set_dash(cr, stroke.dash.count > 0 ? dashes : nullptr, stroke.dash.count, 0);
}

void StrokeWith(cairo_t* cr, const Stroke& stroke, double u) {
  SetStroke(cr, stroke, u);
  cairo_stroke(cr);
}

void FillAndStroke(cairo_t* cr, const Fill& fill, const Stroke& edge, double u) {
  SetFill(cr, fill);
  cairo_fill_preserve(cr);
  StrokeWith(cr, edge, u);
}

void SetInterleavedDash(cairo_t* cr, const Dash& dash, int count, int index, double u) {
  const double on = dash.on * u, off = dash.off * u;
  const double dashes[] = {on, off + (count - 1) * (on + off)};
  cairo_set_dash(cr, dashes, 2, -index * (on + off));
}

// ---------------------------------------------------------------------------
// rendering

RenderedFigure Render(const DrawFunction& draw, const FigureOptions& options,
                      const std::string& what) {
  RenderedFigure figure;
  figure.svg = RenderSvg(draw, options, what + " (svg)");
  figure.png = RenderPng(draw, options, what + " (png)");
  return figure;
}

// ---------------------------------------------------------------------------
// text

void SetFont(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double TextWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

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

// ---------------------------------------------------------------------------
// frame, layout and axes

double NiceStep(double range, double count) {
  if (!(range > 0) || !std::isfinite(range)) return 1.0;
  const double raw = range / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / power;
  const double nice = f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10;
  return nice * power;
}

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

Layout::Layout(const FigureOptions& o) {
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

Frame Layout::PlotArea(const FigureOptions& o) const {
  Frame f;
  f.left = left;
  f.top = top;
  f.width = o.width - left - right;
  f.height = o.height - top - bottom;
  return f;
}

void FillBackground(cairo_t* cr) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
}

void ClipToPlot(cairo_t* cr, const Frame& f) {
  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top, f.width, f.height);
  cairo_clip(cr);
}

void DrawGrid(cairo_t* cr, const Frame& f, double x_step, double y_step, const Layout& layout) {
  cairo_save(cr);
  SetStroke(cr, kGridLine, layout.u);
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

void DrawAxes(cairo_t* cr, const Frame& f, double x_step, double y_step, const std::string& x_label,
              const std::string& y_label, const Layout& layout) {
  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top, f.width, f.height);
  StrokeWith(cr, kFrameLine, layout.u);
  DrawTicks(cr, f, x_step, y_step, layout);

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

// ---------------------------------------------------------------------------
// paths in data coordinates

void PolylinePath(cairo_t* cr, const Frame& f, const std::vector<Eigen::Vector2d>& points) {
  bool first = true;
  for (const Eigen::Vector2d& q : points) {
    if (!q.allFinite()) continue;
    if (first) {
      cairo_move_to(cr, f.X(q.x()), f.Y(q.y()));
    } else {
      cairo_line_to(cr, f.X(q.x()), f.Y(q.y()));
    }
    first = false;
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

void DrawObstacles(cairo_t* cr, const Frame& f, const std::vector<Polygon>& obstacles, double u) {
  for (const Polygon& obstacle : obstacles) {
    if (obstacle.size() < 3) continue;
    PolygonPath(cr, f, obstacle);
    FillAndStroke(cr, kObstacleFill, kObstacleEdge, u);
  }
}

// ---------------------------------------------------------------------------
// legend

LegendSample LineSample(const Stroke& stroke) {
  return [stroke](cairo_t* cr, const SampleBox& b) {
    cairo_move_to(cr, b.x, b.y + b.h / 2);
    cairo_line_to(cr, b.x + b.w, b.y + b.h / 2);
    StrokeWith(cr, stroke, b.u);
  };
}

void SampleBoxPath(cairo_t* cr, const SampleBox& b) {
  cairo_rectangle(cr, b.x + 0.5 * b.u, b.y, b.w - b.u, b.h);
}

LegendSample BoxSample(const Stroke& stroke) {
  return [stroke](cairo_t* cr, const SampleBox& b) {
    SampleBoxPath(cr, b);
    StrokeWith(cr, stroke, b.u);
  };
}

LegendSample BoxSample(const Fill& fill, const Stroke& edge) {
  return [fill, edge](cairo_t* cr, const SampleBox& b) {
    SampleBoxPath(cr, b);
    FillAndStroke(cr, fill, edge, b.u);
  };
}

void FitLegend(cairo_t* cr, const std::vector<LegendEntry>& entries, const FigureOptions& options,
               Layout* layout) {
  SetFont(cr, layout->legend_size);
  double text = 0;
  for (const LegendEntry& e : entries) text = std::max(text, TextWidth(cr, e.label));
  const double needed = (14 + 26 + 8 + 14) * layout->u + text;
  layout->right = std::clamp(needed, 0.14 * options.width, 0.4 * options.width);
}

void DrawLegend(cairo_t* cr, const Frame& f, const std::vector<LegendEntry>& entries,
                const std::string& note, const Layout& layout) {
  const double x = f.right() + 14 * layout.u;
  const double row = 22 * layout.u;
  const double sample_w = 26 * layout.u, sample_h = 12 * layout.u;
  double y = f.top + 4 * layout.u;
  SetFont(cr, layout.legend_size);
  for (const LegendEntry& e : entries) {
    cairo_save(cr);
    e.sample(cr, {x, y + (row - sample_h) / 2, sample_w, sample_h, layout.u});
    cairo_restore(cr);
    SetColor(cr, kText);
    SetFont(cr, layout.legend_size);
    DrawText(cr, e.label, x + sample_w + 8 * layout.u, y + row / 2, HAlign::kLeft, VAlign::kMiddle);
    y += row;
  }
  if (!note.empty()) {
    // the note may be long: it is broken at spaces to fit the margin
    y += row * 0.5;
    DrawNote(cr, note, x, &y, layout);
  }
}

}  // namespace pathwarp::figure
