#include "pathwarp/tools/batch_summary.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "json_number.h"
#include "pathwarp/planner/format_number.h"

namespace pathwarp {
namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kSummaryFormat = "pathwarp-batch/1";

}  // namespace

std::string BatchSummaryJson(const std::vector<BatchRow>& rows) {
  Json j;
  j["format"] = kSummaryFormat;
  j["passed"] = std::all_of(rows.begin(), rows.end(), [](const BatchRow& r) { return r.Passed(); });
  Json list = Json::array();
  for (const BatchRow& r : rows) {
    Json s;
    s["file"] = r.file;
    s["scenario"] = r.scenario;
    s["error"] = r.error.empty() ? Json(nullptr) : Json(r.error);
    s["status"] = r.status;
    s["iterations"] = r.planned ? Json(r.iterations) : Json(nullptr);
    s["solve_time_ms"] = r.planned ? JsonNumber(r.solve_time_ms) : Json(nullptr);
    s["end_point_error"] = r.planned ? JsonNumber(r.end_point_error) : Json(nullptr);
    s["max_violation"] = r.planned ? JsonNumber(r.max_violation) : Json(nullptr);
    // as plan.json's: only when planner.objective's stage ran
    if (r.optimized)
      s["cost"] = {{"before", JsonNumber(r.cost_before)}, {"after", JsonNumber(r.cost_after)}};
    s["replayed"] = r.replayed;
    s["tracking_error_m"] = r.replayed ? JsonNumber(r.tracking_error_m) : Json(nullptr);
    s["final_error_m"] = r.replayed ? JsonNumber(r.final_error_m) : Json(nullptr);
    s["slip_mps"] = r.replayed ? JsonNumber(r.slip_mps) : Json(nullptr);
    s["collisions"] = r.replayed ? Json(r.collisions) : Json(nullptr);
    s["feasible"] = r.feasible;
    s["verdict"] = r.verdict;
    s["passed"] = r.Passed();
    list.push_back(s);
  }
  j["scenarios"] = list;
  return j.dump(2) + "\n";
}

std::string BatchSummaryCsv(const std::vector<BatchRow>& rows) {
  // quotes a field when it holds a separator, a quote or a line break
  auto field = [](const std::string& text) {
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  };
  auto number = [](bool set, double v) { return set ? FormatNumber(v, "%.17g") : std::string(); };
  std::ostringstream out;
  out << "file,scenario,status,iterations,solve_time_ms,end_point_error,max_violation,"
         "tracking_error_m,final_error_m,slip_mps,collisions,feasible,verdict,passed,error,"
         "cost_before,cost_after\n";
  for (const BatchRow& r : rows) {
    out << field(r.file) << ',' << field(r.scenario) << ',' << field(r.status) << ','
        << (r.planned ? std::to_string(r.iterations) : "") << ','
        << number(r.planned, r.solve_time_ms) << ',' << number(r.planned, r.end_point_error) << ','
        << number(r.planned, r.max_violation) << ',' << number(r.replayed, r.tracking_error_m)
        << ',' << number(r.replayed, r.final_error_m) << ',' << number(r.replayed, r.slip_mps)
        << ',' << (r.replayed ? std::to_string(r.collisions) : "") << ','
        << (r.feasible ? "true" : "false") << ',' << field(r.verdict) << ','
        << (r.Passed() ? "true" : "false") << ',' << field(r.error) << ','
        << number(r.optimized, r.cost_before) << ',' << number(r.optimized, r.cost_after) << '\n';
  }
  return out.str();
}

std::string BatchSummaryTable(const std::vector<BatchRow>& rows) {
  const std::vector<std::string> header = {"scenario",   "status",   "iter",     "solve ms",
                                           "end err",    "max viol", "track mm", "slip mm/s",
                                           "collisions", "verdict"};
  std::vector<std::vector<std::string>> cells;
  for (const BatchRow& r : rows) {
    std::vector<std::string> c = {r.scenario, r.status};
    if (r.planned) {
      c.push_back(std::to_string(r.iterations));
      c.push_back(FormatNumber(r.solve_time_ms, "%.1f"));
      c.push_back(FormatNumber(r.end_point_error, "%.2g"));
      c.push_back(FormatNumber(r.max_violation, "%.2g"));
    } else {
      c.insert(c.end(), 4, "-");
    }
    if (r.replayed) {
      c.push_back(FormatNumber(1e3 * r.tracking_error_m, "%.3g"));
      c.push_back(FormatNumber(1e3 * r.slip_mps, "%.3g"));
      c.push_back(std::to_string(r.collisions));
      c.push_back(r.verdict);
    } else {
      c.insert(c.end(), 3, "-");
      c.push_back(r.error.empty() ? "not replayed" : "error: " + r.error);
    }
    cells.push_back(std::move(c));
  }
  // every column but the last is padded to its widest cell
  std::vector<size_t> width(header.size());
  for (size_t k = 0; k < header.size(); ++k) width[k] = header[k].size();
  for (const auto& c : cells) {
    for (size_t k = 0; k + 1 < c.size(); ++k) width[k] = std::max(width[k], c[k].size());
  }
  std::ostringstream out;
  auto line = [&](const std::vector<std::string>& c) {
    std::string text;
    for (size_t k = 0; k < c.size(); ++k) {
      const bool left = k < 2 || k + 1 == c.size();
      const std::string pad(k + 1 < c.size() ? width[k] - c[k].size() : 0, ' ');
      text += left ? c[k] + pad : pad + c[k];
      if (k + 1 < c.size()) text += "  ";
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out << text << "\n";
  };
  line(header);
  for (const auto& c : cells) line(c);
  const long passed = std::count_if(rows.begin(), rows.end(), [](auto& r) { return r.Passed(); });
  out << passed << " of " << rows.size() << " scenarios converged and replayed feasibly\n";
  return out.str();
}

}  // namespace pathwarp
