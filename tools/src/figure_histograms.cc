// The histograms figure (figures.h, RenderHistogramsFigure): validation
// statistics side by side.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "figure_canvas.h"
#include "pathwarp/tools/figures.h"

namespace pathwarp {
namespace figure {
namespace {

constexpr int kBins = 20;

// a panel's bins over [lo, hi]
struct Histogram {
  double lo = 0, hi = 1;
  std::vector<int> counts;
  int peak = 1;  // the largest count, at least 1
};

// the finite values' histogram over their range (and the threshold's)
Histogram ComputeHistogram(const HistogramPanel& panel) {
  std::vector<double> v;
  for (double x : panel.values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  Histogram h;
  if (!v.empty()) {
    h.lo = std::min(0.0, *std::min_element(v.begin(), v.end()));
    h.hi = *std::max_element(v.begin(), v.end());
  }
  if (panel.threshold) h.hi = std::max(h.hi, *panel.threshold * 1.05);
  if (!(h.hi > h.lo)) h.hi = h.lo + 1;
  h.counts.assign(kBins, 0);
  for (double x : v) {
    const int b = std::clamp(static_cast<int>((x - h.lo) / (h.hi - h.lo) * kBins), 0, kBins - 1);
    ++h.counts[b];
  }
  h.peak = std::max(1, *std::max_element(h.counts.begin(), h.counts.end()));
  return h;
}

// the bars, then the threshold as a dashed line
void DrawBars(cairo_t* cr, const Frame& f, const HistogramPanel& panel, const Histogram& h,
              double u) {
  const double lo = h.lo, hi = h.hi;
  SetFill(cr, kHistogramFill);
  for (int b = 0; b < kBins; ++b) {
    if (h.counts[b] == 0) continue;
    const double x0 = lo + (hi - lo) * b / kBins, x1 = lo + (hi - lo) * (b + 1) / kBins;
    cairo_rectangle(cr, f.X(x0), f.Y(h.counts[b]), f.X(x1) - f.X(x0), f.Y(0) - f.Y(h.counts[b]));
  }
  cairo_fill(cr);
  if (panel.threshold) {
    cairo_save(cr);
    cairo_move_to(cr, f.X(*panel.threshold), f.top);
    cairo_line_to(cr, f.X(*panel.threshold), f.bottom());
    StrokeWith(cr, kThresholdLine, u);
    cairo_restore(cr);
  }
}

void DrawHistograms(cairo_t* cr, const std::string& title, const std::string& subtitle,
                    const std::vector<HistogramPanel>& panels, const FigureOptions& options) {
  Layout layout(options);
  FillBackground(cr);
  DrawTitle(cr, title, subtitle, options, layout);

  // the panels side by side, each with its grid, bars and axes
  const double gap = 30 * layout.u;
  const double panel_w =
      (options.width - layout.left - 20 * layout.u - gap * (panels.size() - 1)) / panels.size();
  for (size_t p = 0; p < panels.size(); ++p) {
    const Histogram h = ComputeHistogram(panels[p]);
    Frame f;
    f.left = layout.left + p * (panel_w + gap);
    f.top = layout.top;
    f.width = panel_w;
    f.height = options.height - layout.top - layout.bottom;
    f.x0 = h.lo;
    f.x1 = h.hi;
    f.y0 = 0;
    f.y1 = h.peak * 1.1;
    const double x_step = NiceStep(h.hi - h.lo, 4), y_step = NiceStep(f.y1, 5);
    DrawGrid(cr, f, x_step, y_step, layout);
    DrawBars(cr, f, panels[p], h, layout.u);
    DrawAxes(cr, f, x_step, y_step, panels[p].x_label, p == 0 ? "samples" : "", layout);
  }
}

}  // namespace
}  // namespace figure

RenderedFigure RenderHistogramsFigure(const std::string& title, const std::string& subtitle,
                                      const std::vector<HistogramPanel>& panels,
                                      const FigureOptions& options) {
  if (std::string problem; !options.IsValid(&problem)) {
    throw std::invalid_argument("FigureOptions: " + problem);
  }
  if (panels.empty()) throw std::invalid_argument("RenderHistogramsFigure: no panels");
  return figure::Render(
      [&](cairo_t* cr) { figure::DrawHistograms(cr, title, subtitle, panels, options); }, options,
      "histograms figure");
}

}  // namespace pathwarp
