// pathwarp._core: the C++ side of the Python module `pathwarp` (pybind11).
// The package's __init__.py wraps it; see python/pathwarp/__init__.py for
// the documented API. Planning, replay, rendering and batch runs release the
// GIL.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/recording.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/sim/replay_video.h"
#include "pathwarp/tools/atomic_file.h"
#include "pathwarp/tools/batch.h"
#include "pathwarp/tools/html_report.h"
#include "pathwarp/tools/initial_guess.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/plan_io.h"
#include "pathwarp/tools/report_io.h"
#include "pathwarp/tools/scenario_loader.h"
#include "pathwarp/tools/shard.h"
#include "pathwarp/tools/validation.h"

namespace py = pybind11;

namespace pathwarp {
namespace {

// MuJoCo's warnings go to stderr while a module function runs MuJoCo: the
// first of these objects alive installs MujocoWarningToStderr, the last restores
// the hook it found (Python threads run the functions at once, the GIL
// released), so importing the module changes no process-wide state
class MujocoWarningsToStderr {
 public:
  MujocoWarningsToStderr() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (holders_++ == 0) handler_.emplace(MujocoWarningToStderr);
  }
  ~MujocoWarningsToStderr() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (--holders_ == 0) handler_.reset();
  }
  MujocoWarningsToStderr(const MujocoWarningsToStderr&) = delete;
  MujocoWarningsToStderr& operator=(const MujocoWarningsToStderr&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int holders_ = 0;  // objects alive
  static inline std::optional<ScopedMujocoWarningHandler> handler_;
};

// the initial guess named by the scenario (from: another scenario, planned
// first; from_plan: a plan file), as the command line resolves it
std::optional<Eigen::MatrixXd> ResolveInitialGuess(const Scenario& s) {
  const InitialGuess& guess = s.planner.initial_guess;
  if (!guess.from_scenario.empty()) {
    const std::string path = InitialGuessScenarioPath(s);
    const Plan from = PlanScenarioFile(path);
    return GuessFromPlan(from, s, "the plan of " + path, "planner.initial_guess.from");
  }
  if (!guess.from_plan.empty()) {
    const std::string key = "planner.initial_guess.from_plan";
    Plan from;
    try {
      from = ReadPlanJson(guess.from_plan);
    } catch (const InputError& e) {
      throw InputError(s.source_path, key, e.what());
    }
    return GuessFromPlan(from, s, guess.from_plan, key);
  }
  return std::nullopt;
}

// seconds on CLOCK_MONOTONIC, the clock of Python's time.monotonic()
double MonotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// the plan, and the (start, end) of the section run without the GIL
std::tuple<Plan, double, double> PlanWithoutGil(const Scenario& scenario, bool optimize) {
  py::gil_scoped_release release;
  Scenario s = scenario;
  if (optimize) EnableObjective(&s.planner.objective);
  const double start = MonotonicSeconds();
  const std::optional<Eigen::MatrixXd> guess = ResolveInitialGuess(s);
  Plan plan;
  try {
    plan = PlanScenario(s, guess ? &*guess : nullptr);
  } catch (const std::invalid_argument& e) {
    throw InputError(s.source_path, "", e.what());
  }
  // name the given seed after where it came from, as the command line does
  const InitialGuess& g = s.planner.initial_guess;
  const std::string given = !g.from_scenario.empty() ? "from:" + g.from_scenario
                            : !g.from_plan.empty()   ? "from_plan:" + g.from_plan
                                                     : "given";
  if (plan.seed == "given") plan.seed = given;
  for (SeedAttempt& a : plan.attempts) {
    if (a.seed == "given") a.seed = given;
  }
  std::error_code ec;
  if (!s.source_path.empty() && std::filesystem::is_regular_file(s.source_path, ec)) {
    plan.scenario_file = std::filesystem::absolute(s.source_path).lexically_normal().string();
  }
  return {std::move(plan), start, MonotonicSeconds()};
}

// pathwarp validate: validation.json's text; with `output`, the files of the
// command line there (validation.json, validation_traces.csv, figures)
std::string ValidateToJson(const Plan& plan, const Scenario& scenario, const std::string& plan_path,
                           std::optional<int> samples, std::optional<int64_t> seed, int jobs,
                           const std::string& shard, const std::string& output, bool figures) {
  const std::string name = plan_path.empty() ? "<plan>" : plan_path;
  // the command line's ranges (tools/src/cmd_validate.cc)
  if (samples && (*samples < 1 || *samples > 100000000)) {
    throw InputError("samples", "",
                     "expected an integer from 1 to 100000000, got " + std::to_string(*samples));
  }
  if (seed && *seed < 0) {
    throw InputError("seed", "", "expected an integer >= 0, got " + std::to_string(*seed));
  }
  if (jobs < 1 || jobs > 1024) {
    throw InputError("jobs", "", "expected an integer from 1 to 1024, got " + std::to_string(jobs));
  }
  ValidationOptions vo;
  vo.samples = samples.value_or(scenario.validation.samples);
  vo.seed = seed ? static_cast<uint64_t>(*seed) : scenario.validation.seed;
  vo.jobs = jobs;
  if (!shard.empty()) {
    try {
      vo.shard = ParseShard(shard);
    } catch (const std::invalid_argument& e) {
      throw InputError("shard", "", e.what());
    }
  }
  py::gil_scoped_release release;
  const MujocoWarningsToStderr warnings;
  ValidationRun run;
  try {
    run = RunValidation(scenario, plan, name, vo);
  } catch (const std::invalid_argument& e) {
    throw InputError(name, "", e.what());
  }
  std::string json = ValidationToJson(run);
  if (!output.empty()) {
    const std::filesystem::path dir(output);
    WriteFileAtomically((dir / "validation.json").string(), json);
    WriteTracesCsv(run, (dir / "validation_traces.csv").string());
    if (figures) WriteValidationFigures(scenario, plan, run, dir.string());
  }
  return json;
}

ReplayOptions MakeReplayOptions(const std::optional<std::string>& controller,
                                std::optional<double> timestep, bool open_loop) {
  ReplayOptions o;
  if (controller) {  // parsed here, at the edge
    Controller c;
    if (!ParseController(*controller, &c)) {
      throw std::invalid_argument("controller: expected \"tracking\" or \"open-loop\", got \"" +
                                  *controller + "\"");
    }
    o.controller = c;
  }
  o.timestep = timestep;
  o.compare_open_loop = open_loop;
  if (std::string error; !o.IsValid(&error)) throw std::invalid_argument(error);
  return o;
}

// replays (and renders when `video` is set); returns report.json's text
std::string ReplayToJson(const Plan& plan, const Scenario& scenario,
                         const std::optional<std::string>& controller,
                         std::optional<double> timestep, bool open_loop,
                         const std::string& plan_path, const std::string& video,
                         const RenderOptions* render) {
  const ReplayOptions options = MakeReplayOptions(controller, timestep, open_loop);
  if (render != nullptr) {
    if (std::string error; !render->IsValid(&error)) throw InputError(video, "", error);
  }
  py::gil_scoped_release release;
  const MujocoWarningsToStderr warnings;
  ReplayRecording recording;
  ReplayReport report;
  try {
    report = Replay(scenario, plan, options, render != nullptr ? &recording : nullptr);
  } catch (const std::invalid_argument& e) {
    throw InputError(plan_path.empty() ? "<plan>" : plan_path, "", e.what());
  }
  if (render != nullptr) {
    Scenario model_scenario = scenario;
    if (timestep) model_scenario.simulation.timestep = *timestep;
    const MjModelPtr model = LoadModelFromString(BuildMjcf(model_scenario), {}, nullptr);
    try {
      RenderReplayVideo(model.get(), recording, *render, video);
    } catch (const std::invalid_argument& e) {
      throw InputError(video, "", e.what());
    }
  }
  return ReportToJson(report, plan_path, scenario.source_path);
}

py::list History(const Plan& p) {
  py::list out;
  for (const IterationRecord& r : p.summary.history) {
    py::dict d;
    d["iteration"] = r.iteration;
    d["end_point_error"] = r.end_point_error;
    d["max_violation"] = r.max_violation;
    d["residual_norm"] = r.residual_norm;
    d["step"] = r.step;
    d["damped"] = r.damped;
    d["max_hard_violation"] = r.max_hard_violation;
    out.append(d);
  }
  return out;
}

// pathwarp batch: the summary JSON and the regressions against the baseline
std::pair<std::string, std::vector<std::string>> BatchToJson(const std::vector<std::string>& paths,
                                                             int jobs, const std::string& output,
                                                             const std::string& baseline_path,
                                                             bool report, bool optimize) {
  if (jobs < 0) throw std::invalid_argument("jobs: expected 0 or more");
  const std::vector<std::string> files = CollectScenarioFiles(paths);
  Baseline baseline;
  const bool have_baseline = !baseline_path.empty();
  if (have_baseline) baseline = ReadBaseline(baseline_path);
  std::vector<BatchRow> rows;
  std::vector<std::string> regressions;
  std::string summary;
  {
    py::gil_scoped_release release;
    const MujocoWarningsToStderr warnings;
    BatchOptions options;
    options.jobs = jobs;
    if (report) options.output_dir = output;
    if (optimize) options.adjust = OptimizeAdjustment();
    rows = RunBatch(files, options);
    summary = BatchSummaryJson(rows);
    if (have_baseline) {
      for (const Regression& r : CompareWithBaseline(baseline, rows).regressions) {
        regressions.push_back(r.ToString());
      }
    }
    if (!output.empty()) {
      const std::filesystem::path dir(output);
      WriteFileAtomically((dir / "summary.json").string(), summary);
      WriteFileAtomically((dir / "summary.csv").string(), BatchSummaryCsv(rows));
      if (report) {
        std::error_code ec;
        if (have_baseline) {
          WriteFileAtomically((dir / "baseline.json").string(), BaselineToJson(baseline));
        } else {
          std::filesystem::remove(dir / "baseline.json", ec);
        }
        WriteBatchReport(output);
      }
    }
  }
  return std::make_pair(summary, regressions);
}

void BindScenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario",
                       "A planning problem read from a scenario file (docs/scenario-format.md)")
      .def_static(
          "load", [](const std::string& path) { return LoadScenario(path); }, py::arg("path"),
          "Reads a scenario file (YAML); ValueError with the command line's message on bad input")
      .def_static(
          "_from_text",
          [](const std::string& text, const std::string& path) {
            try {
              return LoadScenarioFromText(text, path);
            } catch (const InputError& e) {
              // line numbers of generated text mean nothing to the caller
              throw InputError(e.file(), e.key(), e.problem());
            }
          },
          py::arg("text"), py::arg("path"))
      .def_readonly("name", &Scenario::name)
      .def_readonly("source_path", &Scenario::source_path)
      .def_property_readonly("units",
                             [](const Scenario& s) { return std::string(LengthUnitName(s.units)); })
      .def_property_readonly("state_names", [](const Scenario& s) { return StateNames(s.vehicle); })
      .def_property_readonly("input_names", [](const Scenario& s) { return InputNames(s.vehicle); })
      .def_property_readonly("num_trailers",
                             [](const Scenario& s) { return s.vehicle.num_trailers(); })
      .def_property_readonly(
          "start", [](const Scenario& s) { return s.start; },
          "Start state in planner order (file units, radians)")
      .def_property_readonly(
          "goal", [](const Scenario& s) { return s.goal; },
          "Goal state in planner order (file units, radians)")
      .def_property_readonly("harmonics", [](const Scenario& s) { return s.planner.harmonics; })
      .def_property_readonly("path_points", [](const Scenario& s) { return s.planner.path_points; })
      .def("__repr__", [](const Scenario& s) {
        return "<pathwarp.Scenario '" + s.name + "' (" + std::to_string(s.vehicle.num_trailers()) +
               " trailers, " + LengthUnitName(s.units) + ")>";
      });
}

void BindPlan(py::module_& m) {
  py::class_<Plan>(m, "Plan", py::dynamic_attr(), "A plan as in plan.json (INTERFACES.md 4)")
      .def_static(
          "load", [](const std::string& path) { return ReadPlanJson(path); }, py::arg("path"),
          "Reads a plan.json; ValueError with the command line's message on bad input")
      .def(
          "save", [](const Plan& p, const std::string& path) { WritePlanJson(p, path); },
          py::arg("path"), "Writes plan.json at `path` (atomically)")
      .def(
          "save_csv", [](const Plan& p, const std::string& path) { WritePlanCsv(p, path); },
          py::arg("path"), "Writes plan.csv at `path` (atomically)")
      .def("to_json", [](const Plan& p) { return PlanToJson(p); })
      .def_readonly("scenario", &Plan::scenario)
      .def_readonly("scenario_file", &Plan::scenario_file)
      .def_property_readonly("units",
                             [](const Plan& p) { return std::string(LengthUnitName(p.units)); })
      .def_readonly("state_names", &Plan::state_names)
      .def_readonly("input_names", &Plan::input_names)
      .def_readonly("harmonics", &Plan::harmonics)
      .def_property_readonly(
          "t", [](const Plan& p) { return p.t; }, "N path times in [0, 1]")
      .def_property_readonly(
          "states", [](const Plan& p) { return p.states; }, "N x n")
      .def_property_readonly(
          "inputs", [](const Plan& p) { return p.inputs; }, "N x m")
      .def_property_readonly(
          "coefficients", [](const Plan& p) { return p.coefficients; },
          "m x (2K+1): [1, cos 2 pi t, sin 2 pi t, ...] per input")
      .def_property_readonly(
          "status", [](const Plan& p) { return std::string(SolverStatusName(p.summary.status)); })
      .def_property_readonly(
          "converged", [](const Plan& p) { return p.summary.status == SolverStatus::kConverged; })
      .def_property_readonly("message", [](const Plan& p) { return p.summary.message; })
      .def_property_readonly("iterations", [](const Plan& p) { return p.summary.iterations; })
      .def_property_readonly("solve_time_ms", [](const Plan& p) { return p.summary.solve_time_ms; })
      .def_property_readonly("end_point_error",
                             [](const Plan& p) { return p.summary.end_point_error; })
      .def_property_readonly("max_violation", [](const Plan& p) { return p.summary.max_violation; })
      .def_property_readonly("history", &History, "One dict per iteration (0: initial guess)")
      .def_readonly("seed", &Plan::seed, "The seed the refinement started from (plan.json seed)")
      .def("__repr__", [](const Plan& p) {
        return "<pathwarp.Plan '" + p.scenario + "': " + SolverStatusName(p.summary.status) +
               " after " + std::to_string(p.summary.iterations) + " iterations>";
      });
}

// plan, replay, render, batch, validate and report
void BindFunctions(py::module_& m) {
  m.def("plan", &PlanWithoutGil, py::arg("scenario"), py::arg("optimize") = false);

  m.def(
      "replay",
      [](const Plan& plan, const Scenario& scenario, std::optional<std::string> controller,
         std::optional<double> timestep, bool open_loop, const std::string& plan_path) {
        return ReplayToJson(plan, scenario, controller, timestep, open_loop, plan_path, "",
                            nullptr);
      },
      py::arg("plan"), py::arg("scenario"), py::arg("controller"), py::arg("timestep"),
      py::arg("open_loop"), py::arg("plan_path"));

  m.def(
      "render",
      [](const Plan& plan, const Scenario& scenario, const std::string& video,
         const std::string& camera, std::pair<int, int> size, int fps,
         std::vector<double> snapshots, std::optional<std::string> controller,
         std::optional<double> timestep, const std::string& plan_path) {
        RenderOptions render;
        render.camera = camera;
        render.width = size.first;
        render.height = size.second;
        render.fps = fps;
        render.snapshot_times_s = std::move(snapshots);
        render.progress = ProgressMode::kNone;
        return ReplayToJson(plan, scenario, controller, timestep, false, plan_path, video, &render);
      },
      py::arg("plan"), py::arg("scenario"), py::arg("video"), py::arg("camera"), py::arg("size"),
      py::arg("fps"), py::arg("snapshots"), py::arg("controller"), py::arg("timestep"),
      py::arg("plan_path"));

  m.def("batch", &BatchToJson, py::arg("paths"), py::arg("jobs"), py::arg("output"),
        py::arg("baseline"), py::arg("report"), py::arg("optimize") = false);

  m.def("validate", &ValidateToJson, py::arg("plan"), py::arg("scenario"), py::arg("plan_path"),
        py::arg("samples"), py::arg("seed"), py::arg("jobs"), py::arg("shard"), py::arg("output"),
        py::arg("figures"));

  m.def(
      "report", [](const std::string& dir) { return WriteBatchReport(dir); }, py::arg("dir"));
}

}  // namespace
}  // namespace pathwarp

PYBIND11_MODULE(_core, m) {
  using namespace pathwarp;
  m.doc() = "pathwarp's C++ core; use the package `pathwarp`, not this module";

  // bad input: ValueError with the command line's one-line message
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  BindScenario(m);
  BindPlan(m);
  BindFunctions(m);
}
