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
#include <map>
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

// one spelling per file, to match `from` references to batch files
std::string Identity(const std::string& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  return ec ? fs::absolute(path).lexically_normal().string() : canonical.string();
}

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
              const std::string& source_file, const BatchOptions& options) {
  if (source == nullptr) return PlanScenarioFile(file, nullptr, options.adjust);
  if (!source->have_plan) {
    throw InputError(
        file, "planner.initial_guess.from",
        "the scenario it starts from, " + source_file + ", failed in this batch (see its row)");
  }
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
  row->optimized = plan.optimization.ran;
  row->cost_before = plan.optimization.before.cost;
  row->cost_after = plan.optimization.after.cost;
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
    Plan plan = PlanTask(files[i], task, source, source ? files[task.depends_on] : "", options);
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

// loads every file first: bad files become rows with an error
void LoadTasks(const std::vector<std::string>& files, const BatchOptions& options,
               std::vector<Task>* tasks, std::vector<BatchRow>* rows) {
  for (size_t i = 0; i < files.size(); ++i) {
    BatchRow& row = (*rows)[i];
    row.file = files[i];
    row.scenario = fs::path(files[i]).stem().string();
    try {
      Scenario& scenario = (*tasks)[i].scenario;
      scenario = LoadScenario(files[i]);
      if (options.adjust) {
        options.adjust(&scenario);
        if (std::string e = ValidateScenario(scenario); !e.empty())
          throw InputError(files[i], "", e);
      }
      (*tasks)[i].loaded = true;
      row.scenario = (*tasks)[i].scenario.name;
    } catch (const std::exception& e) {
      row.status = "error";
      row.error = e.what();
    }
  }
}

// `from` references to files of the batch become edges between the tasks
void LinkTasks(const std::vector<std::string>& files, std::vector<Task>* tasks_io) {
  std::vector<Task>& tasks = *tasks_io;
  const int n = static_cast<int>(files.size());
  std::map<std::string, int> index;
  for (int i = 0; i < n; ++i) index.emplace(Identity(files[i]), i);
  for (int i = 0; i < n; ++i) {
    if (!tasks[i].loaded || tasks[i].scenario.planner.initial_guess.from_scenario.empty()) continue;
    const auto it = index.find(Identity(InitialGuessScenarioPath(tasks[i].scenario)));
    if (it != index.end()) tasks[i].depends_on = it->second;  // failed to load: an error later
  }
  // a cycle of `from` references: leave it to PlanScenarioFile, which names
  // it (every task on the cycle found first, then unlinked)
  std::vector<bool> on_cycle(n, false);
  for (int i = 0; i < n; ++i) {
    int j = tasks[i].depends_on;
    for (int steps = 0; j >= 0 && j != i && steps < n; ++steps) j = tasks[j].depends_on;
    on_cycle[i] = j == i;
  }
  for (int i = 0; i < n; ++i) {
    if (on_cycle[i]) tasks[i].depends_on = -1;
  }
  for (int i = 0; i < n; ++i) {
    if (tasks[i].depends_on >= 0) tasks[tasks[i].depends_on].dependents.push_back(i);
  }
}

// runs the loaded tasks on a pool of workers on a queue of ready tasks; a
// task becomes ready when its `from` scenario has finished
void RunTasks(const std::vector<std::string>& files, const BatchOptions& options,
              std::vector<Task>* tasks_io, std::vector<BatchRow>* rows_io) {
  std::vector<Task>& tasks = *tasks_io;
  std::vector<BatchRow>& rows = *rows_io;
  const int n = static_cast<int>(files.size());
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
  // rows that failed to load are done at once; their dependents are ready
  // (to report that their source failed)
  for (int i = 0; i < n; ++i) {
    if (tasks[i].loaded) continue;
    ++done;
    for (int k : tasks[i].dependents) ready.push_back(k);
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
}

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
  LoadTasks(files, options, &tasks, &rows);
  LinkTasks(files, &tasks);
  RunTasks(files, options, &tasks, &rows);
  return rows;
}

}  // namespace pathwarp
