// The constants and small functions every layer needs, defined once: pi,
// degree conversion and the wrap of an angle difference. Number formatting
// for messages is in format_number.h.
#ifndef PATHWARP_PLANNER_MATH_UTIL_H_
#define PATHWARP_PLANNER_MATH_UTIL_H_

#include <cmath>
#include <numbers>

namespace pathwarp {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2 * std::numbers::pi;
inline constexpr double kDegPerRad = 180 / std::numbers::pi;  // degrees = radians * kDegPerRad
inline constexpr double kRadPerDeg = std::numbers::pi / 180;  // radians = degrees * kRadPerDeg

// `a` wrapped to [-pi, pi] (std::remainder: an odd multiple of pi keeps its
// sign, so -pi stays -pi). An angle already within [-pi, pi] is returned as
// it is, which is exactly what std::remainder returns for it (the quotient
// rounds to 0, ties to even), without its cost.
inline double WrapAngle(double a) { return a >= -kPi && a <= kPi ? a : std::remainder(a, kTwoPi); }

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_MATH_UTIL_H_
