// A regular 2-D grid over the region of a search, sampling the exact signed
// distance to the obstacles at its corners, and (on demand) the shortest
// 8-connected grid distance from every corner to a goal point around the
// obstacles. The global search (hybrid_astar.h) uses the first to accept body
// poses quickly (a body whose circumscribed circle clears the obstacles) and
// the second as the obstacle-aware part of its heuristic.
#ifndef PATHWARP_PLANNER_OBSTACLE_GRID_H_
#define PATHWARP_PLANNER_OBSTACLE_GRID_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"

namespace pathwarp {

struct ObstacleGridOptions {
  double resolution = 1.0;       // grid spacing, scenario length units, > 0
  long max_corners = 4'000'000;  // guard against a tiny resolution

  // true when every field is in range; otherwise false, with "key: expected
  // X, got Y" in *error when not null (pathwarp/planner/is_valid.h).
  bool IsValid(std::string* error = nullptr) const;
};

class ObstacleGrid {
 public:
  ObstacleGrid() = default;

  // Samples the signed distance to `obstacles` (valid simple polygons; may be
  // empty) on the corners of a grid covering `region`. Throws
  // std::invalid_argument for invalid options, an empty region or a grid
  // larger than options.max_corners. Allocates.
  ObstacleGrid(const std::vector<Polygon>& obstacles, const Eigen::AlignedBox2d& region,
               const ObstacleGridOptions& options);

  // Lower bound on the distance from p to the nearest obstacle (negative
  // inside one): the bilinear interpolant of the corner distances minus its
  // worst-case error (resolution / sqrt 2, the distance being 1-Lipschitz).
  // Points outside the grid get -infinity (outside the search region). No
  // obstacles: +infinity inside the region. Allocates nothing.
  double ClearanceLowerBound(const Eigen::Vector2d& p) const;

  // Computes the 8-connected shortest path distance over the grid corners
  // from `goal` to every corner whose distance to the obstacles is at least
  // `inflation` (others are walls). Allocates.
  void ComputeGoalDistance(const Eigen::Vector2d& goal, double inflation);

  // The grid distance to the goal from the corner nearest p (from the nearest
  // reachable corner of p's cell plus one diagonal, when that one is a
  // wall); +infinity when unreachable or outside the grid; 0 before
  // ComputeGoalDistance. Allocates nothing.
  double GoalDistance(const Eigen::Vector2d& p) const;

  const Eigen::AlignedBox2d& region() const { return region_; }
  double resolution() const { return resolution_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  long corners() const { return static_cast<long>(nx_) * ny_; }

 private:
  int Index(int i, int j) const { return i + nx_ * j; }

  int nx_ = 0, ny_ = 0;
  double resolution_ = 1;
  Eigen::AlignedBox2d region_;
  bool has_obstacles_ = false;
  std::vector<double> distance_;       // signed distance at each corner
  std::vector<double> goal_distance_;  // empty until ComputeGoalDistance
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_OBSTACLE_GRID_H_
