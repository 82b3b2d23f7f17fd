// pathwarp replay PLAN.json [-o DIR] [--controller tracking|open-loop] [--timestep S]
//                 [--scenario FILE] [--video FILE.mp4] [--camera top|chase] [--size WxH] [--fps N]
//                 [--snapshot S ...] [--sample SEED]
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "commands.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_io.h"
#include "pathwarp/tools/scenario_loader.h"
#ifdef PATHWARP_HAVE_SIM
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/model_error.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/recording.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/sim/replay_video.h"
#include "pathwarp/tools/report_io.h"
#include "pathwarp/tools/validation.h"
#endif

namespace pathwarp::cli {
namespace {

struct ReplayCliOptions {
  std::string plan;
  std::string output_dir;  // empty: beside the plan
  std::string controller;  // empty: the scenario's
  std::optional<double> timestep;
  std::string scenario;  // empty: the plan's scenario_file
  bool open_loop_comparison = true;
  std::string video;
  std::string camera = "top";
  std::string size = "640x480";
  int fps = 30;
  std::vector<double> snapshots;  // s: PNG stills beside the video
  // a validation sample's seed (validation.json results[].seed): replay the
  // vehicle with that sample's model error
  std::optional<uint64_t> sample;
};

// the scenario the plan names, or the one given with --scenario
Scenario LoadPlanScenario(const ReplayCliOptions& options, const Plan& plan) {
  if (!options.scenario.empty()) return LoadScenario(options.scenario);
  if (plan.scenario_file.empty()) {
    throw InputError(options.plan, "scenario_file",
                     "missing: the plan does not name its scenario file (give --scenario FILE)");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(plan.scenario_file, ec)) {
    throw InputError(
        options.plan, "scenario_file",
        "cannot read the scenario file '" + plan.scenario_file + "' (give --scenario FILE)");
  }
  return LoadScenario(plan.scenario_file);
}

#ifdef PATHWARP_HAVE_SIM
void PrintSummary(const Scenario& scenario, const ReplayReport& r, const std::string& path) {
  std::cout << scenario.name << " (" << r.controller << ", "
            << FormatNumber(1e3 * r.timestep_s, "%.3g") << " ms step, "
            << FormatNumber(r.duration_s, "%.3g") << " s): " << r.Verdict() << "\n";
  const TrackingFigures& t = r.tracking;
  std::cout << "  rear-axle error max " << FormatNumber(1e3 * t.max_position_error_m, "%.3g")
            << " mm, final " << FormatNumber(1e3 * t.final_position_error_m, "%.3g")
            << " mm; heading error final " << FormatNumber(t.final_heading_error_deg, "%.3g")
            << " deg; slip "
            << FormatNumber(1e3 * std::max(r.slip.max_lateral_mps, r.slip.max_longitudinal_mps),
                            "%.3g")
            << " mm/s; " << r.collisions.count << " collisions; "
            << FormatNumber(r.realtime_factor, "%.0f") << "x real time\n";
  if (r.open_loop) {
    std::cout << "  open loop: rear-axle error max "
              << FormatNumber(1e3 * r.open_loop->tracking.max_position_error_m, "%.3g")
              << " mm, final "
              << FormatNumber(1e3 * r.open_loop->tracking.final_position_error_m, "%.3g")
              << " mm\n";
  }
  for (const ReplayCheck* c : r.FailedChecks()) {
    std::cout << "  failed " << c->name << ": " << FormatNumber(c->value, "%.3g") << " > "
              << FormatNumber(c->threshold, "%.3g")
              << (c->message.empty() ? "" : " (" + c->message + ")") << "\n";
  }
  std::cout << "  wrote " << path << "\n";
}

// the video's options, checked before the (long) replay
RenderOptions VideoRenderOptions(const ReplayCliOptions& options) {
  RenderOptions render;
  render.camera = options.camera;
  try {
    std::tie(render.width, render.height) = ParseImageSize(options.size);
  } catch (const std::exception& e) {
    throw InputError("--size", "", e.what());
  }
  render.fps = options.fps;
  render.snapshot_times_s = options.snapshots;
  if (std::string error; !render.IsValid(&error)) throw InputError("--video", "", error);
  return render;
}

ReplayOptions ReplayOptionsOf(const ReplayCliOptions& options) {
  ReplayOptions replay;
  if (!options.controller.empty()) {  // parsed here, at the edge
    Controller controller;
    if (!ParseController(options.controller, &controller)) {
      throw InputError("--controller", "",
                       "expected tracking or open-loop, got \"" + options.controller + "\"");
    }
    replay.controller = controller;
  }
  replay.timestep = options.timestep;
  replay.compare_open_loop = options.open_loop_comparison;
  replay.record_fps = options.fps;
  return replay;
}

// the video of the vehicle as simulated (a sample's hitch offsets and wheel radii)
void WriteVideo(const ReplayCliOptions& options, const Scenario& scenario, const ModelError* error,
                const ReplayRecording& recording, const RenderOptions& render) {
  Scenario model_scenario = scenario;
  if (options.timestep) model_scenario.simulation.timestep = *options.timestep;
  std::vector<int> headings;
  for (int b = 0; b <= scenario.vehicle.num_trailers(); ++b) headings.push_back(3 + b);
  const MjModelPtr model =
      error ? LoadModelFromString(BuildMjcf(SimulatedScenario(model_scenario, *error),
                                            SimulatedStart(model_scenario, headings, *error)),
                                  {}, nullptr)
            : LoadModelFromString(BuildMjcf(model_scenario), {}, nullptr);
  try {
    RenderReplayVideo(model.get(), recording, render, options.video);
  } catch (const std::invalid_argument& e) {
    throw InputError(options.video, "", e.what());
  }
  std::cout << "  wrote " << options.video << "\n";
}
#endif

int RunReplay(const ReplayCliOptions& options) {
  const Plan plan = ReadPlanJson(options.plan);
  const Scenario scenario = LoadPlanScenario(options, plan);
  const std::string scenario_file =
      options.scenario.empty() ? plan.scenario_file : options.scenario;
#ifndef PATHWARP_HAVE_SIM
  return WithoutSim("replay");
#else
  const bool video = !options.video.empty();
  const RenderOptions render = video ? VideoRenderOptions(options) : RenderOptions{};
  const ReplayOptions replay = ReplayOptionsOf(options);
  // a validation sample: its model error drawn from the scenario's validation block
  std::optional<ModelError> error;
  if (options.sample) {
    error =
        SampleModelError(scenario.validation, 1 + scenario.vehicle.num_trailers(), *options.sample);
  }
  ReplayRecording recording;
  ReplayReport report;
  try {
    report = Replayer(scenario, plan, replay)
                 .Run(error ? &*error : nullptr, video ? &recording : nullptr);
  } catch (const std::invalid_argument& e) {
    throw InputError(options.plan, "", e.what());
  }

  const std::filesystem::path plan_dir = std::filesystem::path(options.plan).parent_path();
  std::filesystem::path dir = plan_dir.empty() ? std::filesystem::path(".") : plan_dir;
  if (!options.output_dir.empty()) dir = options.output_dir;
  const std::string path = (dir / "report.json").string();
  WriteReportJson(report, options.plan, path, scenario_file);
  if (options.sample) std::cout << "validation sample " << *options.sample << ":\n";
  PrintSummary(scenario, report, path);
  if (video) WriteVideo(options, scenario, error ? &*error : nullptr, recording, render);
  return report.feasible ? kExitSuccess : kExitInfeasible;
#endif
}

}  // namespace

Command AddReplayCommand(CLI::App& app) {
  auto options = std::make_shared<ReplayCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "replay", "Replay a plan in MuJoCo; write DIR/report.json (exit 2 when infeasible)");
  sub->add_option("plan", options->plan, "Plan file (plan.json)")->required();
  sub->add_option("-o,--output", options->output_dir, "Output folder (default: beside the plan)");
  sub->add_option("--controller", options->controller,
                  "tracking (feed-forward + LQR) or open-loop (default: the scenario's, tracking)")
      ->check(CLI::IsMember({"tracking", "open-loop"}));
  sub->add_option("--timestep", options->timestep,
                  "Simulator step in s (default: the scenario's simulation.timestep)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--scenario", options->scenario,
                  "Scenario file (default: the plan's scenario_file); replays the plan in this "
                  "scenario's world");
  sub->add_flag("!--no-open-loop", options->open_loop_comparison,
                "Skip the open-loop comparison replay");
  sub->add_option("--video", options->video, "Also render the replay into this MP4 file");
  sub->add_option("--camera", options->camera, "Video camera: top or chase (default: top)")
      ->check(CLI::IsMember({"top", "chase"}));
  sub->add_option("--size", options->size, "Video size WxH (default: 640x480)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            const auto x = text.find('x');
            if (x == std::string::npos || x == 0 || x + 1 >= text.size() ||
                text.find_first_not_of("0123456789x") != std::string::npos ||
                text.find('x', x + 1) != std::string::npos) {
              return "expected WxH with positive integers, e.g. 1280x720, got \"" + text + "\"";
            }
            if (std::stoi(text.substr(0, x)) <= 0 || std::stoi(text.substr(x + 1)) <= 0) {
              return "expected positive width and height, got \"" + text + "\"";
            }
            return "";
          },
          "WxH"));
  sub->add_option("--fps", options->fps, "Video frame rate (default: 30)")
      ->check(CLI::Range(1, 240));
  sub->add_option("--snapshot", options->snapshots,
                  "PNG still at this replay time in s, beside the video (repeatable); the final "
                  "frame is always written as <video>_final.png");
  sub->add_option("--sample", options->sample,
                  "Replay one validation sample: its seed from validation.json (results[].seed, "
                  "worst[].seed), with the scenario's validation.perturbations")
      ->check(SeedValidator());
  return {sub, [options] { return RunReplay(*options); }};
}

}  // namespace pathwarp::cli
