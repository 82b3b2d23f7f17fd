// Reading whole input files.
#ifndef PATHWARP_TOOLS_TEXT_FILE_H_
#define PATHWARP_TOOLS_TEXT_FILE_H_

#include <cstddef>
#include <string>

namespace pathwarp {

// Largest input file read (scenario YAML, plan and baseline JSON): 64 MiB.
inline constexpr size_t kMaxTextFileBytes = size_t{64} << 20;

// The contents of the file at `path`. Throws InputError naming `path` and
// the reason ("cannot open: No such file or directory", "is a directory",
// "larger than the maximum of 64 MiB") when it cannot be read.
std::string ReadTextFile(const std::string& path, size_t max_bytes = kMaxTextFileBytes);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_TEXT_FILE_H_
