// pathwarp model SCENARIO.yaml [-o FILE.xml]
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "pathwarp/planner/scenario.h"
#ifdef PATHWARP_HAVE_SIM
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/mujoco_model.h"
#endif
#include "pathwarp/tools/atomic_file.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp::cli {
namespace {

struct ModelOptions {
  std::string scenario;
  std::string output;  // empty: out/<scenario name>/model.xml
};

int RunModel(const ModelOptions& options) {
  const Scenario scenario = LoadScenario(options.scenario);
#ifndef PATHWARP_HAVE_SIM
  return WithoutSim("model");
#else
  std::string xml;
  try {
    xml = BuildMjcf(scenario);
  } catch (const std::invalid_argument& e) {
    throw InputError(options.scenario, "", e.what());
  }

  // compile it before writing, so that a written model always loads
  std::string warning;
  const MjModelPtr model = LoadModelFromString(xml, {}, &warning);
  if (!warning.empty()) std::cerr << "pathwarp model: MuJoCo warning: " << warning << "\n";

  const std::string path =
      options.output.empty() ? (std::filesystem::path("out") / scenario.name / "model.xml").string()
                             : options.output;
  WriteFileAtomically(path, xml);
  std::cout << scenario.name << ": wrote " << path << " (" << model->nbody - 1 << " bodies, "
            << model->njnt << " joints, " << model->nu << " actuators, " << model->ngeom
            << " geoms)\n";
  return kExitSuccess;
#endif
}

}  // namespace

Command AddModelCommand(CLI::App& app) {
  auto options = std::make_shared<ModelOptions>();
  CLI::App* sub = app.add_subcommand(
      "model", "Write the MuJoCo model (MJCF) of a scenario's vehicle and obstacles, SI units");
  sub->add_option("scenario", options->scenario, "Scenario file (YAML)")->required();
  sub->add_option("-o,--output", options->output,
                  "Output file (default: out/<scenario name>/model.xml)");
  return {sub, [options] { return RunModel(*options); }};
}

}  // namespace pathwarp::cli
