// One formatter for numbers in messages ("key: expected ..., got 0.25"): the
// shortest default stream form (6 significant digits), shared by the
// planner's and the tools' validators.
#ifndef PATHWARP_PLANNER_FORMAT_NUMBER_H_
#define PATHWARP_PLANNER_FORMAT_NUMBER_H_

#include <string>

namespace pathwarp {

// v as `std::ostream << v` writes it (e.g. "0.25", "1e+300", "nan").
std::string FormatNumber(double v);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_FORMAT_NUMBER_H_
