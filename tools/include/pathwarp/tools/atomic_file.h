// Writing output files so that readers never see a half-written file.
#ifndef PATHWARP_TOOLS_ATOMIC_FILE_H_
#define PATHWARP_TOOLS_ATOMIC_FILE_H_

#include <string>

namespace pathwarp {

// Replaces the file at `path` with `contents` atomically: writes
// "<path>.tmp.<pid>.<n>" in the same directory, flushes it to disk and renames
// it over `path`. Creates missing parent directories. On failure throws
// OutputError (pathwarp/output_file.h, a std::runtime_error) naming `path`
// and the reason; the temporary file is
// removed and an existing file at `path` is left untouched. Safe to call from
// several threads at once (for different or equal paths). The temporary file
// is registered for removal on SIGINT/SIGTERM (InstallInterruptHandlers).
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_ATOMIC_FILE_H_
