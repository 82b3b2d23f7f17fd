#include "pathwarp/tools/input_error.h"

#include <string>

namespace pathwarp {
namespace {

std::string FormatInputError(const std::string& file, const std::string& key,
                             const std::string& problem, int line) {
  std::string message = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    message += ':';
    message += std::to_string(line);
  }
  message += ": ";
  if (!key.empty()) message += key + ": ";
  message += problem;
  // keep the message on one line
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return message;
}

}  // namespace

InputError::InputError(const std::string& file, const std::string& key, const std::string& problem,
                       int line)
    : std::runtime_error(FormatInputError(file, key, problem, line)),
      file_(file),
      key_(key),
      problem_(problem),
      line_(line > 0 ? line : 0) {}

}  // namespace pathwarp
