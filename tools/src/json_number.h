// A number for the JSON outputs (plan.json, report.json, summary.json,
// baseline.json, validation.json): non-finite values are written as null,
// since JSON has no NaN or infinity. Private to the tools library.
#ifndef PATHWARP_TOOLS_SRC_JSON_NUMBER_H_
#define PATHWARP_TOOLS_SRC_JSON_NUMBER_H_

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>

namespace pathwarp {

inline nlohmann::ordered_json JsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

// an absent value as null too
inline nlohmann::ordered_json JsonNumber(const std::optional<double>& v) {
  return v ? JsonNumber(*v) : nlohmann::ordered_json(nullptr);
}

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_SRC_JSON_NUMBER_H_
