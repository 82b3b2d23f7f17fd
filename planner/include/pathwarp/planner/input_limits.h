// Maxima on the size of a planning problem (docs/scenario-format.md,
// "Limits"). Inputs that are legal in form but absurd in size are rejected
// before any allocation that grows with them, with one message naming the key
// and the maximum.
#ifndef PATHWARP_PLANNER_INPUT_LIMITS_H_
#define PATHWARP_PLANNER_INPUT_LIMITS_H_

#include <cstddef>
#include <string>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

inline constexpr int kMaxHarmonics = 100;               // planner.harmonics (K)
inline constexpr int kMaxPathPoints = 5000;             // planner.path_points
inline constexpr int kMaxIterations = 10000;            // planner.max_iterations
inline constexpr int kMaxTrailers = kMaxStates - 4;     // vehicle.trailers (28)
inline constexpr int kMaxCollisionPoints = 1000;        // collision_points
inline constexpr size_t kMaxObstacles = 10000;          // obstacles (incl. a mesh's footprint)
inline constexpr size_t kMaxPolygonVertices = 10000;    // points of one obstacle
inline constexpr size_t kMaxObstacleVertices = 100000;  // points of all obstacles
// path points x states x Fourier coefficients (inputs x (2K + 1)): the
// sensitivities the planner keeps (8 bytes each: at most 400 MB)
inline constexpr double kMaxSensitivityEntries = 5e7;
// |coordinate| of start, goal and obstacle points, and |Fourier coefficient|
// of a plan, in file units (1e6 inch = 25 km)
inline constexpr double kMaxMagnitude = 1e6;

// The first limit `scenario` exceeds as "key: problem" (as ValidateScenario),
// or an empty string.
std::string CheckScenarioLimits(const Scenario& scenario);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_INPUT_LIMITS_H_
