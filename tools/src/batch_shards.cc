#include "pathwarp/tools/batch_shards.h"

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/text_file.h"

namespace pathwarp {
namespace {

using Json = nlohmann::ordered_json;

// a JSON value for a message: its text, cut after 40 characters
std::string Shown(const Json& v) {
  std::string text = v.dump();
  if (text.size() > 40) text = text.substr(0, 40) + "...";
  return text;
}

// typed reads: a missing or mistyped key is an InputError naming it
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}
  const Json& Get(const Json& j, const std::string& key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) Fail(where + key, "missing");
    return j[key];
  }
  bool IsNull(const Json& j, const std::string& key, const std::string& where) const {
    return Get(j, key, where).is_null();
  }
  double Double(const Json& j, const std::string& key, const std::string& where) const {
    const Json& v = Get(j, key, where);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) Fail(where + key, "expected a number or null, got " + Shown(v));
    return v.get<double>();
  }
  int Int(const Json& j, const std::string& key, const std::string& where) const {
    const Json& v = Get(j, key, where);
    if (v.is_null()) return 0;
    if (!v.is_number_integer()) Fail(where + key, "expected an integer or null, got " + Shown(v));
    return v.get<int>();
  }
  std::string String(const Json& j, const std::string& key, const std::string& where,
                     bool nullable = false) const {
    const Json& v = Get(j, key, where);
    if (nullable && v.is_null()) return "";
    if (!v.is_string()) Fail(where + key, "expected a string, got " + Shown(v));
    return v.get<std::string>();
  }
  bool Bool(const Json& j, const std::string& key, const std::string& where) const {
    const Json& v = Get(j, key, where);
    if (!v.is_boolean()) Fail(where + key, "expected true or false, got " + Shown(v));
    return v.get<bool>();
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(path_, key, what);
  }

 private:
  std::string path_;
};

}  // namespace

std::string ShardSummaryJson(const std::vector<BatchRow>& rows, const Shard& shard, int files) {
  const Json summary = Json::parse(BatchSummaryJson(rows));
  Json j;
  for (auto it = summary.begin(); it != summary.end(); ++it) {
    j[it.key()] = it.value();
    if (it.key() == "format") {
      j["shard"] = {{"index", shard.index + 1}, {"count", shard.count}, {"files", files}};
    }
  }
  return j.dump(2) + "\n";
}

BatchSummary ReadBatchSummaryJson(const std::string& path) {
  const std::string text = ReadTextFile(path);
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {
    throw InputError(path, "", std::string("malformed JSON: ") + e.what());
  }
  const Reader r(path);
  if (r.String(j, "format", "") != "pathwarp-batch/1") {
    r.Fail("format", "expected \"pathwarp-batch/1\", got " + Shown(j["format"]));
  }
  BatchSummary s;
  if (j.contains("shard")) {
    const Json& sh = j["shard"];
    const int index = r.Int(sh, "index", "shard."), count = r.Int(sh, "count", "shard.");
    s.files = r.Int(sh, "files", "shard.");
    if (count < 1 || index < 1 || index > count) r.Fail("shard", "expected 1 <= index <= count");
    s.shard = Shard{index - 1, count};
  }
  const Json& list = r.Get(j, "scenarios", "");
  if (!list.is_array()) r.Fail("scenarios", "expected a list");
  for (size_t i = 0; i < list.size(); ++i) {
    const Json& e = list[i];
    const std::string w = "scenarios[" + std::to_string(i) + "].";
    BatchRow row;
    row.file = r.String(e, "file", w);
    row.scenario = r.String(e, "scenario", w);
    row.error = r.String(e, "error", w, true);
    row.status = r.String(e, "status", w);
    row.planned = !r.IsNull(e, "iterations", w);
    row.iterations = r.Int(e, "iterations", w);
    row.solve_time_ms = r.Double(e, "solve_time_ms", w);
    row.end_point_error = r.Double(e, "end_point_error", w);
    row.max_violation = r.Double(e, "max_violation", w);
    row.replayed = r.Bool(e, "replayed", w);
    row.tracking_error_m = r.Double(e, "tracking_error_m", w);
    row.final_error_m = r.Double(e, "final_error_m", w);
    row.slip_mps = r.Double(e, "slip_mps", w);
    row.collisions = r.Int(e, "collisions", w);
    row.feasible = r.Bool(e, "feasible", w);
    row.verdict = r.String(e, "verdict", w);
    if (e.contains("cost")) {  // only when planner.objective's stage ran
      if (!e["cost"].is_object()) r.Fail(w + "cost", "expected an object {before, after}");
      row.optimized = true;
      row.cost_before = r.Double(e["cost"], "before", w + "cost.");
      row.cost_after = r.Double(e["cost"], "after", w + "cost.");
    }
    s.rows.push_back(row);
  }
  return s;
}

std::vector<BatchRow> MergeBatchSummaries(const std::vector<BatchSummary>& shards,
                                          const std::vector<std::string>& paths) {
  if (shards.empty()) throw InputError("", "", "merge: no shard outputs given");
  const BatchSummary& first = shards[0];
  std::vector<const BatchSummary*> ordered;
  for (size_t i = 0; i < shards.size(); ++i) {
    const BatchSummary& s = shards[i];
    if (!s.shard) throw InputError(paths[i], "shard", "missing: not a shard output");
    if (s.shard->count != first.shard->count || s.files != first.files) {
      throw InputError(
          paths[i], "shard",
          "differs from " + paths[0] + " (count or files): not a shard of the same run");
    }
    if (ordered.empty()) ordered.assign(first.shard->count, nullptr);
    if (ordered[s.shard->index]) {
      throw InputError(paths[i], "shard",
                       "shard " + std::to_string(s.shard->index + 1) + " given twice");
    }
    const int expected = s.shard->end(s.files) - s.shard->begin(s.files);
    if (static_cast<int>(s.rows.size()) != expected) {
      throw InputError(
          paths[i], "scenarios",
          "expected " + std::to_string(expected) + " rows, got " + std::to_string(s.rows.size()));
    }
    ordered[s.shard->index] = &s;
  }
  std::vector<BatchRow> rows;
  for (size_t k = 0; k < ordered.size(); ++k) {
    if (!ordered[k]) {
      throw InputError(paths[0], "shard",
                       "shard " + std::to_string(k + 1) + " of " + std::to_string(ordered.size()) +
                           " is missing");
    }
    rows.insert(rows.end(), ordered[k]->rows.begin(), ordered[k]->rows.end());
  }
  return rows;
}

}  // namespace pathwarp
