#include "pathwarp/planner/format_number.h"

#include <cstdio>
#include <sstream>

namespace pathwarp {

std::string FormatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string FormatNumber(double v, const char* format) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, v);
  return buffer;
}

}  // namespace pathwarp
