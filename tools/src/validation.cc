#include "pathwarp/tools/validation.h"

#ifdef PATHWARP_HAVE_SIM

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "json_number.h"
#include "pathwarp/sim/random.h"
#include "pathwarp/sim/recording.h"
#include "pathwarp/tools/atomic_file.h"
#include "pathwarp/tools/figures.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/text_file.h"

namespace pathwarp {
namespace {

using Json = nlohmann::ordered_json;

// valid ranges that normal samples are clipped to
constexpr double kMinFriction = 0.01;
constexpr double kMinScale = 0.01;
constexpr double kMinRelative = -0.9;  // radius and gain errors

double Draw(const Distribution& d, Random* rng, double min = -HUGE_VAL) {
  switch (d.kind) {
    case Distribution::Kind::kFixed:
      return d.a;
    case Distribution::Kind::kUniform:
      return rng->Uniform(d.a, d.b);
    case Distribution::Kind::kNormal:
      return std::max(min, rng->Normal(d.a, d.b));
  }
  return d.a;
}

std::vector<double> DrawEach(const std::vector<Distribution>& dists, Random* rng, double min) {
  std::vector<double> values;
  for (const Distribution& d : dists) values.push_back(Draw(d, rng, min));
  return values;
}

Json ErrorToJson(const ModelError& e) {
  Json j;
  j["friction"] = JsonNumber(e.friction);
  j["mass_scale"] = e.mass_scale;
  j["inertia_scale"] = e.inertia_scale;
  j["hitch_offset_error"] = e.hitch_offset_error;
  j["wheel_radius_error"] = e.wheel_radius_error;
  j["steering_bias_rad"] = e.steering_bias;
  j["steering_gain_error"] = e.steering_gain_error;
  j["actuator_delay_s"] = e.actuator_delay_s;
  j["start_error"] = {e.start_error[0], e.start_error[1], e.start_error[2]};
  j["feedback_position_noise"] = e.feedback_position_noise;
  j["feedback_heading_noise_rad"] = e.feedback_heading_noise;
  j["noise_seed"] = e.noise_seed;
  return j;
}

// the worst ratio value / threshold of the measured tracking and slip checks
// (the range checks are the plan's, the same in every sample)
double Score(const ReplayReport& r) {
  double score = 0;
  for (const ReplayCheck& c : r.checks) {
    const bool measured = c.name == "max_position_error" || c.name == "max_heading_error" ||
                          c.name == "final_position_error" || c.name == "final_heading_error" ||
                          c.name == "max_slip";
    if (measured && c.threshold > 0) score = std::max(score, c.value / c.threshold);
  }
  return score;
}

Json ResultToJson(const SampleResult& s) {
  Json j;
  j["index"] = s.index;
  j["seed"] = s.seed;
  j["feasible"] = s.feasible;
  j["failed"] = s.failed;
  j["score"] = JsonNumber(s.score);
  j["max_position_error_m"] = JsonNumber(s.max_position_error_m);
  j["final_position_error_m"] = JsonNumber(s.final_position_error_m);
  j["max_heading_error_deg"] = JsonNumber(s.max_heading_error_deg);
  j["max_slip_mps"] = JsonNumber(s.max_slip_mps);
  j["min_clearance_m"] = JsonNumber(s.min_clearance_m);
  j["perturbation"] = ErrorToJson(s.error);
  return j;
}

// nearest-rank percentile of sorted values
double Percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t n = sorted.size();
  size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(n)));
  rank = std::clamp<size_t>(rank, 1, n);
  return sorted[rank - 1];
}

Json Percentiles(std::vector<double> values, bool low_tail) {
  std::sort(values.begin(), values.end());
  Json j;
  j["p50"] = JsonNumber(Percentile(values, 50));
  j["p95"] = JsonNumber(Percentile(values, 95));
  j["max"] = JsonNumber(values.empty() ? std::numeric_limits<double>::quiet_NaN() : values.back());
  if (low_tail) {
    j["p5"] = JsonNumber(Percentile(values, 5));
    j["min"] =
        JsonNumber(values.empty() ? std::numeric_limits<double>::quiet_NaN() : values.front());
  }
  return j;
}

}  // namespace

ModelError SampleModelError(const ValidationSettings& v, int num_bodies, uint64_t sample_seed) {
  Random rng(sample_seed);
  ModelError e;
  if (v.friction) e.friction = Draw(*v.friction, &rng, kMinFriction);
  e.mass_scale = DrawEach(v.mass_scale, &rng, kMinScale);
  e.inertia_scale = DrawEach(v.inertia_scale, &rng, kMinScale);
  e.hitch_offset_error = DrawEach(v.hitch_offset_error, &rng, -HUGE_VAL);
  e.wheel_radius_error = DrawEach(v.wheel_radius_error, &rng, kMinRelative);
  if (v.steering_bias) e.steering_bias = Draw(*v.steering_bias, &rng);
  if (v.steering_gain_error)
    e.steering_gain_error = Draw(*v.steering_gain_error, &rng, kMinRelative);
  if (v.actuator_delay) e.actuator_delay_s = Draw(*v.actuator_delay, &rng, 0);
  if (v.start_x) e.start_error[0] = Draw(*v.start_x, &rng);
  if (v.start_y) e.start_error[1] = Draw(*v.start_y, &rng);
  if (v.start_heading) e.start_error[2] = Draw(*v.start_heading, &rng);
  e.feedback_position_noise = v.feedback_position_noise;
  e.feedback_heading_noise = v.feedback_heading_noise;
  e.noise_seed = rng.Next();
  // a distribution for every body written once applies to each one
  (void)num_bodies;
  return e;
}

ValidationRun RunValidation(const Scenario& scenario, const Plan& plan,
                            const std::string& plan_path, const ValidationOptions& options) {
  if (options.samples < 1) throw std::invalid_argument("--samples: expected >= 1");
  if (options.jobs < 1) throw std::invalid_argument("-j: expected >= 1");
  if (options.shard && (options.shard->count < 1 || options.shard->index < 0 ||
                        options.shard->index >= options.shard->count)) {
    throw std::invalid_argument("--shard: expected I/N with 1 <= I <= N");
  }
  ReplayOptions replay;
  replay.compare_open_loop = false;
  replay.record_fps = 1.0 / options.trace_interval_s;
  const Replayer replayer(scenario, plan, replay);

  ValidationRun run;
  run.plan = plan_path;
  run.scenario = scenario.name;
  run.controller = ControllerName(replayer.controller());
  run.seed = options.seed;
  run.samples = options.samples;
  run.shard = options.shard;
  run.min_success = scenario.validation.min_success;
  const Shard shard = options.shard.value_or(Shard{});
  const int begin = shard.begin(options.samples), end = shard.end(options.samples);
  run.results.resize(end - begin);
  const int num_bodies = 1 + scenario.vehicle.num_trailers();

  std::atomic<int> next{begin};
  std::mutex mutex;
  std::exception_ptr failure;
  std::vector<std::string> checks;
  const auto work = [&] {
    while (true) {
      const int i = next++;
      if (i >= end) return;
      try {
        SampleResult& s = run.results[i - begin];
        s.index = i;
        s.seed = SampleSeed(options.seed, static_cast<uint64_t>(i));
        s.error = SampleModelError(scenario.validation, num_bodies, s.seed);
        ReplayRecording recording;
        const ReplayReport r = replayer.Run(&s.error, &recording);
        s.feasible = r.feasible;
        for (const ReplayCheck* c : r.FailedChecks()) s.failed.push_back(c->name);
        for (const ReplayCheck& c : r.checks) {
          if (c.name == "max_position_error") s.max_position_error_m = c.value;
        }
        s.final_position_error_m = r.tracking.final_position_error_m;
        s.max_heading_error_deg =
            std::max(r.tracking.max_heading_error_deg, r.tracking.max_trailer_heading_error_deg);
        s.max_slip_mps = std::max(r.slip.max_lateral_mps, r.slip.max_longitudinal_mps);
        s.min_clearance_m = r.clearance.min_m;
        for (const RecordedFrame& f : recording.frames) s.trace.push_back(f.axles[0]);
        s.score = Score(r);
        std::lock_guard<std::mutex> lock(mutex);
        if (i == begin) {
          for (const ReplayCheck& c : r.checks) checks.push_back(c.name);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = end;
      }
    }
  };
  const int threads = std::min(options.jobs, std::max(1, end - begin));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  run.checks = checks;
  return run;
}

void WilsonInterval(int k, int n, double z, double* lo, double* hi) {
  if (n <= 0) {
    *lo = 0;
    *hi = 1;
    return;
  }
  const double p = static_cast<double>(k) / n, z2 = z * z;
  const double denom = 1 + z2 / n;
  const double center = (p + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / denom;
  *lo = std::max(0.0, center - half);
  *hi = std::min(1.0, center + half);
}

ValidationSummary Summarize(const ValidationRun& run) {
  ValidationSummary s;
  s.evaluated = static_cast<int>(run.results.size());
  for (const SampleResult& r : run.results) s.successes += r.feasible ? 1 : 0;
  s.success_probability = s.evaluated ? static_cast<double>(s.successes) / s.evaluated : 0;
  WilsonInterval(s.successes, s.evaluated, 1.959963984540054, &s.interval_lo, &s.interval_hi);
  s.passed = s.evaluated > 0 && s.success_probability >= run.min_success;
  return s;
}

std::string ValidationToJson(const ValidationRun& run) {
  const ValidationSummary summary = Summarize(run);
  Json j;
  j["format"] = kValidationFormat;
  j["plan"] = run.plan;
  j["scenario"] = run.scenario;
  j["controller"] = run.controller;
  j["seed"] = run.seed;
  j["samples"] = run.samples;
  if (run.shard) j["shard"] = {{"index", run.shard->index + 1}, {"count", run.shard->count}};
  j["evaluated"] = summary.evaluated;
  j["successes"] = summary.successes;
  j["min_success"] = run.min_success;
  j["success_probability"] = summary.success_probability;
  j["success_interval_95"] = {summary.interval_lo, summary.interval_hi};
  j["passed"] = summary.passed;
  j["checks"] = run.checks;

  Json failures = Json::object();
  for (const std::string& name : run.checks) failures[name] = 0;
  for (const SampleResult& r : run.results) {
    for (const std::string& name : r.failed) failures[name] = failures.value(name, 0) + 1;
  }
  j["failures"] = failures;

  std::vector<double> position, final_position, heading, slip, clearance;
  for (const SampleResult& r : run.results) {
    position.push_back(r.max_position_error_m);
    final_position.push_back(r.final_position_error_m);
    heading.push_back(r.max_heading_error_deg);
    slip.push_back(r.max_slip_mps);
    if (r.min_clearance_m) clearance.push_back(*r.min_clearance_m);
  }
  Json percentiles;
  percentiles["max_position_error_m"] = Percentiles(position, false);
  percentiles["final_position_error_m"] = Percentiles(final_position, false);
  percentiles["max_heading_error_deg"] = Percentiles(heading, false);
  percentiles["max_slip_mps"] = Percentiles(slip, false);
  percentiles["min_clearance_m"] = Percentiles(clearance, true);
  j["percentiles"] = percentiles;

  // the worst samples: failed ones first, then by score
  std::vector<const SampleResult*> order;
  for (const SampleResult& r : run.results) order.push_back(&r);
  std::sort(order.begin(), order.end(), [](const SampleResult* a, const SampleResult* b) {
    if (a->feasible != b->feasible) return !a->feasible;
    if (a->score != b->score) return a->score > b->score;
    return a->index < b->index;
  });
  Json worst = Json::array();
  for (size_t i = 0; i < order.size() && i < 5; ++i) worst.push_back(ResultToJson(*order[i]));
  j["worst"] = worst;

  Json results = Json::array();
  for (const SampleResult& r : run.results) results.push_back(ResultToJson(r));
  j["results"] = results;
  return j.dump(2) + "\n";
}

namespace {

// reading back: every missing or mistyped key is an InputError
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  const Json& Get(const Json& j, const std::string& key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) Fail(Join(where, key), "missing");
    return j[key];
  }
  double Double(const Json& j, const std::string& key, const std::string& where) const {
    const Json& v = Get(j, key, where);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) Fail(Join(where, key), "expected a number");
    return v.get<double>();
  }
  std::optional<double> Optional(const Json& j, const std::string& key,
                                 const std::string& where) const {
    const Json& v = Get(j, key, where);
    if (v.is_null()) return std::nullopt;
    return Double(j, key, where);
  }
  uint64_t Unsigned(const Json& j, const std::string& key, const std::string& where) const {
    const Json& v = Get(j, key, where);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<int64_t>() >= 0)) {
      Fail(Join(where, key), "expected an integer >= 0");
    }
    return v.get<uint64_t>();
  }
  int Int(const Json& j, const std::string& key, const std::string& where) const {
    const uint64_t v = Unsigned(j, key, where);
    if (v > static_cast<uint64_t>(std::numeric_limits<int>::max())) {
      Fail(Join(where, key), "too large");
    }
    return static_cast<int>(v);
  }
  std::string String(const Json& j, const std::string& key, const std::string& where) const {
    const Json& v = Get(j, key, where);
    if (!v.is_string()) Fail(Join(where, key), "expected a string");
    return v.get<std::string>();
  }
  bool Bool(const Json& j, const std::string& key, const std::string& where) const {
    const Json& v = Get(j, key, where);
    if (!v.is_boolean()) Fail(Join(where, key), "expected true or false");
    return v.get<bool>();
  }
  std::vector<double> Doubles(const Json& j, const std::string& key,
                              const std::string& where) const {
    const Json& v = Get(j, key, where);
    if (!v.is_array()) Fail(Join(where, key), "expected a list of numbers");
    std::vector<double> out;
    for (const Json& x : v) {
      if (!x.is_number()) Fail(Join(where, key), "expected a list of numbers");
      out.push_back(x.get<double>());
    }
    return out;
  }
  std::vector<std::string> Strings(const Json& j, const std::string& key,
                                   const std::string& where) const {
    const Json& v = Get(j, key, where);
    if (!v.is_array()) Fail(Join(where, key), "expected a list of strings");
    std::vector<std::string> out;
    for (const Json& x : v) {
      if (!x.is_string()) Fail(Join(where, key), "expected a list of strings");
      out.push_back(x.get<std::string>());
    }
    return out;
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const {
    throw InputError(path_, key, problem);
  }
  static std::string Join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

 private:
  std::string path_;
};

}  // namespace

ValidationRun ReadValidationJson(const std::string& path) {
  const std::string text = ReadTextFile(path);
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError(path, "", std::string("malformed JSON: ") + e.what());
  }
  const Reader in(path);
  if (!j.is_object()) in.Fail("", "expected a JSON object");
  if (in.String(j, "format", "") != kValidationFormat) {
    in.Fail("format", std::string("expected \"") + kValidationFormat + "\"");
  }
  ValidationRun run;
  run.plan = in.String(j, "plan", "");
  run.scenario = in.String(j, "scenario", "");
  run.controller = in.String(j, "controller", "");
  run.seed = in.Unsigned(j, "seed", "");
  run.samples = in.Int(j, "samples", "");
  run.min_success = in.Double(j, "min_success", "");
  run.checks = in.Strings(j, "checks", "");
  if (j.contains("shard")) {
    Shard shard;
    shard.index = in.Int(j["shard"], "index", "shard") - 1;
    shard.count = in.Int(j["shard"], "count", "shard");
    if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
      in.Fail("shard", "expected 1 <= index <= count");
    }
    run.shard = shard;
  }
  const Json& results = in.Get(j, "results", "");
  if (!results.is_array()) in.Fail("results", "expected a list");
  for (size_t i = 0; i < results.size(); ++i) {
    const Json& r = results[i];
    const std::string w = "results[" + std::to_string(i) + "]";
    SampleResult s;
    s.index = in.Int(r, "index", w);
    s.seed = in.Unsigned(r, "seed", w);
    s.feasible = in.Bool(r, "feasible", w);
    s.failed = in.Strings(r, "failed", w);
    s.score = in.Double(r, "score", w);
    s.max_position_error_m = in.Double(r, "max_position_error_m", w);
    s.final_position_error_m = in.Double(r, "final_position_error_m", w);
    s.max_heading_error_deg = in.Double(r, "max_heading_error_deg", w);
    s.max_slip_mps = in.Double(r, "max_slip_mps", w);
    s.min_clearance_m = in.Optional(r, "min_clearance_m", w);
    const Json& p = in.Get(r, "perturbation", w);
    const std::string pw = w + ".perturbation";
    s.error.friction = in.Optional(p, "friction", pw);
    s.error.mass_scale = in.Doubles(p, "mass_scale", pw);
    s.error.inertia_scale = in.Doubles(p, "inertia_scale", pw);
    s.error.hitch_offset_error = in.Doubles(p, "hitch_offset_error", pw);
    s.error.wheel_radius_error = in.Doubles(p, "wheel_radius_error", pw);
    s.error.steering_bias = in.Double(p, "steering_bias_rad", pw);
    s.error.steering_gain_error = in.Double(p, "steering_gain_error", pw);
    s.error.actuator_delay_s = in.Double(p, "actuator_delay_s", pw);
    const std::vector<double> start = in.Doubles(p, "start_error", pw);
    if (start.size() != 3) in.Fail(pw + ".start_error", "expected 3 numbers");
    s.error.start_error = Eigen::Vector3d(start[0], start[1], start[2]);
    s.error.feedback_position_noise = in.Double(p, "feedback_position_noise", pw);
    s.error.feedback_heading_noise = in.Double(p, "feedback_heading_noise_rad", pw);
    s.error.noise_seed = in.Unsigned(p, "noise_seed", pw);
    run.results.push_back(std::move(s));
  }
  return run;
}

ValidationRun MergeValidationRuns(const std::vector<ValidationRun>& shards,
                                  const std::vector<std::string>& paths) {
  if (shards.empty()) throw InputError("", "", "merge: no shard outputs given");
  const ValidationRun& first = shards[0];
  ValidationRun merged = first;
  merged.shard.reset();
  merged.results.clear();
  std::vector<char> seen;
  for (size_t i = 0; i < shards.size(); ++i) {
    const ValidationRun& s = shards[i];
    const std::string& path = paths[i];
    const auto differs = [&](const std::string& key, const std::string& what) {
      throw InputError(path, key,
                       "differs from " + paths[0] + " (" + what + "): not a shard of the same run");
    };
    if (!s.shard) throw InputError(path, "shard", "missing: not a shard output");
    if (s.plan != first.plan) differs("plan", s.plan + " vs " + first.plan);
    if (s.scenario != first.scenario) differs("scenario", s.scenario + " vs " + first.scenario);
    if (s.controller != first.controller) differs("controller", s.controller);
    if (s.seed != first.seed) {
      differs("seed", std::to_string(s.seed) + " vs " + std::to_string(first.seed));
    }
    if (s.samples != first.samples) {
      differs("samples", std::to_string(s.samples) + " vs " + std::to_string(first.samples));
    }
    if (s.min_success != first.min_success) differs("min_success", "");
    // an empty shard (more shards than samples) has no check names
    if (!s.checks.empty() && !first.checks.empty() && s.checks != first.checks) {
      differs("checks", "");
    }
    if (merged.checks.empty()) merged.checks = s.checks;
    if (s.shard->count != first.shard->count) {
      differs("shard.count",
              std::to_string(s.shard->count) + " vs " + std::to_string(first.shard->count));
    }
    if (seen.empty()) seen.assign(first.shard->count, 0);
    if (seen[s.shard->index]) {
      throw InputError(path, "shard",
                       "shard " + std::to_string(s.shard->index + 1) + " given twice");
    }
    seen[s.shard->index] = 1;
    const int begin = s.shard->begin(s.samples), end = s.shard->end(s.samples);
    if (static_cast<int>(s.results.size()) != end - begin) {
      throw InputError(path, "results",
                       "expected " + std::to_string(end - begin) + " samples, got " +
                           std::to_string(s.results.size()));
    }
    for (int k = 0; k < end - begin; ++k) {
      if (s.results[k].index != begin + k) {
        throw InputError(path, "results[" + std::to_string(k) + "].index",
                         "expected " + std::to_string(begin + k));
      }
    }
  }
  for (size_t k = 0; k < seen.size(); ++k) {
    if (!seen[k]) {
      throw InputError(
          paths[0], "shard",
          "shard " + std::to_string(k + 1) + " of " + std::to_string(seen.size()) + " is missing");
    }
  }
  std::vector<const ValidationRun*> ordered(seen.size());
  for (const ValidationRun& s : shards) ordered[s.shard->index] = &s;
  for (const ValidationRun* s : ordered) {
    merged.results.insert(merged.results.end(), s->results.begin(), s->results.end());
  }
  return merged;
}

void WriteTracesCsv(const ValidationRun& run, const std::string& path) {
  std::string text = "sample,x_m,y_m\n";
  char line[96];
  for (const SampleResult& r : run.results) {
    for (const Eigen::Vector2d& q : r.trace) {
      std::snprintf(line, sizeof(line), "%d,%.17g,%.17g\n", r.index, q.x(), q.y());
      text += line;
    }
  }
  WriteFileAtomically(path, text);
}

void ReadTracesCsv(const std::string& path, ValidationRun* run) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return;
  const std::string text = ReadTextFile(path);
  std::map<int, SampleResult*> by_index;
  for (SampleResult& r : run->results) by_index[r.index] = &r;
  size_t start = text.find('\n');
  int line_number = 1;
  while (start != std::string::npos && start + 1 < text.size()) {
    const size_t end = text.find('\n', start + 1);
    const std::string line =
        text.substr(start + 1, end == std::string::npos ? end : end - start - 1);
    ++line_number;
    start = end;
    if (line.empty()) continue;
    int index = 0;
    double x = 0, y = 0;
    if (std::sscanf(line.c_str(), "%d,%lf,%lf", &index, &x, &y) != 3) {
      throw InputError(path, "",
                       "line " + std::to_string(line_number) + ": expected sample,x_m,y_m");
    }
    const auto it = by_index.find(index);
    if (it != by_index.end()) it->second->trace.emplace_back(x, y);
  }
}

void WriteValidationFigures(const Scenario& scenario, const Plan& plan, const ValidationRun& run,
                            const std::string& dir) {
  const ValidationSummary summary = Summarize(run);
  char subtitle[200];
  std::snprintf(subtitle, sizeof(subtitle),
                "%d samples, seed %llu: success %.3g (95 %% interval %.3g .. %.3g)",
                summary.evaluated, static_cast<unsigned long long>(run.seed),
                summary.success_probability, summary.interval_lo, summary.interval_hi);
  const SimulationSettings& sim = scenario.simulation;
  std::vector<HistogramPanel> panels(3);
  panels[0].x_label = "max position error (mm)";
  panels[0].threshold = 1e3 * sim.max_position_error;
  panels[1].x_label = "max slip (mm/s)";
  panels[1].threshold = 1e3 * sim.max_slip;
  panels[2].x_label = "min clearance (mm)";
  for (const SampleResult& r : run.results) {
    panels[0].values.push_back(1e3 * r.max_position_error_m);
    panels[1].values.push_back(1e3 * r.max_slip_mps);
    if (r.min_clearance_m) panels[2].values.push_back(1e3 * *r.min_clearance_m);
  }
  if (panels[2].values.empty()) panels.pop_back();
  const RenderedFigure histograms =
      RenderHistogramsFigure(run.scenario + ": validation", subtitle, panels);

  const double mpu = MetersPerUnit(scenario.units);
  std::vector<std::vector<Eigen::Vector2d>> traces;
  std::vector<bool> feasible;
  for (const SampleResult& r : run.results) {
    std::vector<Eigen::Vector2d> t;
    for (const Eigen::Vector2d& q : r.trace) t.push_back(q / mpu);
    traces.push_back(std::move(t));
    feasible.push_back(r.feasible);
  }
  const RenderedFigure overlay = RenderTracesFigure(scenario, plan, traces, feasible, subtitle);
  const std::filesystem::path base(dir);
  WriteFileAtomically((base / "validation_histograms.svg").string(), histograms.svg);
  WriteFileAtomically((base / "validation_histograms.png").string(), histograms.png);
  WriteFileAtomically((base / "validation_traces.svg").string(), overlay.svg);
  WriteFileAtomically((base / "validation_traces.png").string(), overlay.png);
}

}  // namespace pathwarp

#endif  // PATHWARP_HAVE_SIM
