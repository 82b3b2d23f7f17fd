// The error thrown for bad input files (scenario YAML, plan JSON).
#ifndef PATHWARP_TOOLS_INPUT_ERROR_H_
#define PATHWARP_TOOLS_INPUT_ERROR_H_

#include <stdexcept>
#include <string>

namespace pathwarp {

// A problem with an input file, reported as one line:
//   FILE: KEY: problem          e.g. "scenarios/x.yaml: vehicle.trailers[0].length:
//   FILE:LINE: KEY: problem          expected a positive number, got -3"
// `key` is the dotted path of the offending entry as written in the file
// ("planner.initial_guess[1].until"); an empty key leaves out "KEY: " (for
// problems with the whole file, such as "cannot open"). `line` is 1-based;
// 0 means unknown and leaves out ":LINE".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& key, const std::string& problem,
             int line = 0);

  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }
  int line() const { return line_; }

 private:
  std::string file_;
  std::string key_;
  std::string problem_;
  int line_ = 0;
};

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_INPUT_ERROR_H_
