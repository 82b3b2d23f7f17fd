#include "pathwarp/planner/input_limits.h"

#include <cmath>
#include <sstream>
#include <string>

#include "pathwarp/planner/format_number.h"

namespace pathwarp {
namespace {

std::string TooMany(const std::string& key, size_t value, double max, const char* what) {
  return key + ": " + FormatNumber(static_cast<double>(value)) + " " + what +
         ", more than the maximum of " + FormatNumber(max);
}

std::string TooLarge(const std::string& key, double value) {
  return key + ": " + FormatNumber(value) + " is larger in magnitude than the maximum of " +
         FormatNumber(kMaxMagnitude);
}

}  // namespace

std::string CheckScenarioLimits(const Scenario& s) {
  const PlannerSettings& p = s.planner;
  if (s.vehicle.num_trailers() > kMaxTrailers) {
    return TooMany("vehicle.trailers", s.vehicle.trailers.size(), kMaxTrailers, "trailers");
  }
  if (p.harmonics > kMaxHarmonics) {
    return "planner.harmonics: " + std::to_string(p.harmonics) + ", more than the maximum of " +
           std::to_string(kMaxHarmonics);
  }
  if (p.path_points > kMaxPathPoints) {
    return "planner.path_points: " + std::to_string(p.path_points) + ", more than the maximum of " +
           std::to_string(kMaxPathPoints);
  }
  if (p.max_iterations > kMaxIterations) {
    return "planner.max_iterations: " + std::to_string(p.max_iterations) +
           ", more than the maximum of " + std::to_string(kMaxIterations);
  }
  const double entries = static_cast<double>(std::max(p.path_points, 0)) * s.vehicle.num_states() *
                         s.vehicle.num_inputs() * (2.0 * std::max(p.harmonics, 0) + 1);
  if (entries > kMaxSensitivityEntries) {
    return "planner.path_points: path_points x states x inputs x (2 harmonics + 1) = " +
           FormatNumber(entries) + ", more than the maximum of " +
           FormatNumber(kMaxSensitivityEntries) + " (fewer path points or harmonics)";
  }
  if (s.collision_points > kMaxCollisionPoints) {
    return "collision_points: " + std::to_string(s.collision_points) +
           ", more than the maximum of " + std::to_string(kMaxCollisionPoints);
  }
  for (const auto& [key, v] : {std::pair{"start", &s.start}, std::pair{"goal", &s.goal}}) {
    for (int i = 0; i < std::min<int>(2, static_cast<int>(v->size())); ++i) {
      if (std::abs((*v)(i)) > kMaxMagnitude) {
        return TooLarge(std::string(key) + (i == 0 ? ".x" : ".y"), (*v)(i));
      }
    }
  }
  if (s.obstacles.size() > kMaxObstacles) {
    return TooMany("obstacles", s.obstacles.size(), static_cast<double>(kMaxObstacles), "polygons");
  }
  size_t total = 0;
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    const Polygon& polygon = s.obstacles[i];
    if (polygon.size() > kMaxPolygonVertices) {
      return TooMany(key, polygon.size(), static_cast<double>(kMaxPolygonVertices), "points");
    }
    total += polygon.size();
    if (total > kMaxObstacleVertices) {
      return TooMany("obstacles", total, static_cast<double>(kMaxObstacleVertices),
                     "points in all polygons (or more)");
    }
    for (size_t j = 0; j < polygon.size(); ++j) {
      const Eigen::Vector2d& q = polygon[j];
      const double m = std::max(std::abs(q.x()), std::abs(q.y()));
      if (m > kMaxMagnitude) {
        return TooLarge(key + "[" + std::to_string(j) + "]",
                        std::abs(q.x()) > std::abs(q.y()) ? q.x() : q.y());
      }
    }
  }
  return "";
}

}  // namespace pathwarp
