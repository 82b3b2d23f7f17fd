// The one convention for checking options structs (as Ceres' Solver::Options):
// `bool IsValid(std::string* error = nullptr) const` returns true when every
// field is in range; otherwise false, with one line in *error (when not null)
// naming the field, what was expected and what was found:
// "tolerance: expected a positive number, got 0".
#ifndef PATHWARP_PLANNER_IS_VALID_H_
#define PATHWARP_PLANNER_IS_VALID_H_

#include <string>
#include <utility>

namespace pathwarp {

// For IsValid's failure branches: stores `what` in *error (when not null)
// and returns false.
inline bool Invalid(std::string* error, std::string what) {
  if (error) *error = std::move(what);
  return false;
}

// The message of options.IsValid(): "" when valid.
template <class Options>
std::string ValidationError(const Options& options) {
  std::string error;
  return options.IsValid(&error) ? std::string() : error;
}

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_IS_VALID_H_
