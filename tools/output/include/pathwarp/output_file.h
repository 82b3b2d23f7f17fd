// Output files: errors writing them, and interruption (SIGINT, SIGTERM)
// without half-written files.
//
// Every output is written to a temporary file beside its target and renamed
// into place (tools/atomic_file.h, the PNG and video writers). Writers
// register the temporary file for as long as it exists; on SIGINT or SIGTERM
// the handler removes the registered files and ends the process at once with
// exit code 128 + signal (130, 143). Files already renamed into place stay:
// they are complete. A small static library of its own, used by the sim and
// tools libraries alike.
#ifndef PATHWARP_OUTPUT_FILE_H_
#define PATHWARP_OUTPUT_FILE_H_

#include <stdexcept>
#include <string>

namespace pathwarp {

// An output file that cannot be written (unwritable or missing folder, disk
// full): the user's problem, reported as one line with exit code 1.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs the SIGINT and SIGTERM handlers described above (idempotent),
// then unblocks the two signals: one that arrived while they were blocked
// (BlockInterruptSignals before an exec, or a parent that started the process
// with them blocked) is handled now, with exit code 130 or 143. Without it,
// the signals keep their default action (temporary files may then be left
// behind).
void InstallInterruptHandlers();

// Blocks SIGINT and SIGTERM in the calling thread; the mask survives execv,
// so a signal sent while the next program starts stays pending until its
// InstallInterruptHandlers instead of killing it by the default action.
void BlockInterruptSignals();

// Registers `path` as a temporary file to remove on interruption, for the
// guard's lifetime. Best effort: at most 256 files are registered at once
// (beyond that, a file is not registered); paths longer than 4095 bytes are
// not registered.
class TemporaryFileGuard {
 public:
  explicit TemporaryFileGuard(const std::string& path);
  ~TemporaryFileGuard();
  TemporaryFileGuard(const TemporaryFileGuard&) = delete;
  TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;

 private:
  int slot_ = -1;
};

// Exit code for signal `signal_number` (128 + signal_number).
constexpr int InterruptExitCode(int signal_number) { return 128 + signal_number; }

}  // namespace pathwarp

#endif  // PATHWARP_OUTPUT_FILE_H_
