// The subcommands of the pathwarp command-line tool. Each cmd_NAME.cc
// defines one Add*Command; main.cc registers it with one line.
#ifndef PATHWARP_TOOLS_SRC_COMMANDS_H_
#define PATHWARP_TOOLS_SRC_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <string>

#include "pathwarp/tools/plan_chain.h"

namespace pathwarp::cli {

// Exit codes (INTERFACES.md section 2).
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitBadInput = 1;    // bad usage or bad input
inline constexpr int kExitInfeasible = 2;  // not converged, or the replay found the plan infeasible
inline constexpr int kExitInternal = 3;    // anything else

// What a command that needs MuJoCo does in a build without it
// (PATHWARP_BUILD_SIM=OFF): one line on stderr naming the command, exit 3.
inline int WithoutSim(const char* command) {
  std::cerr << "pathwarp " << command << ": built without MuJoCo (PATHWARP_BUILD_SIM=OFF)\n";
  return kExitInternal;
}

// The check of a seed option (validate --seed, replay --sample): an integer
// >= 0 of at most 20 digits.
inline CLI::Validator SeedValidator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.size() > 20 ||
            text.find_first_not_of("0123456789") != std::string::npos) {
          return "expected an integer >= 0, got " + text;
        }
        return "";
      },
      "SEED");
}

// A subcommand added to the main CLI::App. After parsing, main calls `run`
// of the one whose `app` was selected. `run` returns the exit code; it may
// throw InputError (exit 1, its message on stderr) or any other exception
// (exit 3).
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// pathwarp plan SCENARIO.yaml [-o DIR] [--figures]
Command AddPlanCommand(CLI::App& app);

// pathwarp model SCENARIO.yaml [-o FILE.xml]
Command AddModelCommand(CLI::App& app);

// pathwarp replay PLAN.json [-o DIR] [--controller tracking|open-loop] [--timestep S] [--video ...]
Command AddReplayCommand(CLI::App& app);

// pathwarp batch PATH... [-j N] [-o DIR] [--baseline FILE] [--update-baseline]
Command AddBatchCommand(CLI::App& app);

// pathwarp validate PLAN.json [--samples N] [--seed S] [-j J] [-o DIR] [--shard I/N]
Command AddValidateCommand(CLI::App& app);

// pathwarp merge DIR... [-o DIR]
Command AddMergeCommand(CLI::App& app);
// pathwarp report DIR
Command AddReportCommand(CLI::App& app);

}  // namespace pathwarp::cli

#endif  // PATHWARP_TOOLS_SRC_COMMANDS_H_
