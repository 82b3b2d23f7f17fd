#include "pathwarp/tools/plan_io.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "json_number.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/tools/atomic_file.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_limits.h"
#include "pathwarp/tools/text_file.h"

namespace pathwarp {
namespace {

using nlohmann::json;

constexpr SolverStatus kAllStatuses[] = {SolverStatus::kConverged, SolverStatus::kMaxIterations,
                                         SolverStatus::kStalled, SolverStatus::kSingular,
                                         SolverStatus::kInfeasible};

// ---------------------------------------------------------------- writing

// keys in the order of INTERFACES.md
using OrderedJson = nlohmann::ordered_json;

OrderedJson Row(const Eigen::MatrixXd& matrix, Eigen::Index row) {
  OrderedJson out = OrderedJson::array();
  for (Eigen::Index j = 0; j < matrix.cols(); ++j) out.push_back(JsonNumber(matrix(row, j)));
  return out;
}

OrderedJson Rows(const Eigen::MatrixXd& matrix) {
  OrderedJson out = OrderedJson::array();
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) out.push_back(Row(matrix, i));
  return out;
}

void CheckShapes(const Plan& plan) {
  const Eigen::Index n = static_cast<Eigen::Index>(plan.state_names.size());
  const Eigen::Index m = static_cast<Eigen::Index>(plan.input_names.size());
  const Eigen::Index num_points = plan.t.size();
  auto fail = [](const std::string& what, Eigen::Index rows, Eigen::Index cols,
                 Eigen::Index expected_rows, Eigen::Index expected_cols) {
    throw std::invalid_argument(
        "plan: " + what + " is " + std::to_string(rows) + " x " + std::to_string(cols) +
        ", expected " + std::to_string(expected_rows) + " x " + std::to_string(expected_cols));
  };
  // an empty coefficient matrix is allowed (no solution at all)
  if (plan.coefficients.size() != 0 &&
      (plan.coefficients.rows() != m || plan.coefficients.cols() != 2 * plan.harmonics + 1)) {
    fail("coefficients", plan.coefficients.rows(), plan.coefficients.cols(), m,
         2 * plan.harmonics + 1);
  }
  // no path points: empty matrices of any shape will do
  if (num_points == 0 && plan.states.size() == 0 && plan.inputs.size() == 0) return;
  if (plan.states.rows() != num_points || plan.states.cols() != n) {
    fail("states", plan.states.rows(), plan.states.cols(), num_points, n);
  }
  if (plan.inputs.rows() != num_points || plan.inputs.cols() != m) {
    fail("inputs", plan.inputs.rows(), plan.inputs.cols(), num_points, m);
  }
}

OrderedJson Numbers(const Eigen::VectorXd& values) {
  OrderedJson out = OrderedJson::array();
  for (Eigen::Index i = 0; i < values.size(); ++i) out.push_back(JsonNumber(values(i)));
  return out;
}

OrderedJson HistoryJson(const std::vector<IterationRecord>& records) {
  OrderedJson history = OrderedJson::array();
  for (const IterationRecord& r : records) {
    OrderedJson h = OrderedJson::object();
    h["iteration"] = r.iteration;
    h["end_point_error"] = JsonNumber(r.end_point_error);
    h["max_violation"] = JsonNumber(r.max_violation);
    h["residual_norm"] = JsonNumber(r.residual_norm);
    h["step"] = JsonNumber(r.step);
    h["damped"] = r.damped;
    history.push_back(std::move(h));
  }
  return history;
}

OrderedJson SearchJson(const SearchReport& r) {
  return {{"found", r.found},
          {"nodes", r.expansions},
          {"generated", r.generated},
          {"time_ms", JsonNumber(r.time_ms)},
          {"length", JsonNumber(r.length)},
          {"cusps", r.cusps},
          {"message", r.message}};
}

OrderedJson SeedsJson(const std::vector<SeedAttempt>& attempts) {
  OrderedJson seeds = OrderedJson::array();
  for (const SeedAttempt& a : attempts) {
    seeds.push_back({{"seed", a.seed},
                     {"status", SolverStatusName(a.status)},
                     {"iterations", a.iterations},
                     {"time_ms", JsonNumber(a.time_ms)},
                     {"message", a.message}});
  }
  return seeds;
}

OrderedJson TermsJson(const ObjectiveTerms& t) {
  return {{"cost", JsonNumber(t.cost)},
          {"length", JsonNumber(t.length)},
          {"trailer_length", JsonNumber(t.trailer_length)},
          {"cusps", JsonNumber(t.cusps)},
          {"cusp_sharpness", JsonNumber(t.cusp_sharpness)},
          {"steering_effort", JsonNumber(t.steering_effort)},
          {"peak_steering_rate", JsonNumber(t.peak_steering_rate)}};
}

// the optimization stage's starts (the cost only of those that descended)
OrderedJson StartsJson(const std::vector<OptimizeStart>& starts) {
  OrderedJson out = OrderedJson::array();
  for (const OptimizeStart& st : starts) {
    OrderedJson e = {{"start", st.start}, {"descended", st.descended}, {"message", st.message}};
    if (st.descended) {
      e["cost"] = JsonNumber(st.cost);
      e["accepted"] = st.accepted;
    }
    if (st.start != "feasible") e["search_length"] = JsonNumber(st.search_length);
    e["time_ms"] = JsonNumber(st.time_ms);
    out.push_back(std::move(e));
  }
  return out;
}

// the optimization stage (planner.objective): cost terms before and after
// and the feasibility-only plan it started from
OrderedJson OptimizationJson(const Plan& plan) {
  const OptimizeSummary& o = plan.optimization;
  return {{"message", o.message},
          {"iterations", o.iterations},
          {"accepted", o.accepted},
          {"newton_iterations", o.newton_iterations},
          {"time_ms", JsonNumber(o.time_ms)},
          {"before", TermsJson(o.before)},
          {"after", TermsJson(o.after)},
          {"start", o.start},
          {"starts", StartsJson(o.starts)},
          {"feasible_coefficients", Rows(plan.feasible_coefficients)},
          {"feasible_states", Rows(plan.feasible_states)}};
}

OrderedJson PlanToJsonValue(const Plan& plan) {
  CheckShapes(plan);
  const SolverSummary& s = plan.summary;
  OrderedJson j = OrderedJson::object();
  // what was planned, and the solver's summary
  j["format"] = kPlanFormat;
  j["scenario"] = plan.scenario;
  if (!plan.scenario_file.empty()) j["scenario_file"] = plan.scenario_file;
  j["units"] = LengthUnitName(plan.units);
  j["status"] = SolverStatusName(s.status);
  j["message"] = s.message;
  j["iterations"] = s.iterations;
  j["solve_time_ms"] = JsonNumber(s.solve_time_ms);
  j["end_point_error"] = JsonNumber(s.end_point_error);
  j["max_violation"] = JsonNumber(s.max_violation);
  // the path: basis, coefficients and samples
  j["state_names"] = plan.state_names;
  j["input_names"] = plan.input_names;
  j["basis"] = {{"type", "fourier"}, {"harmonics", plan.harmonics}};
  j["coefficients"] = Rows(plan.coefficients);
  j["t"] = Numbers(plan.t);
  j["states"] = Rows(plan.states);
  j["inputs"] = Rows(plan.inputs);
  j["history"] = HistoryJson(s.history);
  // the seed that won, the search's figures, and every seed tried
  if (!plan.seed.empty()) j["seed"] = plan.seed;
  if (plan.search.ran) j["search"] = SearchJson(plan.search);
  if (!plan.attempts.empty()) j["seeds"] = SeedsJson(plan.attempts);
  if (plan.optimization.ran) {
    // INTERFACES.md's name for the cost before and after; the terms are in
    // "optimization"
    j["cost"] = {{"before", JsonNumber(plan.optimization.before.cost)},
                 {"after", JsonNumber(plan.optimization.after.cost)}};
    j["optimization"] = OptimizationJson(plan);
  }
  return j;
}

bool IsFlat(const OrderedJson& j) {
  for (const OrderedJson& element : j) {
    if (element.is_structured()) return false;
  }
  return true;
}

template <typename Json>
std::string Dump(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

// readable layout: containers of scalars on one line, others one element per line
void Emit(const OrderedJson& j, int indent, std::string* out) {
  if (!j.is_structured() || j.empty() || IsFlat(j)) {
    if (j.is_object() && !j.empty()) {
      // one line, with a space after the separators
      *out += "{";
      bool first = true;
      for (auto it = j.begin(); it != j.end(); ++it) {
        if (!first) *out += ", ";
        first = false;
        *out += Dump(OrderedJson(it.key())) + ": " + Dump(it.value());
      }
      *out += "}";
    } else if (j.is_array() && !j.empty()) {
      *out += "[";
      bool first = true;
      for (const OrderedJson& element : j) {
        if (!first) *out += ", ";
        first = false;
        *out += Dump(element);
      }
      *out += "]";
    } else {
      *out += Dump(j);
    }
    return;
  }
  const std::string pad(indent + 2, ' ');
  const bool object = j.is_object();
  *out += object ? "{\n" : "[\n";
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!first) *out += ",\n";
    first = false;
    *out += pad;
    if (object) *out += Dump(OrderedJson(it.key())) + ": ";
    Emit(it.value(), indent + 2, out);
  }
  *out += "\n" + std::string(indent, ' ') + (object ? "}" : "]");
}

void AppendCsvNumber(double value, std::string* out) {
  if (std::isnan(value)) {
    *out += "nan";
  } else if (std::isinf(value)) {
    *out += value > 0 ? "inf" : "-inf";
  } else {
    std::array<char, 32> buffer;
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    out->append(buffer.data(), result.ptr);
  }
}

void AppendCsvField(const std::string& field, std::string* out) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) {
    *out += field;
    return;
  }
  *out += '"';
  for (char c : field) {
    if (c == '"') *out += '"';
    *out += c;
  }
  *out += '"';
}

// ---------------------------------------------------------------- reading

class PlanReader {
 public:
  explicit PlanReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    throw InputError(path_, key, problem);
  }

  static std::string Describe(const json& j) {
    switch (j.type()) {
      case json::value_t::null:
        return "null";
      case json::value_t::object:
        return "an object";
      case json::value_t::array:
        return "an array";
      case json::value_t::boolean:
        return j.get<bool>() ? "true" : "false";
      default: {
        std::string text = Dump(j);
        if (text.size() > 40) text = text.substr(0, 37) + "...";
        return text;
      }
    }
  }

  const json& Field(const json& object, const std::string& key) const {
    const auto it = object.find(key);
    if (it == object.end()) Fail(key, "missing required key");
    return *it;
  }

  // a number or null (NaN)
  double Double(const json& j, const std::string& key) const {
    if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!j.is_number()) Fail(key, "expected a number, got " + Describe(j));
    return j.get<double>();
  }

  int Int(const json& j, const std::string& key, int min_value) const {
    double value = 0;
    if (j.is_number_integer()) {
      const std::int64_t v = j.get<std::int64_t>();
      value = static_cast<double>(v);
    } else if (j.is_number_float()) {
      value = j.get<double>();
    } else {
      Fail(key, "expected an integer, got " + Describe(j));
    }
    if (!std::isfinite(value) || value != std::floor(value) || value < min_value ||
        value > std::numeric_limits<int>::max()) {
      Fail(key, "expected an integer >= " + std::to_string(min_value) + ", got " + Describe(j));
    }
    return static_cast<int>(value);
  }

  std::string String(const json& j, const std::string& key) const {
    if (!j.is_string()) Fail(key, "expected a string, got " + Describe(j));
    return j.get<std::string>();
  }

  std::vector<std::string> Strings(const json& j, const std::string& key) const {
    if (!j.is_array()) Fail(key, "expected an array of strings, got " + Describe(j));
    std::vector<std::string> out;
    for (size_t i = 0; i < j.size(); ++i) {
      out.push_back(String(j[i], key + "[" + std::to_string(i) + "]"));
    }
    return out;
  }

  Eigen::VectorXd Vector(const json& j, const std::string& key) const {
    if (!j.is_array()) Fail(key, "expected an array of numbers, got " + Describe(j));
    Eigen::VectorXd out(static_cast<Eigen::Index>(j.size()));
    for (size_t i = 0; i < j.size(); ++i) {
      out(static_cast<Eigen::Index>(i)) = Double(j[i], key + "[" + std::to_string(i) + "]");
    }
    return out;
  }

  // rows x cols, one JSON array per row
  Eigen::MatrixXd Matrix(const json& j, const std::string& key, size_t rows, size_t cols,
                         const std::string& rows_what, const std::string& cols_what) const {
    if (!j.is_array()) Fail(key, "expected an array of rows, got " + Describe(j));
    if (j.size() != rows) {
      Fail(key, "expected " + std::to_string(rows) + " rows (" + rows_what + "), got " +
                    std::to_string(j.size()));
    }
    Eigen::MatrixXd out(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (size_t i = 0; i < rows; ++i) {
      const std::string row_key = key + "[" + std::to_string(i) + "]";
      const json& row = j[i];
      if (!row.is_array()) Fail(row_key, "expected an array of numbers, got " + Describe(row));
      if (row.size() != cols) {
        Fail(row_key, "expected " + std::to_string(cols) + " numbers (" + cols_what + "), got " +
                          std::to_string(row.size()));
      }
      for (size_t c = 0; c < cols; ++c) {
        out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) =
            Double(row[c], row_key + "[" + std::to_string(c) + "]");
      }
    }
    return out;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// ---------------------------------------------------------------- reading stages

// the JSON object of the file; the parser names the line and column of a
// syntax error
json ParsePlanText(const std::string& text, const PlanReader& r) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // also out_of_range: a number too large for a double
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
      what = what.substr(bracket + 2);
    }
    throw InputError(r.path(), "", "invalid JSON: " + what);
  }
  if (!j.is_object()) r.Fail("", "expected a JSON object, got " + PlanReader::Describe(j));
  return j;
}

// format, scenario, scenario_file and units
void ReadIdentity(const PlanReader& r, const json& j, Plan* plan) {
  const std::string format = r.String(r.Field(j, "format"), "format");
  if (format != kPlanFormat) {
    r.Fail("format", std::string("expected \"") + kPlanFormat + "\", got \"" + format + "\"");
  }
  plan->scenario = r.String(r.Field(j, "scenario"), "scenario");
  if (j.contains("scenario_file"))
    plan->scenario_file = r.String(j["scenario_file"], "scenario_file");
  const std::string units = r.String(r.Field(j, "units"), "units");
  if (units == "inch") {
    plan->units = LengthUnit::kInch;
  } else if (units == "m") {
    plan->units = LengthUnit::kMeter;
  } else {
    r.Fail("units", "expected \"inch\" or \"m\", got \"" + units + "\"");
  }
}

// status, message, iterations and the final figures
void ReadSummary(const PlanReader& r, const json& j, SolverSummary* s) {
  const std::string status = r.String(r.Field(j, "status"), "status");
  bool known_status = false;
  for (SolverStatus candidate : kAllStatuses) {
    if (status == SolverStatusName(candidate)) {
      s->status = candidate;
      known_status = true;
    }
  }
  if (!known_status) {
    std::string names;
    for (SolverStatus candidate : kAllStatuses) {
      names += std::string(names.empty() ? "" : ", ") + SolverStatusName(candidate);
    }
    r.Fail("status", "expected one of " + names + ", got \"" + status + "\"");
  }
  if (j.contains("message")) s->message = r.String(j["message"], "message");
  s->iterations = r.Int(r.Field(j, "iterations"), "iterations", 0);
  s->solve_time_ms = r.Double(r.Field(j, "solve_time_ms"), "solve_time_ms");
  s->end_point_error = r.Double(r.Field(j, "end_point_error"), "end_point_error");
  s->max_violation = r.Double(r.Field(j, "max_violation"), "max_violation");
}

// state and input names, and the basis
void ReadBasis(const PlanReader& r, const json& j, Plan* plan) {
  plan->state_names = r.Strings(r.Field(j, "state_names"), "state_names");
  plan->input_names = r.Strings(r.Field(j, "input_names"), "input_names");
  const json& basis = r.Field(j, "basis");
  if (!basis.is_object()) r.Fail("basis", "expected an object, got " + PlanReader::Describe(basis));
  if (!basis.contains("type")) r.Fail("basis.type", "missing required key");
  const std::string type = r.String(basis["type"], "basis.type");
  if (type != "fourier") r.Fail("basis.type", "expected \"fourier\", got \"" + type + "\"");
  if (!basis.contains("harmonics")) r.Fail("basis.harmonics", "missing required key");
  plan->harmonics = r.Int(basis["harmonics"], "basis.harmonics", 1);
}

// m x (2 harmonics + 1) coefficients at `key` (the names and basis read)
Eigen::MatrixXd ReadCoefficients(const PlanReader& r, const json& j, const std::string& key,
                                 const Plan& plan) {
  const size_t num_terms = 2 * static_cast<size_t>(plan.harmonics) + 1;
  return r.Matrix(j, key, plan.input_names.size(), num_terms, "one per input", "2 * harmonics + 1");
}

// N x n states at `key`, one row per entry of t (t read)
Eigen::MatrixXd ReadStates(const PlanReader& r, const json& j, const std::string& key,
                           const Plan& plan) {
  return r.Matrix(j, key, static_cast<size_t>(plan.t.size()), plan.state_names.size(),
                  "one per entry of t", "one per state name");
}

// coefficients, t, states and inputs, of the shapes the names and basis give
void ReadArrays(const PlanReader& r, const json& j, Plan* plan) {
  const json& coefficients = r.Field(j, "coefficients");
  if (coefficients.is_array() && coefficients.empty()) {
    plan->coefficients.resize(0, 0);  // no solution was written
  } else {
    plan->coefficients = ReadCoefficients(r, coefficients, "coefficients", *plan);
  }
  plan->t = r.Vector(r.Field(j, "t"), "t");
  plan->states = ReadStates(r, r.Field(j, "states"), "states", *plan);
  plan->inputs = r.Matrix(r.Field(j, "inputs"), "inputs", static_cast<size_t>(plan->t.size()),
                          plan->input_names.size(), "one per entry of t", "one per input name");
}

// the solver's iterations, one object each
void ReadHistory(const PlanReader& r, const json& j, std::vector<IterationRecord>* out) {
  const json& history = r.Field(j, "history");
  if (!history.is_array()) {
    r.Fail("history", "expected an array of objects, got " + PlanReader::Describe(history));
  }
  for (size_t i = 0; i < history.size(); ++i) {
    const std::string key = "history[" + std::to_string(i) + "]";
    const json& h = history[i];
    if (!h.is_object()) r.Fail(key, "expected an object, got " + PlanReader::Describe(h));
    auto field = [&](const char* name) -> const json& {
      if (!h.contains(name)) r.Fail(key + "." + name, "missing required key");
      return h[name];
    };
    IterationRecord record;
    record.iteration = r.Int(field("iteration"), key + ".iteration", 0);
    record.end_point_error = r.Double(field("end_point_error"), key + ".end_point_error");
    record.max_violation = r.Double(field("max_violation"), key + ".max_violation");
    record.step = r.Double(field("step"), key + ".step");
    if (h.contains("residual_norm")) {
      record.residual_norm = r.Double(h["residual_norm"], key + ".residual_norm");
    }
    if (h.contains("damped")) {
      if (!h["damped"].is_boolean()) {
        r.Fail(key + ".damped", "expected true or false, got " + PlanReader::Describe(h["damped"]));
      }
      record.damped = h["damped"].get<bool>();
    }
    out->push_back(record);
  }
}

// the seed and the search (optional; older plans have neither)
void ReadSeedAndSearch(const PlanReader& r, const json& j, Plan* plan) {
  if (const auto it = j.find("seed"); it != j.end()) plan->seed = r.String(*it, "seed");
  const auto it = j.find("search");
  if (it == j.end()) return;
  if (!it->is_object()) r.Fail("search", "expected an object, got " + PlanReader::Describe(*it));
  SearchReport& sr = plan->search;
  sr.ran = true;
  if (it->contains("found")) {
    if (!(*it)["found"].is_boolean()) r.Fail("search.found", "expected true or false");
    sr.found = (*it)["found"].get<bool>();
  }
  if (it->contains("nodes")) sr.expansions = r.Int((*it)["nodes"], "search.nodes", 0);
  if (it->contains("generated")) sr.generated = r.Int((*it)["generated"], "search.generated", 0);
  if (it->contains("time_ms")) sr.time_ms = r.Double((*it)["time_ms"], "search.time_ms");
  if (it->contains("length")) sr.length = r.Double((*it)["length"], "search.length");
  if (it->contains("cusps")) sr.cusps = r.Int((*it)["cusps"], "search.cusps", 0);
  if (it->contains("message")) sr.message = r.String((*it)["message"], "search.message");
}

// parent[name] into *value when present
void ReadOptionalNumber(const PlanReader& r, const json& parent, const std::string& key,
                        const char* name, double* value) {
  if (parent.contains(name)) *value = r.Double(parent[name], key + "." + name);
}

// the cost terms at `key` (optimization.before or .after)
void ReadTerms(const PlanReader& r, const json& terms, const std::string& key, ObjectiveTerms* t) {
  if (!terms.is_object()) r.Fail(key, "expected an object, got " + PlanReader::Describe(terms));
  ReadOptionalNumber(r, terms, key, "cost", &t->cost);
  ReadOptionalNumber(r, terms, key, "length", &t->length);
  ReadOptionalNumber(r, terms, key, "trailer_length", &t->trailer_length);
  ReadOptionalNumber(r, terms, key, "cusps", &t->cusps);
  ReadOptionalNumber(r, terms, key, "cusp_sharpness", &t->cusp_sharpness);
  ReadOptionalNumber(r, terms, key, "steering_effort", &t->steering_effort);
  ReadOptionalNumber(r, terms, key, "peak_steering_rate", &t->peak_steering_rate);
}

// optimization.starts (StartsJson)
void ReadStarts(const PlanReader& r, const json& list, std::vector<OptimizeStart>* starts) {
  if (!list.is_array())
    r.Fail("optimization.starts", "expected an array, got " + PlanReader::Describe(list));
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string key = "optimization.starts[" + std::to_string(i) + "]";
    const json& e = list[i];
    if (!e.is_object()) r.Fail(key, "expected an object, got " + PlanReader::Describe(e));
    OptimizeStart st;
    if (e.contains("start")) st.start = r.String(e["start"], key + ".start");
    if (e.contains("descended")) {
      if (!e["descended"].is_boolean())
        r.Fail(key + ".descended",
               "expected true or false, got " + PlanReader::Describe(e["descended"]));
      st.descended = e["descended"].get<bool>();
    }
    if (e.contains("message")) st.message = r.String(e["message"], key + ".message");
    ReadOptionalNumber(r, e, key, "cost", &st.cost);
    if (e.contains("accepted")) st.accepted = r.Int(e["accepted"], key + ".accepted", 0);
    ReadOptionalNumber(r, e, key, "search_length", &st.search_length);
    ReadOptionalNumber(r, e, key, "time_ms", &st.time_ms);
    starts->push_back(std::move(st));
  }
}

// the optimization stage (optional): figures, cost terms and the feasible plan
void ReadOptimization(const PlanReader& r, const json& j, Plan* plan) {
  const auto it = j.find("optimization");
  if (it == j.end()) return;
  if (!it->is_object())
    r.Fail("optimization", "expected an object, got " + PlanReader::Describe(*it));
  OptimizeSummary& o = plan->optimization;
  o.ran = true;
  if (it->contains("message")) o.message = r.String((*it)["message"], "optimization.message");
  if (it->contains("iterations"))
    o.iterations = r.Int((*it)["iterations"], "optimization.iterations", 0);
  if (it->contains("accepted")) o.accepted = r.Int((*it)["accepted"], "optimization.accepted", 0);
  ReadOptionalNumber(r, *it, "optimization", "time_ms", &o.time_ms);
  for (const auto& [name, t] : {std::pair{"before", &o.before}, std::pair{"after", &o.after}}) {
    if (it->contains(name)) ReadTerms(r, (*it)[name], std::string("optimization.") + name, t);
  }
  if (it->contains("start")) o.start = r.String((*it)["start"], "optimization.start");
  if (it->contains("starts")) ReadStarts(r, (*it)["starts"], &o.starts);
  if (it->contains("feasible_coefficients")) {
    plan->feasible_coefficients = ReadCoefficients(r, (*it)["feasible_coefficients"],
                                                   "optimization.feasible_coefficients", *plan);
  }
  if (it->contains("feasible_states")) {
    plan->feasible_states =
        ReadStates(r, (*it)["feasible_states"], "optimization.feasible_states", *plan);
  }
}

}  // namespace

std::string PlanToJson(const Plan& plan) {
  std::string out;
  Emit(PlanToJsonValue(plan), 0, &out);
  out += "\n";
  return out;
}

std::string PlanToCsv(const Plan& plan) {
  CheckShapes(plan);
  std::string out = "t";
  for (const std::string& name : plan.state_names) {
    out += ',';
    AppendCsvField(name, &out);
  }
  for (const std::string& name : plan.input_names) {
    out += ',';
    AppendCsvField(name, &out);
  }
  out += '\n';
  for (Eigen::Index i = 0; i < plan.t.size(); ++i) {
    AppendCsvNumber(plan.t(i), &out);
    for (Eigen::Index j = 0; j < plan.states.cols(); ++j) {
      out += ',';
      AppendCsvNumber(plan.states(i, j), &out);
    }
    for (Eigen::Index j = 0; j < plan.inputs.cols(); ++j) {
      out += ',';
      AppendCsvNumber(plan.inputs(i, j), &out);
    }
    out += '\n';
  }
  return out;
}

void WritePlanJson(const Plan& plan, const std::string& path) {
  WriteFileAtomically(path, PlanToJson(plan));
}

void WritePlanCsv(const Plan& plan, const std::string& path) {
  WriteFileAtomically(path, PlanToCsv(plan));
}

Plan ReadPlanJson(const std::string& path) {
  const PlanReader r(path);
  const json j = ParsePlanText(ReadTextFile(path), r);
  Plan plan;
  ReadIdentity(r, j, &plan);
  ReadSummary(r, j, &plan.summary);
  ReadBasis(r, j, &plan);
  ReadArrays(r, j, &plan);
  ReadHistory(r, j, &plan.summary.history);
  ReadSeedAndSearch(r, j, &plan);
  ReadOptimization(r, j, &plan);
  CheckPlanLimits(plan, path);  // finite, and of a size the model can integrate (issue 13)
  return plan;
}

}  // namespace pathwarp
