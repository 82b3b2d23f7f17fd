#include "pathwarp/planner/obstacle_grid.h"

#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/polygon.h"

namespace pathwarp {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

bool ObstacleGridOptions::IsValid(std::string* error) const {
  if (!std::isfinite(resolution) || !(resolution > 0)) {
    std::ostringstream s;
    s << "resolution: expected a positive finite number, got " << resolution;
    return Invalid(error, s.str());
  }
  if (max_corners < 4)
    return Invalid(error, "max_corners: expected at least 4, got " + std::to_string(max_corners));
  return true;
}

ObstacleGrid::ObstacleGrid(const std::vector<Polygon>& obstacles, const Eigen::AlignedBox2d& region,
                           const ObstacleGridOptions& options) {
  if (std::string e; !options.IsValid(&e)) throw std::invalid_argument("ObstacleGrid: " + e);
  if (region.isEmpty() || !region.min().allFinite() || !region.max().allFinite()) {
    throw std::invalid_argument("ObstacleGrid: empty or non-finite region");
  }
  resolution_ = options.resolution;
  const Eigen::Vector2d size = region.sizes();
  const double cx = std::ceil(size.x() / resolution_) + 1,
               cy = std::ceil(size.y() / resolution_) + 1;
  if (cx * cy > static_cast<double>(options.max_corners)) {
    throw std::invalid_argument("ObstacleGrid: the grid would have more than " +
                                std::to_string(options.max_corners) + " corners");
  }
  nx_ = static_cast<int>(cx);
  ny_ = static_cast<int>(cy);
  region_ = Eigen::AlignedBox2d(region.min(),
                                region.min() + resolution_ * Eigen::Vector2d(nx_ - 1, ny_ - 1));
  has_obstacles_ = !obstacles.empty();
  distance_.assign(corners(), kInf);
  if (!has_obstacles_) return;
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const Eigen::Vector2d p = region_.min() + resolution_ * Eigen::Vector2d(i, j);
      double d = kInf;
      for (const Polygon& o : obstacles) d = std::min(d, SignedDistance(o, p));
      distance_[Index(i, j)] = d;
    }
  }
}

double ObstacleGrid::ClearanceLowerBound(const Eigen::Vector2d& p) const {
  if (nx_ < 2 || ny_ < 2) return -kInf;
  const Eigen::Vector2d g = (p - region_.min()) / resolution_;
  if (!(g.x() >= 0 && g.y() >= 0 && g.x() <= nx_ - 1 && g.y() <= ny_ - 1)) return -kInf;
  if (!has_obstacles_) return kInf;
  const int i = std::min(static_cast<int>(g.x()), nx_ - 2);
  const int j = std::min(static_cast<int>(g.y()), ny_ - 2);
  const double fx = g.x() - i, fy = g.y() - j;
  const double d =
      (1 - fx) * (1 - fy) * distance_[Index(i, j)] + fx * (1 - fy) * distance_[Index(i + 1, j)] +
      (1 - fx) * fy * distance_[Index(i, j + 1)] + fx * fy * distance_[Index(i + 1, j + 1)];
  return d - resolution_ * M_SQRT1_2;
}

void ObstacleGrid::ComputeGoalDistance(const Eigen::Vector2d& goal, double inflation) {
  goal_distance_.assign(corners(), kInf);
  const Eigen::Vector2d g = (goal - region_.min()) / resolution_;
  const int gi = static_cast<int>(std::lround(g.x())), gj = static_cast<int>(std::lround(g.y()));
  if (gi < 0 || gj < 0 || gi >= nx_ || gj >= ny_) return;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  // the goal corner is a source even when it is itself near a wall
  goal_distance_[Index(gi, gj)] =
      (goal - (region_.min() + resolution_ * Eigen::Vector2d(gi, gj))).norm();
  open.push({goal_distance_[Index(gi, gj)], Index(gi, gj)});
  constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  constexpr int kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const auto [d, idx] = open.top();
    open.pop();
    if (d > goal_distance_[idx]) continue;
    const int i = idx % nx_, j = idx / nx_;
    for (int k = 0; k < 8; ++k) {
      const int a = i + kDi[k], b = j + kDj[k];
      if (a < 0 || b < 0 || a >= nx_ || b >= ny_) continue;
      const int n = Index(a, b);
      if (distance_[n] < inflation) continue;
      const double nd = d + resolution_ * (k < 4 ? 1.0 : M_SQRT2);
      if (nd < goal_distance_[n]) {
        goal_distance_[n] = nd;
        open.push({nd, n});
      }
    }
  }
}

double ObstacleGrid::GoalDistance(const Eigen::Vector2d& p) const {
  if (goal_distance_.empty()) return 0;
  const Eigen::Vector2d g = (p - region_.min()) / resolution_;
  if (!(g.x() >= 0 && g.y() >= 0 && g.x() <= nx_ - 1 && g.y() <= ny_ - 1)) return kInf;
  const int i = static_cast<int>(std::lround(g.x())), j = static_cast<int>(std::lround(g.y()));
  const double d = goal_distance_[Index(i, j)];
  if (d < kInf) return d;
  // near a wall: the best reachable corner of the cell around p
  const int i0 = std::min(static_cast<int>(g.x()), nx_ - 2);
  const int j0 = std::min(static_cast<int>(g.y()), ny_ - 2);
  double best = kInf;
  for (int a = i0; a <= i0 + 1; ++a)
    for (int b = j0; b <= j0 + 1; ++b) best = std::min(best, goal_distance_[Index(a, b)]);
  return best < kInf ? best + resolution_ * M_SQRT2 : kInf;
}

}  // namespace pathwarp
