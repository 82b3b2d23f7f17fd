#include "pathwarp/tools/baseline.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "json_number.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/text_file.h"

namespace pathwarp {
namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kBaselineFormat = "pathwarp-baseline/1";

// "regression" of a continuous metric: worse than the baseline allows
bool Worse(double value, double baseline, const Tolerance& tol, double* allowed) {
  *allowed = baseline + std::max(tol.absolute, tol.relative * std::abs(baseline));
  if (!std::isfinite(baseline)) return false;  // nothing to hold it to
  return !std::isfinite(value) || value > *allowed;
}

// the check names of an "infeasible: a b c" verdict
std::set<std::string> FailedCheckNames(const std::string& verdict) {
  std::set<std::string> names;
  const auto colon = verdict.find(':');
  if (colon == std::string::npos) return names;
  std::istringstream in(verdict.substr(colon + 1));
  for (std::string name; in >> name;) names.insert(name);
  return names;
}

// true when the verdict says the replay diverged (simulation_stable failed)
bool Diverged(const std::string& verdict) {
  return FailedCheckNames(verdict).count("simulation_stable") > 0;
}

bool Better(double value, double baseline, const Tolerance& tol) {
  if (!std::isfinite(value) || !std::isfinite(baseline)) return false;
  return value < baseline - std::max(tol.absolute, tol.relative * std::abs(baseline));
}

// reads baseline.json keys, naming the file and the key on any problem
class BaselineReader {
 public:
  explicit BaselineReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    throw InputError(path_, key, problem);
  }

  const Json& Member(const Json& object, const std::string& name, const std::string& key) const {
    const auto it = object.find(name);
    if (it == object.end()) Fail(key, "missing");
    return *it;
  }

  double Real(const Json& object, const std::string& name, const std::string& key) const {
    const Json& j = Member(object, name, key);
    if (j.is_null()) return NAN;
    if (!j.is_number()) Fail(key, "expected a number, got " + std::string(j.type_name()));
    return j.get<double>();
  }

  int Integer(const Json& object, const std::string& name, const std::string& key) const {
    const Json& j = Member(object, name, key);
    if (!j.is_number_integer()) Fail(key, "expected an integer, got " + j.dump());
    return j.get<int>();
  }

  std::string Text(const Json& object, const std::string& name, const std::string& key) const {
    const Json& j = Member(object, name, key);
    if (!j.is_string()) Fail(key, "expected a string, got " + std::string(j.type_name()));
    return j.get<std::string>();
  }

  void ReadTolerance(const Json& tolerances, const std::string& name, Tolerance* t) const {
    const auto it = tolerances.find(name);
    if (it == tolerances.end()) return;
    const std::string key = "tolerances." + name;
    if (!it->is_object()) Fail(key, "expected {absolute, relative}");
    if (it->contains("absolute")) t->absolute = Real(*it, "absolute", key + ".absolute");
    if (it->contains("relative")) t->relative = Real(*it, "relative", key + ".relative");
    if (!(t->absolute >= 0) || !(t->relative >= 0)) Fail(key, "expected non-negative numbers");
  }

 private:
  std::string path_;
};

}  // namespace

std::string Regression::ToString() const {
  std::string text =
      "regression: " + scenario + ": " + metric + ": baseline " + baseline + ", now " + current;
  if (!allowed.empty()) text += " (allowed " + allowed + ")";
  return text;
}

namespace {

// One scenario's row against its baseline entry: each metric compared by a
// function of its own, appending regressions and notes to `out`.
struct RowComparison {
  const BatchRow& row;
  const BaselineEntry& b;
  const BaselineTolerances& tol;
  BaselineComparison* out;

  void Regress(const std::string& metric, const std::string& was, const std::string& now,
               const std::string& allowed = "") const {
    out->regressions.push_back({row.scenario, metric, was, now, allowed});
  }
  void Improve(const std::string& metric, const std::string& was, const std::string& now) const {
    out->notes.push_back("improved: " + row.scenario + ": " + metric + ": baseline " + was +
                         ", now " + now + " (--update-baseline records it)");
  }
};

// status: a converged scenario must stay converged
void CompareStatus(const RowComparison& c) {
  const std::string converged = SolverStatusName(SolverStatus::kConverged);
  const std::string status = c.row.error.empty() ? c.row.status : "error";
  if (status == c.b.status) return;
  if (c.b.status == converged || status == "error") {
    c.Regress("status", c.b.status, status + (c.row.error.empty() ? "" : " (" + c.row.error + ")"));
  } else if (status == converged) {
    c.Improve("status", c.b.status, status);
  }
}

// verdict (and so the failed checks' names): exactly the baseline's; a
// better one is a change to record with --update-baseline, not a pass
void CompareVerdict(const RowComparison& c) {
  const BatchRow& row = c.row;
  if (!row.replayed) {
    if (row.error.empty() && !c.b.verdict.empty()) {
      c.Regress("verdict", "\"" + c.b.verdict + "\"", "not replayed");
    }
    return;
  }
  if (row.verdict == c.b.verdict) return;
  std::string change;
  if (c.b.verdict.empty()) {
    change = " (not replayed in the baseline)";
  } else {
    const std::set<std::string> now = FailedCheckNames(row.verdict);
    const std::set<std::string> was = FailedCheckNames(c.b.verdict);
    std::string failing, passing;
    for (const std::string& name : now) {
      if (!was.count(name)) failing += (failing.empty() ? "" : " ") + name;
    }
    for (const std::string& name : was) {
      if (!now.count(name)) passing += (passing.empty() ? "" : " ") + name;
    }
    if (!failing.empty()) change += "; now failing: " + failing;
    if (!passing.empty()) change += "; now passing: " + passing;
    if (!passing.empty() && failing.empty()) change += " (--update-baseline records it)";
  }
  c.Regress("verdict", "\"" + c.b.verdict + "\"", "\"" + row.verdict + "\"" + change);
}

// iterations, one-sided
void CompareIterations(const RowComparison& c) {
  if (!c.row.planned) return;
  double allowed = 0;
  const std::string was = std::to_string(c.b.iterations);
  const std::string now = std::to_string(c.row.iterations);
  if (Worse(c.row.iterations, c.b.iterations, c.tol.iterations, &allowed)) {
    c.Regress("iterations", was, now, "<= " + FormatNumber(std::floor(allowed + 1e-9), "%.0f"));
  } else if (Better(c.row.iterations, c.b.iterations, c.tol.iterations)) {
    c.Improve("iterations", was, now);
  }
}

// the replay's continuous figures (one-sided) and its collision count
// (exactly). A replay that diverged (the simulation_stable check failed) has
// figures of a vehicle off its path: the baseline records only its verdict.
void CompareReplayFigures(const RowComparison& c) {
  const BatchRow& row = c.row;
  const bool diverged_now = Diverged(row.verdict);
  const bool diverged_before = Diverged(c.b.verdict) || c.b.collisions < 0;
  if (row.replayed && diverged_now && diverged_before) {
    c.out->notes.push_back("note: " + row.scenario +
                           ": the replay diverged, as in the baseline; its tracking, slip and "
                           "collision figures are not compared");
  }
  if (!row.replayed || diverged_before) return;
  struct Metric {
    const char* name;
    double now, was;
    const Tolerance& tol;
    const char* unit;
  };
  const Metric metrics[] = {
      {"tracking_error_m", row.tracking_error_m, c.b.tracking_error_m, c.tol.tracking_error_m,
       " m"},
      {"final_error_m", row.final_error_m, c.b.final_error_m, c.tol.final_error_m, " m"},
      {"slip_mps", row.slip_mps, c.b.slip_mps, c.tol.slip_mps, " m/s"},
  };
  for (const Metric& m : metrics) {
    double allowed = 0;
    const std::string was = FormatNumber(m.was, "%.4g") + m.unit;
    const std::string now = FormatNumber(m.now, "%.4g") + m.unit;
    if (Worse(m.now, m.was, m.tol, &allowed)) {
      c.Regress(m.name, was, now, "<= " + FormatNumber(allowed, "%.4g") + m.unit);
    } else if (Better(m.now, m.was, m.tol)) {
      c.Improve(m.name, was, now);
    }
  }
  if (row.collisions != c.b.collisions) {
    c.Regress("collisions", std::to_string(c.b.collisions), std::to_string(row.collisions),
              "== " + std::to_string(c.b.collisions));
  }
}

}  // namespace

BaselineComparison CompareWithBaseline(const Baseline& baseline,
                                       const std::vector<BatchRow>& rows) {
  BaselineComparison out;
  std::set<std::string> compared;
  for (const BatchRow& row : rows) {
    const auto it = baseline.scenarios.find(row.scenario);
    if (it == baseline.scenarios.end()) {
      out.notes.push_back("note: " + row.scenario + " (" + row.file +
                          ") is not in the baseline; --update-baseline adds it");
      continue;
    }
    if (!compared.insert(row.scenario).second) {
      out.notes.push_back("note: " + row.scenario + " (" + row.file +
                          ") appears twice; compared once");
      continue;
    }
    const RowComparison c{row, it->second, baseline.tolerances, &out};
    CompareStatus(c);
    CompareVerdict(c);
    CompareIterations(c);
    CompareReplayFigures(c);
  }
  for (const auto& entry : baseline.scenarios) {
    const std::string& name = entry.first;  // not a structured binding: clang 14 cannot capture one
    const bool present = std::any_of(rows.begin(), rows.end(),
                                     [&](const BatchRow& r) { return r.scenario == name; });
    if (!present) out.notes.push_back("note: " + name + " is in the baseline, not in this batch");
  }
  return out;
}

Baseline MakeBaseline(const std::vector<BatchRow>& rows, const BaselineTolerances& tolerances) {
  Baseline b;
  b.tolerances = tolerances;
  for (const BatchRow& r : rows) {
    BaselineEntry e;
    e.status = r.error.empty() ? r.status : "error";
    e.verdict = r.replayed ? r.verdict : "";
    e.iterations = r.iterations;
    // a diverged replay: verdict (status, iterations) only
    const bool figures = r.replayed && !Diverged(r.verdict);
    e.tracking_error_m = figures ? r.tracking_error_m : NAN;
    e.final_error_m = figures ? r.final_error_m : NAN;
    e.slip_mps = figures ? r.slip_mps : NAN;
    e.collisions = figures ? r.collisions : -1;
    b.scenarios[r.scenario] = e;
  }
  return b;
}

std::string BaselineToJson(const Baseline& baseline) {
  auto tolerance = [](const Tolerance& t) {
    Json j;
    j["absolute"] = t.absolute;
    j["relative"] = t.relative;
    return j;
  };
  Json j;
  j["format"] = kBaselineFormat;
  j["comment"] =
      "Written by `pathwarp batch scenarios --baseline FILE --update-baseline`. A value v "
      "regresses against its baseline b when v > b + max(absolute, relative * |b|); status "
      "(a converged scenario must stay converged), the verdict with its failed checks and "
      "the collision count must match exactly. A replay that diverged (simulation_stable "
      "failed) is recorded by its verdict only: its tracking, slip and collision figures are "
      "null. docs/testing.md explains the tolerances.";
  const BaselineTolerances& t = baseline.tolerances;
  j["tolerances"]["iterations"] = tolerance(t.iterations);
  j["tolerances"]["tracking_error_m"] = tolerance(t.tracking_error_m);
  j["tolerances"]["final_error_m"] = tolerance(t.final_error_m);
  j["tolerances"]["slip_mps"] = tolerance(t.slip_mps);
  Json scenarios = Json::object();
  for (const auto& [name, e] : baseline.scenarios) {
    Json s;
    s["status"] = e.status;
    s["verdict"] = e.verdict;
    s["iterations"] = e.iterations;
    s["tracking_error_m"] = JsonNumber(e.tracking_error_m);
    s["final_error_m"] = JsonNumber(e.final_error_m);
    s["slip_mps"] = JsonNumber(e.slip_mps);
    s["collisions"] = e.collisions >= 0 ? Json(e.collisions) : Json(nullptr);
    scenarios[name] = s;
  }
  j["scenarios"] = scenarios;
  return j.dump(2) + "\n";
}

Baseline ReadBaseline(const std::string& path) {
  const BaselineReader reader(path);
  if (!std::ifstream(path, std::ios::binary)) reader.Fail("", "cannot open the baseline file");
  const std::string text = ReadTextFile(path);  // at most kMaxTextFileBytes (issue 13)
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    reader.Fail("", std::string("invalid JSON: ") + e.what());
  }
  if (!j.is_object()) reader.Fail("", "expected a JSON object");
  const std::string format = reader.Text(j, "format", "format");
  if (format != kBaselineFormat) {
    reader.Fail("format",
                "expected \"" + std::string(kBaselineFormat) + "\", got \"" + format + "\"");
  }
  Baseline b;
  if (j.contains("tolerances")) {
    const Json& t = j["tolerances"];
    if (!t.is_object()) reader.Fail("tolerances", "expected an object");
    reader.ReadTolerance(t, "iterations", &b.tolerances.iterations);
    reader.ReadTolerance(t, "tracking_error_m", &b.tolerances.tracking_error_m);
    reader.ReadTolerance(t, "final_error_m", &b.tolerances.final_error_m);
    reader.ReadTolerance(t, "slip_mps", &b.tolerances.slip_mps);
  }
  const Json& scenarios = reader.Member(j, "scenarios", "scenarios");
  if (!scenarios.is_object()) reader.Fail("scenarios", "expected an object keyed by scenario name");
  for (const auto& [name, s] : scenarios.items()) {
    const std::string key = "scenarios." + name;
    if (!s.is_object()) reader.Fail(key, "expected an object");
    BaselineEntry e;
    e.status = reader.Text(s, "status", key + ".status");
    e.verdict = reader.Text(s, "verdict", key + ".verdict");
    e.iterations = reader.Integer(s, "iterations", key + ".iterations");
    e.tracking_error_m = reader.Real(s, "tracking_error_m", key + ".tracking_error_m");
    e.final_error_m = reader.Real(s, "final_error_m", key + ".final_error_m");
    e.slip_mps = reader.Real(s, "slip_mps", key + ".slip_mps");
    e.collisions = s.contains("collisions") && s["collisions"].is_null()
                       ? -1
                       : reader.Integer(s, "collisions", key + ".collisions");
    if (e.collisions < -1) reader.Fail(key + ".collisions", "expected a count >= 0 or null");
    b.scenarios[name] = e;
  }
  return b;
}

}  // namespace pathwarp
