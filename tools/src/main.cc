// pathwarp-full <command> [options]: every command, dispatched to the
// commands of cmd_*.cc. Users run `pathwarp` (tools/front_end/main.cc), which
// runs plan and --help itself and hands everything else to this executable.
#include <CLI/CLI.hpp>
#include <vector>

#include "cli_main.h"
#include "commands.h"
#include "pathwarp/output_file.h"
#include "pathwarp/tools/allocator.h"

int main(int argc, char** argv) {
  namespace cli = pathwarp::cli;
  pathwarp::TuneAllocator();  // repeated plans reuse pages (pathwarp/tools/allocator.h)
  // SIGINT/SIGTERM: remove temporary files, exit 130/143 (pathwarp/output_file.h)
  pathwarp::InstallInterruptHandlers();
  CLI::App app{cli::kAppDescription, "pathwarp"};
  cli::ConfigureApp(app);

  // one line per command
  const std::vector<cli::Command> commands = {
      cli::AddPlanCommand(app),   cli::AddModelCommand(app),    cli::AddReplayCommand(app),
      cli::AddBatchCommand(app),  cli::AddValidateCommand(app), cli::AddMergeCommand(app),
      cli::AddReportCommand(app),
  };
  return cli::ParseAndRun(app, commands, argc, argv);
}
