#include "pathwarp/tools/batch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/tools/initial_guess.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/scenario_loader.h"
#include "pathwarp/tools/scenario_outputs.h"
#include "pathwarp/tools/text_file.h"

namespace pathwarp {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kSummaryFormat = "pathwarp-batch/1";
constexpr const char* kBaselineFormat = "pathwarp-baseline/1";

// one spelling per file, to match `from` references to batch files
std::string Identity(const std::string& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  return ec ? fs::absolute(path).lexically_normal().string() : canonical.string();
}

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// one scenario of the batch
struct Task {
  Scenario scenario;
  bool loaded = false;
  int depends_on = -1;          // index of the `from` scenario in the batch, or -1
  std::vector<int> dependents;  // tasks waiting for this one
  Plan plan;                    // set once planned
  bool have_plan = false;
};

Plan PlanTask(const std::string& file, const Task& task, const Task* source,
              const std::string& source_file) {
  if (source == nullptr || !source->have_plan) return PlanScenarioFile(file);
  // the `from` scenario was planned in this batch: start from its plan
  const Eigen::MatrixXd guess = GuessFromPlan(
      source->plan, task.scenario, "the plan of " + source_file, "planner.initial_guess.from");
  Plan plan;
  try {
    plan = PlanScenario(task.scenario, &guess);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, "", e.what());
  }
  std::error_code ec;
  const fs::path abs = fs::absolute(file, ec);
  plan.scenario_file = ec ? file : abs.lexically_normal().string();
  return plan;
}

void FillPlanFigures(const Plan& plan, BatchRow* row) {
  const SolverSummary& s = plan.summary;
  row->planned = true;
  row->scenario = plan.scenario.empty() ? row->scenario : plan.scenario;
  row->status = SolverStatusName(s.status);
  row->iterations = s.iterations;
  row->solve_time_ms = s.solve_time_ms;
  row->end_point_error = s.end_point_error;
  row->max_violation = s.max_violation;
}

// writes a scenario's output files; a failure becomes the row's error
template <typename Write>
void WriteOutputs(BatchRow* row, Write write) {
  try {
    write();
  } catch (const std::exception& e) {
    if (row->error.empty()) row->error = std::string("output: ") + e.what();
  }
}

// plans (and replays) task i into *row; never throws
// (a task is queued only after its source has finished, through the queue's
// mutex, so the source's plan is complete and no longer written)
void RunTask(const std::vector<std::string>& files, std::vector<Task>& tasks, int i,
             const BatchOptions& options, BatchRow* row) {
  const auto start = std::chrono::steady_clock::now();
  Task& task = tasks[i];
  try {
    const Task* source = task.depends_on >= 0 ? &tasks[task.depends_on] : nullptr;
    Plan plan = PlanTask(files[i], task, source, source ? files[task.depends_on] : "");
    FillPlanFigures(plan, row);
    const std::string out =
        options.output_dir.empty() ? "" : (fs::path(options.output_dir) / row->scenario).string();
    if (!out.empty()) WriteOutputs(row, [&] { WritePlanOutputs(task.scenario, plan, out); });
#ifdef PATHWARP_HAVE_SIM
    try {
      ReplayRecording recording;
      const ReplayReport report =
          Replay(task.scenario, plan, options.replay, out.empty() ? nullptr : &recording);
      if (!out.empty()) {
        WriteOutputs(row, [&] { WriteReplayOutputs(task.scenario, report, recording, out); });
      }
      row->replayed = true;
      row->tracking_error_m = report.tracking.max_position_error_m;
      row->final_error_m = report.tracking.final_position_error_m;
      row->slip_mps = std::max(report.slip.max_lateral_mps, report.slip.max_longitudinal_mps);
      row->collisions = report.collisions.count;
      row->feasible = report.feasible;
      row->verdict = report.Verdict();
    } catch (const std::exception& e) {
      row->error = files[i] + ": replay: " + e.what();
    }
#else
    (void)options;
#endif
    task.plan = std::move(plan);
    task.have_plan = true;
  } catch (const std::exception& e) {
    row->status = "error";
    row->error = e.what();
  } catch (...) {
    row->status = "error";
    row->error = files[i] + ": unknown error";
  }
  row->wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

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

bool BatchRow::Passed() const {
  return error.empty() && status == SolverStatusName(SolverStatus::kConverged) && replayed &&
         feasible;
}

bool BatchOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (jobs < 0)
    return fail("jobs: expected 0 (hardware concurrency) or more, got " + std::to_string(jobs));
#ifdef PATHWARP_HAVE_SIM
  std::string replay_error;
  if (!replay.IsValid(&replay_error)) return fail("replay." + replay_error);
#endif
  return true;
}

std::vector<std::string> CollectScenarioFiles(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  std::set<std::string> seen;
  auto add = [&](const std::string& file) {
    if (seen.insert(Identity(file)).second) files.push_back(file);
  };
  for (const std::string& path : paths) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      std::vector<std::string> found;
      for (const fs::directory_entry& entry : fs::directory_iterator(path, ec)) {
        if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
          found.push_back(entry.path().string());
        }
      }
      if (ec) throw InputError(path, "", "cannot list the folder: " + ec.message());
      if (found.empty()) throw InputError(path, "", "no *.yaml scenario files in this folder");
      std::sort(found.begin(), found.end());
      for (const std::string& f : found) add(f);
    } else if (fs::exists(path, ec)) {
      add(path);
    } else {
      throw InputError(path, "", "no such file or folder");
    }
  }
  return files;
}

std::vector<BatchRow> RunBatch(const std::vector<std::string>& files, const BatchOptions& options) {
  std::string options_error;
  if (!options.IsValid(&options_error)) {
    throw std::invalid_argument("BatchOptions: " + options_error);
  }
  const int n = static_cast<int>(files.size());
  std::vector<BatchRow> rows(n);
  std::vector<Task> tasks(n);

  // load every file first: bad files become rows, `from` references edges
  std::map<std::string, int> index;
  for (int i = 0; i < n; ++i) index.emplace(Identity(files[i]), i);
  for (int i = 0; i < n; ++i) {
    rows[i].file = files[i];
    rows[i].scenario = fs::path(files[i]).stem().string();
    try {
      tasks[i].scenario = LoadScenario(files[i]);
      tasks[i].loaded = true;
      rows[i].scenario = tasks[i].scenario.name;
    } catch (const std::exception& e) {
      rows[i].status = "error";
      rows[i].error = e.what();
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!tasks[i].loaded || tasks[i].scenario.planner.initial_guess.from_scenario.empty()) continue;
    const auto it = index.find(Identity(InitialGuessScenarioPath(tasks[i].scenario)));
    if (it != index.end() && tasks[it->second].loaded) tasks[i].depends_on = it->second;
  }
  // a cycle of `from` references: leave it to PlanScenarioFile, which names it
  for (int i = 0; i < n; ++i) {
    int j = tasks[i].depends_on;
    for (int steps = 0; j >= 0 && j != i && steps < n; ++steps) j = tasks[j].depends_on;
    if (j == i) tasks[i].depends_on = -1;
  }
  for (int i = 0; i < n; ++i) {
    if (tasks[i].depends_on >= 0) tasks[tasks[i].depends_on].dependents.push_back(i);
  }

  // a pool of workers on a queue of ready tasks; a task becomes ready when
  // its `from` scenario has finished
  std::mutex mutex;  // queue, counters, progress callback
  std::condition_variable ready_cv;
  std::deque<int> ready;
  int pending = 0;  // tasks neither finished nor failed to load
  int done = 0;
  for (int i = 0; i < n; ++i) {
    if (!tasks[i].loaded) continue;
    ++pending;
    if (tasks[i].depends_on < 0) ready.push_back(i);
  }
  // rows that failed to load are done at once
  for (int i = 0; i < n; ++i) {
    if (tasks[i].loaded) continue;
    ++done;
    if (options.on_done) options.on_done(rows[i], done, n);
  }

  int jobs = options.jobs > 0 ? options.jobs
                              : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::max(1, std::min(jobs, std::max(1, pending)));
  auto worker = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      ready_cv.wait(lock, [&] { return !ready.empty() || pending == 0; });
      if (ready.empty()) return;
      const int i = ready.front();
      ready.pop_front();
      lock.unlock();
      RunTask(files, tasks, i, options, &rows[i]);
      lock.lock();
      --pending;
      ++done;
      for (int k : tasks[i].dependents) ready.push_back(k);
      if (options.on_done) {
        try {
          options.on_done(rows[i], done, n);
        } catch (...) {
          // progress output must not stop the batch
        }
      }
      ready_cv.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  return rows;
}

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
    s["solve_time_ms"] = r.planned ? Number(r.solve_time_ms) : Json(nullptr);
    s["end_point_error"] = r.planned ? Number(r.end_point_error) : Json(nullptr);
    s["max_violation"] = r.planned ? Number(r.max_violation) : Json(nullptr);
    s["replayed"] = r.replayed;
    s["tracking_error_m"] = r.replayed ? Number(r.tracking_error_m) : Json(nullptr);
    s["final_error_m"] = r.replayed ? Number(r.final_error_m) : Json(nullptr);
    s["slip_mps"] = r.replayed ? Number(r.slip_mps) : Json(nullptr);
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
         "tracking_error_m,final_error_m,slip_mps,collisions,feasible,verdict,passed,error\n";
  for (const BatchRow& r : rows) {
    out << field(r.file) << ',' << field(r.scenario) << ',' << field(r.status) << ','
        << (r.planned ? std::to_string(r.iterations) : "") << ','
        << number(r.planned, r.solve_time_ms) << ',' << number(r.planned, r.end_point_error) << ','
        << number(r.planned, r.max_violation) << ',' << number(r.replayed, r.tracking_error_m)
        << ',' << number(r.replayed, r.final_error_m) << ',' << number(r.replayed, r.slip_mps)
        << ',' << (r.replayed ? std::to_string(r.collisions) : "") << ','
        << (r.feasible ? "true" : "false") << ',' << field(r.verdict) << ','
        << (r.Passed() ? "true" : "false") << ',' << field(r.error) << '\n';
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

std::string Regression::ToString() const {
  std::string text =
      "regression: " + scenario + ": " + metric + ": baseline " + baseline + ", now " + current;
  if (!allowed.empty()) text += " (allowed " + allowed + ")";
  return text;
}

BaselineComparison CompareWithBaseline(const Baseline& baseline,
                                       const std::vector<BatchRow>& rows) {
  BaselineComparison out;
  const BaselineTolerances& tol = baseline.tolerances;
  const std::string converged = SolverStatusName(SolverStatus::kConverged);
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
    const BaselineEntry& b = it->second;
    auto regress = [&](const std::string& metric, const std::string& was, const std::string& now,
                       const std::string& allowed = "") {
      out.regressions.push_back({row.scenario, metric, was, now, allowed});
    };
    auto improve = [&](const std::string& metric, const std::string& was, const std::string& now) {
      out.notes.push_back("improved: " + row.scenario + ": " + metric + ": baseline " + was +
                          ", now " + now + " (--update-baseline records it)");
    };

    // status: a converged scenario must stay converged
    const std::string status = row.error.empty() ? row.status : "error";
    if (status != b.status) {
      if (b.status == converged || status == "error") {
        regress("status", b.status, status + (row.error.empty() ? "" : " (" + row.error + ")"));
      } else if (status == converged) {
        improve("status", b.status, status);
      }
    }
    // verdict (and so the failed checks' names): exactly the baseline's; a
    // better one is a change to record with --update-baseline, not a pass
    if (row.replayed && row.verdict != b.verdict) {
      std::string change;
      if (b.verdict.empty()) {
        change = " (not replayed in the baseline)";
      } else {
        const std::set<std::string> now = FailedCheckNames(row.verdict);
        const std::set<std::string> was = FailedCheckNames(b.verdict);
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
      regress("verdict", "\"" + b.verdict + "\"", "\"" + row.verdict + "\"" + change);
    } else if (!row.replayed && row.error.empty() && !b.verdict.empty()) {
      regress("verdict", "\"" + b.verdict + "\"", "not replayed");
    }
    // continuous metrics, one-sided
    double allowed = 0;
    if (row.planned) {
      if (Worse(row.iterations, b.iterations, tol.iterations, &allowed)) {
        regress("iterations", std::to_string(b.iterations), std::to_string(row.iterations),
                "<= " + FormatNumber(std::floor(allowed + 1e-9), "%.0f"));
      } else if (Better(row.iterations, b.iterations, tol.iterations)) {
        improve("iterations", std::to_string(b.iterations), std::to_string(row.iterations));
      }
    }
    // a replay that diverged (the simulation_stable check failed) has figures
    // of a vehicle off its path: the baseline records only its verdict
    const bool diverged_now = Diverged(row.verdict);
    const bool diverged_before = Diverged(b.verdict) || b.collisions < 0;
    if (row.replayed && diverged_now && diverged_before) {
      out.notes.push_back("note: " + row.scenario +
                          ": the replay diverged, as in the baseline; its tracking, slip and "
                          "collision figures are not compared");
    }
    if (row.replayed && !diverged_before) {
      struct Metric {
        const char* name;
        double now, was;
        const Tolerance& tol;
        const char* unit;
      };
      const Metric metrics[] = {
          {"tracking_error_m", row.tracking_error_m, b.tracking_error_m, tol.tracking_error_m,
           " m"},
          {"final_error_m", row.final_error_m, b.final_error_m, tol.final_error_m, " m"},
          {"slip_mps", row.slip_mps, b.slip_mps, tol.slip_mps, " m/s"},
      };
      for (const Metric& m : metrics) {
        if (Worse(m.now, m.was, m.tol, &allowed)) {
          regress(m.name, FormatNumber(m.was, "%.4g") + m.unit,
                  FormatNumber(m.now, "%.4g") + m.unit,
                  "<= " + FormatNumber(allowed, "%.4g") + m.unit);
        } else if (Better(m.now, m.was, m.tol)) {
          improve(m.name, FormatNumber(m.was, "%.4g") + m.unit,
                  FormatNumber(m.now, "%.4g") + m.unit);
        }
      }
      // the collision count: exactly the baseline's
      if (row.collisions != b.collisions) {
        regress("collisions", std::to_string(b.collisions), std::to_string(row.collisions),
                "== " + std::to_string(b.collisions));
      }
    }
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
    s["tracking_error_m"] = Number(e.tracking_error_m);
    s["final_error_m"] = Number(e.final_error_m);
    s["slip_mps"] = Number(e.slip_mps);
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
