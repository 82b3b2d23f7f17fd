// What both executables' main functions share (main.cc: pathwarp-full;
// front_end/main.cc: the light pathwarp): parsing, and the exit code and one
// line on stderr for each kind of error.
#ifndef PATHWARP_TOOLS_SRC_CLI_MAIN_H_
#define PATHWARP_TOOLS_SRC_CLI_MAIN_H_

#include <CLI/CLI.hpp>
#include <exception>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "pathwarp/output_file.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp::cli {

inline constexpr const char* kAppDescription =
    "pathwarp: path-space motion planning for cars and tractor-trailers";

// the application, with one line on stderr for usage errors
inline void ConfigureApp(CLI::App& app) {
  app.require_subcommand(1);
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "pathwarp: " + std::string(e.what()) + " (see pathwarp --help)\n";
  });
}

// Parses, runs the selected command and maps errors to exit codes.
// `sim_required`, when set, is called for a SimRequiredError (it does not
// return: the light front end replaces itself with pathwarp-full).
inline int ParseAndRun(CLI::App& app, const std::vector<Command>& commands, int argc, char** argv,
                       const std::function<void()>& sim_required = {}) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitSuccess : kExitBadInput;
  }
  try {
    for (const Command& command : commands) {
      if (command.app->parsed()) return command.run();
    }
    std::cerr << "pathwarp: no command given (see pathwarp --help)\n";
    return kExitBadInput;
  } catch (const SimRequiredError& e) {
    if (sim_required) sim_required();
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const OutputError& e) {
    std::cerr << "pathwarp: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "pathwarp: error: " << e.what() << "\n";
    return kExitInternal;
  } catch (...) {
    std::cerr << "pathwarp: error: unknown exception\n";
    return kExitInternal;
  }
}

}  // namespace pathwarp::cli

#endif  // PATHWARP_TOOLS_SRC_CLI_MAIN_H_
