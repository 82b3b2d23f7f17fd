// One formatter for numbers in messages ("key: expected ..., got 0.25"): the
// shortest default stream form (6 significant digits), shared by the
// planner's and the tools' validators; and one for tables and summaries with
// a printf format.
#ifndef PATHWARP_PLANNER_FORMAT_NUMBER_H_
#define PATHWARP_PLANNER_FORMAT_NUMBER_H_

#include <string>

namespace pathwarp {

// v as `std::ostream << v` writes it (e.g. "0.25", "1e+300", "nan").
std::string FormatNumber(double v);

// v as printf writes it with `format`, a conversion of one double such as
// "%.3g" (e.g. "0.25", "1e+300", "nan", "-inf"); at most 63 characters.
std::string FormatNumber(double v, const char* format);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_FORMAT_NUMBER_H_
