// Reading whole input files.
#ifndef PATHWARP_TOOLS_TEXT_FILE_H_
#define PATHWARP_TOOLS_TEXT_FILE_H_

#include <string>

namespace pathwarp {

// The contents of the file at `path`. Throws InputError naming `path` and
// the reason ("cannot open: No such file or directory", "is a directory")
// when it cannot be read.
std::string ReadTextFile(const std::string& path);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_TEXT_FILE_H_
