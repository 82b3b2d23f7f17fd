#include "pathwarp/planner/format_number.h"

#include <sstream>

namespace pathwarp {

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace pathwarp
