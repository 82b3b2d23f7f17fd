#include "pathwarp/tools/html_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pathwarp/planner/format_number.h"
#include "pathwarp/tools/atomic_file.h"
#include "pathwarp/tools/batch_shards.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/scenario_outputs.h"
#include "pathwarp/tools/text_file.h"

namespace pathwarp {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------
// text helpers

std::string Escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// as FormatNumber, with a dash for a missing (NaN) value
std::string Format(double value, const char* format = "%.3g") {
  if (!std::isfinite(value)) return std::isnan(value) ? "&ndash;" : (value > 0 ? "inf" : "-inf");
  return FormatNumber(value, format);
}

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// an anchor id usable in HTML from a scenario name
std::string AnchorId(const std::string& name) {
  std::string id = "s-";
  for (unsigned char c : name) id += std::isalnum(c) || c == '-' || c == '_' ? char(c) : '_';
  return id;
}

// a relative URL for a path (percent-encodes what is not safe)
std::string RelativeUrl(const std::string& path) {
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || std::strchr("-_./~", c) != nullptr) {
      out += char(c);
    } else {
      char buffer[4];
      std::snprintf(buffer, sizeof(buffer), "%%%02X", c);
      out += buffer;
    }
  }
  return out;
}

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// the JSON document in `file`; InputError naming it when it is not JSON
Json ReadJson(const fs::path& file) {
  try {
    return Json::parse(ReadTextFile(file.string()));
  } catch (const Json::exception& e) {
    throw InputError(file.string(), "", std::string("invalid JSON: ") + e.what());
  }
}

// ---------------------------------------------------------------------------
// plots

// about five round tick values covering [lo, hi]
std::vector<double> Ticks(double lo, double hi) {
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / 5;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) {
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return ticks;
}

// the line plots' size and margins (px)
constexpr double kW = 560, kH = 260, kLeft = 64, kRight = 16, kTop = 28, kBottom = 44;
constexpr double kPlotW = kW - kLeft - kRight, kPlotH = kH - kTop - kBottom;

// a line plot's data range: x0..x1 across, 0..y1 up
struct PlotRange {
  double x0 = 0, x1 = 1, y1 = 0;
  bool any = false;             // a finite point to draw
  bool have_threshold = false;  // a finite threshold
  bool draw_threshold = false;  // within the data's scale (else named)

  double px(double v) const { return kLeft + (v - x0) / (x1 - x0) * kPlotW; }
  double py(double v) const { return kTop + kPlotH - v / y1 * kPlotH; }
};

// the finite points' range, and the threshold's when it is within the
// data's scale
PlotRange LinePlotRange(const std::vector<double>& x, const std::vector<double>& y,
                        std::optional<double> threshold) {
  PlotRange r;
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    if (!r.any) r.x0 = r.x1 = x[i];
    r.x0 = std::min(r.x0, x[i]);
    r.x1 = std::max(r.x1, x[i]);
    r.y1 = std::max(r.y1, y[i]);
    r.any = true;
  }
  if (!(r.x1 > r.x0)) r.x1 = r.x0 + 1;
  if (!(r.y1 > 0)) r.y1 = threshold && *threshold > 0 ? *threshold : 1;
  r.have_threshold = threshold && std::isfinite(*threshold);
  r.draw_threshold = r.have_threshold && *threshold <= 3 * r.y1;
  if (r.draw_threshold) r.y1 = std::max(r.y1, *threshold);
  r.y1 *= 1.08;
  return r;
}

// grid lines with their tick labels, the frame and the axis labels
std::string SvgAxes(const PlotRange& r, const std::string& x_label, const std::string& y_label) {
  const double pw = kPlotW, ph = kPlotH;
  std::string svg;
  for (double t : Ticks(0, r.y1)) {
    const std::string yy = Format(r.py(t), "%.1f");
    svg += "<line x1=\"" + Format(kLeft, "%.0f") + "\" x2=\"" + Format(kLeft + pw, "%.0f") +
           "\" y1=\"" + yy + "\" y2=\"" + yy + "\" class=\"grid\"/>";
    svg += "<text x=\"" + Format(kLeft - 6, "%.0f") + "\" y=\"" + yy +
           "\" class=\"tick\" text-anchor=\"end\" dominant-baseline=\"middle\">" + Format(t, "%g") +
           "</text>";
  }
  for (double t : Ticks(r.x0, r.x1)) {
    const std::string xx = Format(r.px(t), "%.1f");
    svg += "<line x1=\"" + xx + "\" x2=\"" + xx + "\" y1=\"" + Format(kTop, "%.0f") + "\" y2=\"" +
           Format(kTop + ph, "%.0f") + "\" class=\"grid\"/>";
    svg += "<text x=\"" + xx + "\" y=\"" + Format(kTop + ph + 16, "%.0f") +
           "\" class=\"tick\" text-anchor=\"middle\">" + Format(t, "%g") + "</text>";
  }
  svg += "<rect x=\"" + Format(kLeft, "%.0f") + "\" y=\"" + Format(kTop, "%.0f") + "\" width=\"" +
         Format(pw, "%.0f") + "\" height=\"" + Format(ph, "%.0f") + "\" class=\"frame\"/>";
  svg += "<text x=\"" + Format(kLeft + pw / 2, "%.0f") + "\" y=\"" + Format(kH - 6, "%.0f") +
         "\" class=\"label\" text-anchor=\"middle\">" + Escape(x_label) + "</text>";
  svg += "<text x=\"14\" y=\"" + Format(kTop + ph / 2, "%.0f") +
         "\" class=\"label\" text-anchor=\"middle\" transform=\"rotate(-90 14 " +
         Format(kTop + ph / 2, "%.0f") + ")\">" + Escape(y_label) + "</text>";
  return svg;
}

// the threshold as a dashed line, or named when it is off the scale
std::string SvgThreshold(const PlotRange& r, std::optional<double> threshold) {
  const double pw = kPlotW;
  std::string svg;
  if (r.have_threshold && !r.draw_threshold) {
    svg += "<text x=\"" + Format(kLeft + pw - 4, "%.0f") + "\" y=\"" + Format(kTop + 14, "%.0f") +
           "\" class=\"tick\" text-anchor=\"end\">threshold " + Format(*threshold, "%g") +
           " (off the scale)</text>";
  }
  if (r.draw_threshold) {
    const std::string yy = Format(r.py(*threshold), "%.1f");
    svg += "<line x1=\"" + Format(kLeft, "%.0f") + "\" x2=\"" + Format(kLeft + pw, "%.0f") +
           "\" y1=\"" + yy + "\" y2=\"" + yy + "\" class=\"threshold\"/>";
    svg += "<text x=\"" + Format(kLeft + pw - 4, "%.0f") + "\" y=\"" +
           Format(r.py(*threshold) - 4, "%.1f") +
           "\" class=\"tick\" text-anchor=\"end\">threshold " + Format(*threshold, "%g") +
           "</text>";
  }
  return svg;
}

// the curve as polylines, with gaps at non-finite values
std::string SvgCurve(const PlotRange& r, const std::vector<double>& x, const std::vector<double>& y,
                     const std::string& colour) {
  std::string svg, points;
  auto flush = [&] {
    if (!points.empty()) {
      svg += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\" points=\"" +
             points + "\"/>";
    }
    points.clear();
  };
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      flush();
      continue;
    }
    points += Format(r.px(x[i]), "%.1f") + "," + Format(r.py(y[i]), "%.1f") + " ";
  }
  flush();
  return svg;
}

// A line plot of y against x as an inline SVG element, with a dashed
// threshold line when `threshold` is set.
std::string SvgLinePlot(const std::string& title, const std::string& x_label,
                        const std::string& y_label, const std::vector<double>& x,
                        const std::vector<double>& y, std::optional<double> threshold,
                        const std::string& colour) {
  const PlotRange r = LinePlotRange(x, y, threshold);
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" +
                    Format(kW, "%.0f") + "\" height=\"" + Format(kH, "%.0f") + "\" viewBox=\"0 0 " +
                    Format(kW, "%.0f") + " " + Format(kH, "%.0f") + "\" role=\"img\"><title>" +
                    Escape(title) + "</title>";
  svg += "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"#fff\"/>";
  svg += "<text x=\"" + Format(kLeft, "%.0f") + "\" y=\"18\" class=\"pt\">" + Escape(title) +
         "</text>";
  svg += SvgAxes(r, x_label, y_label);
  svg += SvgThreshold(r, threshold);
  svg += SvgCurve(r, x, y, colour);
  if (!r.any) {
    svg += "<text x=\"" + Format(kLeft + kPlotW / 2, "%.0f") + "\" y=\"" +
           Format(kTop + kPlotH / 2, "%.0f") +
           "\" class=\"label\" text-anchor=\"middle\">no data</text>";
  }
  return svg + "</svg>";
}

// ---------------------------------------------------------------------------
// the page

const char* kStyle = R"(
body{font-family:sans-serif;margin:1.5em;color:#222;background:#fafafa}
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;background:#fff}
th,td{border:1px solid #ccc;padding:3px 8px;text-align:right}
th{background:#eee}td.name,td.text{text-align:left}
tr.pass td.verdict{background:#c8e6c9}tr.fail td.verdict{background:#ffcdd2}
tr.error td.verdict{background:#ffe0b2}
td.regressed{background:#ffcdd2}td.same{background:#e8f5e9}td.improved{background:#c8e6c9}
td.new{background:#eceff1}
.figs{display:flex;flex-wrap:wrap;gap:12px;align-items:flex-start}
figure{margin:0;background:#fff;border:1px solid #ddd;padding:4px}
figure img{max-width:480px;height:auto;display:block}
figcaption{font-size:.85em;color:#555;text-align:center}
svg.plot .grid{stroke:#e0e0e0;stroke-width:1}svg.plot .frame{fill:none;stroke:#888}
svg.plot .threshold{stroke:#c62828;stroke-dasharray:6 4;stroke-width:1.2}
svg.plot text{font-family:sans-serif}svg.plot .tick{font-size:11px;fill:#555}
svg.plot .label{font-size:12px;fill:#333}svg.plot .pt{font-size:13px;font-weight:bold;fill:#222}
p.error{color:#b71c1c;font-family:monospace;white-space:pre-wrap}
.note{color:#555;font-size:.9em}
)";

std::string ImageDataUri(const fs::path& file) {
  const std::string ext = file.extension().string();
  const char* type = ext == ".svg" ? "image/svg+xml" : ext == ".png" ? "image/png" : "image/jpeg";
  return std::string("data:") + type + ";base64," + Base64(ReadTextFile(file.string()));
}

std::string Figure(const fs::path& file, const std::string& caption) {
  return "<figure><img alt=\"" + Escape(caption) + "\" src=\"" + ImageDataUri(file) +
         "\"><figcaption>" + Escape(caption) + "</figcaption></figure>";
}

// thresholds of the checks in report.json, by check name
std::map<std::string, double> Thresholds(const fs::path& report_json) {
  std::map<std::string, double> out;
  if (!IsFile(report_json)) return out;
  const Json j = ReadJson(report_json);
  const auto checks = j.find("checks");
  if (checks == j.end() || !checks->is_array()) return out;
  for (const Json& c : *checks) {
    if (c.is_object() && c.contains("name") && c["name"].is_string() && c.contains("threshold") &&
        c["threshold"].is_number()) {
      out[c["name"].get<std::string>()] = c["threshold"].get<double>();
    }
  }
  return out;
}

std::string Percent(const Json& v) {
  return v.is_number() ? Format(100 * v.get<double>(), "%.1f") + " %" : Escape(v.dump());
}

// the validation.json summary (INTERFACES.md section 6) as HTML; keys it does
// not know are shown as JSON
std::string ValidationHtml(const fs::path& file) {
  const Json j = ReadJson(file);
  if (!j.is_object()) throw InputError(file.string(), "", "expected a JSON object");
  std::string html = "<h3>Monte Carlo validation</h3><table class=\"validation\">";
  for (const auto& [key, value] : j.items()) {
    std::string shown;
    if (key == "success_probability") {
      shown = Percent(value);
    } else if (key == "success_interval_95" && value.is_array() && value.size() == 2) {
      shown = Percent(value[0]) + " &ndash; " + Percent(value[1]);
    } else if (value.is_string()) {
      shown = Escape(value.get<std::string>());
    } else {
      shown = "<code>" + Escape(value.dump()) + "</code>";
    }
    html += "<tr><th>" + Escape(key) + "</th><td class=\"text\">" + shown + "</td></tr>";
  }
  return html + "</table>";
}

// the plan's figures and the replay's still, PNG when both formats exist
std::string PlanFiguresHtml(const fs::path& folder) {
  std::string figs;
  auto figure = [&](const std::string& stem, const std::string& caption) {
    // PNG is smaller than cairo's SVG for these figures
    for (const char* ext : {".png", ".svg"}) {
      const fs::path f = folder / (stem + ext);
      if (IsFile(f)) {
        figs += Figure(f, caption);
        return;
      }
    }
  };
  figure("path", "path (top view)");
  figure("angles", "steering and jackknife angles");
  figure("replay_final", "replay: last frame");
  return figs.empty() ? "" : "<div class=\"figs\">" + figs + "</div>";
}

// tracking error and slip over time (series.csv) with report.json's thresholds
std::string SeriesPlotsHtml(const fs::path& folder) {
  const fs::path series = folder / "series.csv";
  if (!IsFile(series)) return "";
  const std::vector<SeriesPoint> points = ReadSeriesCsv(series.string());
  const std::map<std::string, double> thresholds = Thresholds(folder / "report.json");
  std::vector<double> t, e, s;
  for (const SeriesPoint& p : points) {
    t.push_back(p.time_s);
    e.push_back(1e3 * p.position_error_m);
    s.push_back(1e3 * p.slip_mps);
  }
  auto threshold = [&](const char* name) -> std::optional<double> {
    const auto it = thresholds.find(name);
    if (it == thresholds.end()) return std::nullopt;
    return 1e3 * it->second;
  };
  std::string html = "<div class=\"figs\">";
  html += SvgLinePlot("tracking error (tractor rear axle)", "replay time (s)", "mm", t, e,
                      threshold("max_position_error"), "#1565c0");
  html += SvgLinePlot("wheel slip (largest, any wheel)", "replay time (s)", "mm/s", t, s,
                      threshold("max_slip"), "#ef6c00");
  return html + "</div>";
}

// links to the videos and the images PlanFiguresHtml did not show (e.g.
// histograms), one format per figure
std::string OtherFilesHtml(const fs::path& folder, bool top_level) {
  const std::set<std::string> used = {"path.svg", "path.png", "angles.svg", "angles.png",
                                      "replay_final.png"};
  std::error_code ec;
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::string videos, others;
  for (const fs::path& f : files) {
    const std::string name = f.filename().string();
    const std::string ext = f.extension().string();
    if (ext == ".mp4") {
      const std::string rel = top_level ? name : (folder.filename() / name).string();
      videos += "<li><a href=\"" + RelativeUrl(rel) + "\">" + Escape(name) + "</a></li>";
    } else if ((ext == ".png" || ext == ".svg") && used.count(name) == 0) {
      // one format per figure: the PNG when both exist
      if (ext == ".svg" && IsFile(fs::path(f).replace_extension(".png"))) continue;
      others += Figure(f, f.stem().string());
    }
  }
  std::string html;
  if (!videos.empty()) html += "<h3>Videos</h3><ul>" + videos + "</ul>";
  if (!others.empty()) html += "<h3>More figures</h3><div class=\"figs\">" + others + "</div>";
  return html;
}

// the scenario's folder as HTML (figures, plots, videos, validation)
std::string ScenarioSection(const BatchRow& row, const fs::path& folder, bool top_level) {
  std::string html =
      "<section id=\"" + AnchorId(row.scenario) + "\"><h2>" + Escape(row.scenario) + "</h2>";
  html += "<p class=\"note\">" + Escape(row.file) +
          (row.verdict.empty() ? "" : " &middot; " + Escape(row.verdict)) + "</p>";
  if (!row.error.empty()) html += "<p class=\"error\">" + Escape(row.error) + "</p>";
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    return html + "<p class=\"note\">no output folder " + Escape(folder.string()) +
           "</p></section>";
  }
  html += PlanFiguresHtml(folder);
  html += SeriesPlotsHtml(folder);
  if (IsFile(folder / "validation.json")) html += ValidationHtml(folder / "validation.json");
  html += OtherFilesHtml(folder, top_level);
  return html + "</section>";
}

std::string BaselineCell(const BatchRow& row, const Baseline* baseline,
                         const std::vector<const Regression*>& regressions) {
  if (baseline == nullptr) return "";
  const auto it = baseline->scenarios.find(row.scenario);
  if (it == baseline->scenarios.end()) return "<td class=\"text new\">not in the baseline</td>";
  const BaselineEntry& b = it->second;
  if (!regressions.empty()) {
    std::string text;
    for (const Regression* r : regressions) {
      text += (text.empty() ? "" : "<br>") + Escape(r->metric) + ": " + Escape(r->baseline) +
              " &rarr; " + Escape(r->current);
    }
    return "<td class=\"text regressed\">" + text + "</td>";
  }
  // changes of the continuous metrics, within the tolerances
  std::string text;
  const bool improved = (row.planned && row.iterations < b.iterations) ||
                        (row.replayed && row.tracking_error_m < b.tracking_error_m);
  if (row.planned) {
    const int d = row.iterations - b.iterations;
    text += "iterations " + std::string(d > 0 ? "+" : "") + std::to_string(d);
  }
  if (row.replayed && std::isfinite(b.tracking_error_m)) {
    text +=
        ", tracking " + Format(1e3 * (row.tracking_error_m - b.tracking_error_m), "%+.2g") + " mm";
  }
  if (row.replayed && std::isfinite(b.slip_mps)) {
    text += ", slip " + Format(1e3 * (row.slip_mps - b.slip_mps), "%+.2g") + " mm/s";
  }
  return std::string("<td class=\"text ") + (improved ? "improved" : "same") + "\">" + text +
         "</td>";
}

// the one row of a validation folder: the folder itself, named after the
// scenario in validation.json, its success probability as the verdict
BatchRow ValidationFolderRow(const std::string& dir) {
  const fs::path root(dir);
  BatchRow row;
  row.file = dir;
  row.scenario =
      root.filename().empty() ? root.parent_path().filename().string() : root.filename().string();
  const Json j = ReadJson(root / "validation.json");
  if (j.is_object() && j.contains("scenario") && j["scenario"].is_string()) {
    row.scenario = j["scenario"].get<std::string>();
  }
  row.status = "";
  if (j.is_object() && j.contains("success_probability") && j["success_probability"].is_number()) {
    row.verdict = "success probability " + Percent(j["success_probability"]);
  }
  return row;
}

// "N scenarios: P passed (...), F not, E with errors. Baseline: ..."
std::string TotalsHtml(const std::vector<BatchRow>& rows, const Baseline* baseline,
                       const BaselineComparison& comparison) {
  int passed = 0, errors = 0;
  for (const BatchRow& row : rows) {
    passed += row.Passed() ? 1 : 0;
    errors += row.error.empty() ? 0 : 1;
  }
  std::string html =
      "<p id=\"totals\">" + std::to_string(rows.size()) + " scenarios: " + std::to_string(passed) +
      " passed (converged, replayed, feasible), " + std::to_string(rows.size() - passed) + " not" +
      (errors ? ", " + std::to_string(errors) + " with errors" : std::string()) + ".";
  if (baseline) {
    html += " Baseline: " +
            (comparison.Passed() ? std::string("no regressions")
                                 : std::to_string(comparison.regressions.size()) + " regression" +
                                       (comparison.regressions.size() == 1 ? "" : "s")) +
            ".";
  }
  return html + "</p>\n";
}

// one row of the summary table, coloured by its verdict
std::string SummaryRowHtml(const BatchRow& row, const Baseline* baseline,
                           const BaselineComparison& comparison, bool cost_column) {
  std::vector<const Regression*> regressions;
  for (const Regression& r : comparison.regressions) {
    if (r.scenario == row.scenario) regressions.push_back(&r);
  }
  const char* cls = !row.error.empty() ? "error" : row.Passed() ? "pass" : "fail";
  std::string verdict = row.verdict;
  if (verdict.empty()) verdict = !row.error.empty() ? "error" : "not replayed";
  std::string html = std::string("<tr class=\"") + cls + "\" data-scenario=\"" +
                     Escape(row.scenario) + "\"><td class=\"name\"><a href=\"#" +
                     AnchorId(row.scenario) + "\">" + Escape(row.scenario) +
                     "</a></td><td class=\"text verdict\">" + Escape(verdict) +
                     "</td><td class=\"text\">" + Escape(row.status) + "</td>";
  html += "<td>" + (row.planned ? std::to_string(row.iterations) : "&ndash;") + "</td>";
  html += "<td>" + (row.planned ? Format(row.solve_time_ms, "%.1f") : "&ndash;") + "</td>";
  html += "<td>" + (row.replayed ? Format(1e3 * row.tracking_error_m) : "&ndash;") + "</td>";
  html += "<td>" + (row.replayed ? Format(1e3 * row.final_error_m) : "&ndash;") + "</td>";
  html += "<td>" + (row.replayed ? Format(1e3 * row.slip_mps) : "&ndash;") + "</td>";
  html += "<td>" + (row.replayed ? std::to_string(row.collisions) : "&ndash;") + "</td>";
  if (cost_column) {
    html += "<td>" +
            (row.optimized ? Format(row.cost_before) + " &rarr; " + Format(row.cost_after)
                           : std::string("&ndash;")) +
            "</td>";
  }
  html += BaselineCell(row, baseline, regressions);
  return html + "</tr>\n";
}

// the summary table, then the baseline comparison's notes
std::string SummaryTableHtml(const std::vector<BatchRow>& rows, const Baseline* baseline,
                             const BaselineComparison& comparison) {
  std::string html =
      "<table id=\"summary\"><thead><tr><th>scenario</th><th>verdict</th><th>planner</th>"
      "<th>iterations</th><th>solve time (ms)</th><th>tracking error (mm)</th>"
      "<th>final error (mm)</th><th>slip (mm/s)</th><th>collisions</th>";
  // the optimization stage's cost (planner.objective, batch --optimize), when any plan ran it
  const bool cost_column =
      std::any_of(rows.begin(), rows.end(), [](const BatchRow& r) { return r.optimized; });
  if (cost_column) html += "<th>optimized cost</th>";
  if (baseline) html += "<th>against the baseline</th>";
  html += "</tr></thead><tbody>\n";
  for (const BatchRow& row : rows) html += SummaryRowHtml(row, baseline, comparison, cost_column);
  html += "</tbody></table>\n";
  if (baseline && !comparison.notes.empty()) {
    html += "<ul class=\"note\">";
    for (const std::string& note : comparison.notes) html += "<li>" + Escape(note) + "</li>";
    html += "</ul>\n";
  }
  return html;
}

}  // namespace

std::vector<BatchRow> ReadBatchSummary(const std::string& path) {
  return ReadBatchSummaryJson(path).rows;  // batch_shards.h: the one reader of summary.json
}

std::string BatchReportHtml(const std::string& dir) {
  const fs::path root(dir);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(dir, "", "no such folder");
  const bool have_summary = IsFile(root / "summary.json");
  const bool have_validation = IsFile(root / "validation.json");
  if (!have_summary && !have_validation) {
    throw InputError(dir, "",
                     "no summary.json (pathwarp batch) or validation.json (pathwarp validate) in "
                     "this folder");
  }
  const std::vector<BatchRow> rows = have_summary
                                         ? ReadBatchSummary((root / "summary.json").string())
                                         : std::vector<BatchRow>{ValidationFolderRow(dir)};

  // the baseline the batch was compared with
  std::optional<Baseline> baseline;
  BaselineComparison comparison;
  if (IsFile(root / "baseline.json")) {
    baseline = ReadBaseline((root / "baseline.json").string());
    comparison = CompareWithBaseline(*baseline, rows);
  }

  // the head, the totals, the summary table, one section per scenario
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<meta name=\"viewport\" content=\"width=device-width\">"
      "<link rel=\"icon\" href=\"data:,\"><title>pathwarp report: " +
      Escape(dir) + "</title><style>" + kStyle + "</style></head><body>\n";
  html += "<h1>pathwarp report</h1><p class=\"note\">" + Escape(dir) + "</p>";
  if (have_summary) html += TotalsHtml(rows, baseline ? &*baseline : nullptr, comparison);
  html += SummaryTableHtml(rows, baseline ? &*baseline : nullptr, comparison);
  for (const BatchRow& row : rows) {
    html += have_summary ? ScenarioSection(row, root / row.scenario, false)
                         : ScenarioSection(row, root, true);
    html += "\n";
  }
  return html + "</body></html>\n";
}

std::string WriteBatchReport(const std::string& dir) {
  const std::string path = (fs::path(dir) / "report.html").string();
  WriteFileAtomically(path, BatchReportHtml(dir));
  return path;
}

}  // namespace pathwarp
