// pathwarp <command> [options]: dispatches to the commands of cmd_*.cc.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "pathwarp/tools/input_error.h"

int main(int argc, char** argv) {
  namespace cli = pathwarp::cli;
  CLI::App app{"pathwarp: path-space motion planning for cars and tractor-trailers", "pathwarp"};
  app.require_subcommand(1);
  // one line on stderr for usage errors
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "pathwarp: " + std::string(e.what()) + " (see pathwarp --help)\n";
  });

  // one line per command
  const std::vector<cli::Command> commands = {
      cli::AddPlanCommand(app),
      cli::AddModelCommand(app),
      cli::AddReplayCommand(app),
      cli::AddBatchCommand(app),
      cli::AddValidateCommand(app),
      cli::AddMergeCommand(app),
      cli::AddReportCommand(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? cli::kExitSuccess : cli::kExitBadInput;
  }

  try {
    for (const cli::Command& command : commands) {
      if (command.app->parsed()) return command.run();
    }
    std::cerr << "pathwarp: no command given (see pathwarp --help)\n";
    return cli::kExitBadInput;
  } catch (const pathwarp::InputError& e) {
    std::cerr << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "pathwarp: error: " << e.what() << "\n";
    return cli::kExitInternal;
  } catch (...) {
    std::cerr << "pathwarp: error: unknown exception\n";
    return cli::kExitInternal;
  }
}
