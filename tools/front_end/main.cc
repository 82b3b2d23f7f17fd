// pathwarp <command> [options]: the light front end. `pathwarp plan` and
// `pathwarp --help` run here, linked without the MuJoCo, rendering (OSMesa),
// video (FFmpeg) and mesh (assimp) libraries, so that they start in a few
// milliseconds, nor cairo (and through it X11, fontconfig and freetype), a
// third of what remained; every other command, a plan with --figures and a
// plan whose scenario names mesh files run in pathwarp-full (beside this
// executable), which this process becomes (execv: same arguments, exit code
// and signals).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli_main.h"
#include "commands.h"
#include "pathwarp/output_file.h"
#include "pathwarp/tools/allocator.h"

namespace {

// `pathwarp-full --help`, captured at build time (gen_help.cmake)
constexpr const char* kFullHelp =
#include "full_help.inc"
    ;

[[noreturn]] void RunFull(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string full =
      ((ec ? std::filesystem::path(argv[0]) : self).parent_path() / "pathwarp-full").string();
  argv[0] = const_cast<char*>(full.c_str());
  // a SIGINT/SIGTERM from here until pathwarp-full installs its handlers
  // waits for them (exit 130/143 there) instead of killing the process
  pathwarp::BlockInterruptSignals();
  ::execv(full.c_str(), argv);
  std::cerr << "pathwarp: cannot run " << full << ": " << std::strerror(errno) << "\n";
  std::exit(pathwarp::cli::kExitInternal);
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = pathwarp::cli;
  const std::string command = argc > 1 ? argv[1] : "";
  if (argc == 2 && (command == "--help" || command == "-h")) {
    std::cout << kFullHelp;
    return cli::kExitSuccess;
  }
  if (command != "plan") RunFull(argv);
  // the figures are drawn with cairo, which this executable does not link
  // (also --figures=VALUE, which CLI11 accepts for a flag)
  for (int i = 2; i < argc; ++i) {
    if (std::strncmp(argv[i], "--figures", 9) == 0) RunFull(argv);
  }

  pathwarp::TuneAllocator();  // (pathwarp/tools/allocator.h)
  pathwarp::InstallInterruptHandlers();
  CLI::App app{cli::kAppDescription, "pathwarp"};
  cli::ConfigureApp(app);
  const std::vector<cli::Command> commands = {cli::AddPlanCommand(app)};
  return cli::ParseAndRun(app, commands, argc, argv, [argv] { RunFull(argv); });
}
