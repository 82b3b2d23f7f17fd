// SIGINT and SIGTERM sent to running commands: they stop with exit code 130
// or 143 (a command that ran to its end would exit 0 or 2), and leave no
// temporary or half-written file; files that were complete before the signal
// stay as they were. No timing is asserted: a
// command still running 60 s after the signal is killed and fails the test.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "tools/temp_dir.h"

extern char** environ;

namespace pathwarp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kScenarios = std::string(PATHWARP_SOURCE_DIR) + "/scenarios/";

std::string Slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// pathwarp with `args`, stdout and stderr to files in `dir`; with
// `signals_blocked`, started with SIGINT and SIGTERM blocked
pid_t Start(const std::vector<std::string>& args, const fs::path& dir,
            bool signals_blocked = false) {
  std::vector<std::string> argv_strings = {std::string(PATHWARP_BINARY_DIR) + "/bin/pathwarp"};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, (dir / "stdout.txt").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, (dir / "stderr.txt").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  if (signals_blocked) {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    posix_spawnattr_setsigmask(&attributes, &set);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
  }
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0) << "cannot start " << argv[0];
  return rc == 0 ? pid : -1;
}

// waits (up to `limit`) until `ready` holds while the process still runs;
// false when it ended first or the time ran out
bool WaitWhileRunning(pid_t pid, const std::function<bool()>& ready, std::chrono::seconds limit) {
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "the command ended (status " << status << ") before the signal";
      return false;
    }
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "timed out waiting for the command to reach the point of the signal";
  return false;
}

// whether the process `pid` has a handler for `signal_number` or holds it
// blocked (/proc/PID/status: SigCgt, SigBlk), so that the signal, once sent,
// is handled and not the default action that ends the process: pathwarp
// installs its handlers at the start of main, and the front end blocks the
// signals across its exec into pathwarp-full. Until then (the dynamic loader,
// slow on a loaded machine) a signal would kill it.
bool HandlesSignal(pid_t pid, int signal_number) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  const unsigned long long bit = 1ull << (signal_number - 1);
  std::string line;
  bool handled = false;
  while (std::getline(in, line)) {
    if (line.rfind("SigCgt:", 0) == 0 || line.rfind("SigBlk:", 0) == 0) {
      handled = handled || (std::strtoull(line.c_str() + 7, nullptr, 16) & bit) != 0;
    }
  }
  return handled;
}

struct Stopped {
  int code = -1;  // exit code; -1 when ended by a signal or still running after 60 s
};

// sends `signal_number`, waits for the end (killing it after 60 s)
Stopped Signal(pid_t pid, int signal_number) {
  const auto sent = Clock::now();
  ::kill(pid, signal_number);
  Stopped s;
  for (;;) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      s.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      return s;
    }
    if (Clock::now() - sent > std::chrono::seconds(60)) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return s;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// files under `dir` whose name marks a temporary file (".tmp")
std::vector<std::string> TemporaryFiles(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->path().filename().string().find(".tmp") != std::string::npos) {
      found.push_back(it->path().string());
    }
  }
  return found;
}

// sends `signal_number` and expects exit 128 + signal, `never_written` absent
// and no temporary file left under `dir` (which holds the command's stderr)
void ExpectStoppedCleanly(pid_t pid, int signal_number, const fs::path& dir,
                          const fs::path& never_written) {
  const Stopped s = Signal(pid, signal_number);
  EXPECT_EQ(s.code, 128 + signal_number) << Slurp(dir / "stderr.txt");
  EXPECT_FALSE(fs::exists(never_written)) << never_written;
  EXPECT_TRUE(TemporaryFiles(dir).empty());
}

// plans tt-dock-free into `dir` (a second), its output in `log_dir`
void PlanFreeDock(const fs::path& log_dir, const fs::path& dir) {
  const pid_t pid = Start({"plan", kScenarios + "tt-dock-free.yaml", "-o", dir.string()}, log_dir);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << Slurp(log_dir / "stderr.txt");
}

// `pathwarp validate` of the plan in `plan_dir` with 1000 samples (minutes of
// work) into `out`, its output in `log_dir`
pid_t StartLongValidation(const fs::path& plan_dir, const fs::path& out, const fs::path& log_dir,
                          bool signals_blocked = false) {
  return Start({"validate", (plan_dir / "plan.json").string(), "--samples", "1000", "-j", "2", "-o",
                out.string()},
               log_dir, signals_blocked);
}

// a solve of seconds (about 7 s, Release build): many path points and
// harmonics, an unreachable tolerance
constexpr const char* kSlowScenario =
    "units: inch\n"
    "vehicle: {tractor: {wheelbase: 25, length: 38, width: 22}, trailers: [{hitch_offset: 8, "
    "length: 30, width: 22}]}\n"
    "start: {x: 0, y: 0, heading: 0}\n"
    "goal: {x: 200, y: 120, heading: 90}\n"
    "planner: {harmonics: 60, path_points: 3000, tolerance: 1e-14, max_iterations: 10000}\n";

TEST(Interrupt, PlanStopsOnSigintAndWritesNothing) {
  testing::TempDir tmp;
  const std::string scenario = tmp.Write("slow.yaml", kSlowScenario);
  const fs::path out = tmp.path() / "out";
  const pid_t pid = Start({"plan", scenario, "-o", out.string()}, tmp.path());
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  ASSERT_TRUE(WaitWhileRunning(
      pid, [pid] { return HandlesSignal(pid, SIGINT); }, std::chrono::seconds(30)));
  ExpectStoppedCleanly(pid, SIGINT, tmp.path(), out / "plan.json");
}

TEST(Interrupt, BatchStopsOnSigtermKeepingWhatWasComplete) {
  testing::TempDir tmp;
  // a scenario of a second and one of several
  const fs::path dir = tmp.path() / "scenarios";
  fs::create_directories(dir);
  fs::copy_file(kScenarios + "car-parallel-park.yaml", dir / "car-parallel-park.yaml");
  { std::ofstream(dir / "zz-slow.yaml") << kSlowScenario; }
  // the summary of an earlier batch: complete, it must stay as it was
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out);
  const std::string earlier = R"({"format": "pathwarp-batch/1", "earlier": true})";
  { std::ofstream(out / "summary.json") << earlier; }
  const pid_t pid = Start({"batch", dir.string(), "-j", "2", "-o", out.string()}, tmp.path());
  ASSERT_GT(pid, 0);
  // signal once the first scenario is done (the slow plan is still running)
  ASSERT_TRUE(WaitWhileRunning(
      pid, [&] { return Slurp(tmp.path() / "stderr.txt").find("[1/2]") != std::string::npos; },
      std::chrono::seconds(300)));
  const Stopped s = Signal(pid, SIGTERM);
  EXPECT_EQ(s.code, 143) << Slurp(tmp.path() / "stderr.txt");
  EXPECT_TRUE(TemporaryFiles(tmp.path()).empty());
  EXPECT_EQ(Slurp(out / "summary.json"), earlier) << "the earlier summary stays";
  EXPECT_FALSE(fs::exists(out / "summary.csv")) << "the batch did not finish";
}

TEST(Interrupt, ValidateStopsOnSigtermAndWritesNoValidation) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "plan";
  PlanFreeDock(tmp.path(), dir);
  if (HasFatalFailure()) return;
  // 1000 samples: minutes of work; signalled after a second
  const fs::path out = tmp.path() / "validation";
  const pid_t pid = StartLongValidation(dir, out, tmp.path());
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  ASSERT_TRUE(WaitWhileRunning(
      pid, [pid] { return HandlesSignal(pid, SIGTERM); }, std::chrono::seconds(30)));
  const auto sent = Clock::now();
  ExpectStoppedCleanly(pid, SIGTERM, tmp.path(), out / "validation.json");
  EXPECT_LT(Clock::now() - sent, std::chrono::seconds(10)) << "stops promptly";
}

// A signal sent while the command starts (here: before it can have a
// handler, since it starts with the signals blocked, as `pathwarp` blocks
// them across its exec into pathwarp-full) waits and is handled as soon as
// the handlers are installed: exit 143, nothing written. Were it left
// blocked, the validation would run its minutes and the test would fail
// after 60 s.
TEST(Interrupt, SignalWhileTheFullToolStartsIsHandled) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "plan";
  PlanFreeDock(tmp.path(), dir);
  if (HasFatalFailure()) return;
  const fs::path out = tmp.path() / "validation";
  const pid_t pid = StartLongValidation(dir, out, tmp.path(), /*signals_blocked=*/true);
  ASSERT_GT(pid, 0);
  ExpectStoppedCleanly(pid, SIGTERM, tmp.path(), out / "validation.json");
}

// The same for `pathwarp plan`, which the light front end runs itself.
TEST(Interrupt, SignalWhilePlanStartsIsHandled) {
  testing::TempDir tmp;
  const std::string scenario = tmp.Write("slow.yaml", kSlowScenario);
  const fs::path out = tmp.path() / "out";
  const pid_t pid = Start({"plan", scenario, "-o", out.string()}, tmp.path(),
                          /*signals_blocked=*/true);
  ASSERT_GT(pid, 0);
  ExpectStoppedCleanly(pid, SIGINT, tmp.path(), out / "plan.json");
}

TEST(Interrupt, VideoRenderStopsOnSigintAndRemovesThePartialVideo) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "plan";
  PlanFreeDock(tmp.path(), dir);
  if (HasFatalFailure()) return;
  const fs::path video = tmp.path() / "video" / "replay.mp4";
  const pid_t pid = Start({"replay", (dir / "plan.json").string(), "--no-open-loop", "--video",
                           video.string(), "--size", "1280x720"},
                          tmp.path());
  ASSERT_GT(pid, 0);
  // signal while the video is being encoded: its temporary file exists
  ASSERT_TRUE(WaitWhileRunning(
      pid, [&] { return !TemporaryFiles(video.parent_path()).empty(); },
      std::chrono::seconds(300)));
  const Stopped s = Signal(pid, SIGINT);
  EXPECT_EQ(s.code, 130) << Slurp(tmp.path() / "stderr.txt");
  EXPECT_FALSE(fs::exists(video));
  EXPECT_TRUE(TemporaryFiles(tmp.path()).empty());
  // the report, written before the video, is complete
  EXPECT_NO_THROW(std::ignore = nlohmann::json::parse(Slurp(dir / "report.json")));
}

}  // namespace
}  // namespace pathwarp
