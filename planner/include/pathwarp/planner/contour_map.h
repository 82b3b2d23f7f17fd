// The obstacle "contour map" of paper section 4: a regular 2-D grid that
// stores, at every grid corner, how far the corner is inside the obstacles
// (plus a clearance margin) and the direction that leads out. Cost and
// gradient anywhere come from bilinear interpolation of the 4 corners of the
// cell that contains the point. Built once per scenario; queries are cheap,
// allocate nothing and may run in the solver's inner loops.
#ifndef PATHWARP_PLANNER_CONTOUR_MAP_H_
#define PATHWARP_PLANNER_CONTOUR_MAP_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"

namespace pathwarp {

struct ContourMapOptions {
  // Grid spacing, scenario length units; > 0.
  double resolution = 1.0;
  // Clearance, scenario length units; >= 0. The cost starts rising `margin`
  // outside the obstacles.
  double margin = 0.0;
  // The grid extends max(padding, margin + resolution) beyond the obstacles'
  // bounding box on every side (so the cost is exactly 0 on the outermost
  // ring of cells and Cost() is continuous across the grid border);
  // scenario length units, >= 0.
  double padding = 0.0;
  // Largest grid allowed (corners), a guard against a tiny resolution.
  long max_corners = 20'000'000;

  // true when every field is in range; otherwise false, with "key: expected
  // X, got Y" in *error when not null (pathwarp/planner/is_valid.h).
  bool IsValid(std::string* error = nullptr) const;
};

// Cost field c(p) = max(0, margin - d(p)) with d(p) = min over obstacles of
// SignedDistance(obstacle, p) (negative inside): 0 in free space farther than
// `margin` from every obstacle, margin on the boundary, margin + depth inside.
// It is sampled at the grid corners together with its gradient (a unit vector
// pointing away from the nearest obstacle boundary toward increasing cost:
// inside an obstacle, moving along -gradient leads out; zero where c = 0).
//
// Immutable after construction; safe to query from several threads.
class ContourMap {
 public:
  // An empty map: Cost() is 0 everywhere.
  ContourMap() = default;

  // Samples the cost of `obstacles` (valid simple polygons, scenario units,
  // either orientation; they may overlap) on the grid. Throws
  // std::invalid_argument when options.IsValid() fails ("ContourMap:
  // options: ..."), an obstacle is invalid ("ContourMap: obstacle 2: edges 0
  // and 3 intersect"), or the grid would exceed options.max_corners. No
  // obstacles gives an empty map.
  ContourMap(const std::vector<Polygon>& obstacles, const ContourMapOptions& options = {});

  // Bilinear interpolation of the corner costs of the cell that contains p
  // (scenario units). This interpolant is continuous, exact at the corners,
  // and within resolution / sqrt(2) of the true cost c(p) everywhere (c is
  // 1-Lipschitz). `gradient`, when not null, receives the exact derivative of
  // the interpolant with respect to p (dimensionless: cost and p are lengths); on a cell
  // border it is the derivative in the cell with the larger corner indices
  // (on the grid's last corner row or column: the last cell). Outside the
  // grid: cost 0 and gradient 0. Non-finite p: NaN cost and gradient. Does not
  // allocate.
  double Cost(const Eigen::Vector2d& p, Eigen::Vector2d* gradient = nullptr) const;

  // Bilinear interpolation of the stored corner gradients at p, as in the
  // paper (not the derivative of Cost(): use that for Jacobians). Not a unit
  // vector in general; 0 outside the grid, NaN for non-finite p.
  Eigen::Vector2d InterpolatedGradient(const Eigen::Vector2d& p) const;

  // Grid: nx() x ny() corners; corner (i, j) is at origin() + resolution() * (i, j),
  // 0 <= i < nx(), 0 <= j < ny(). Both are 0 for an empty map.
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  double resolution() const { return resolution_; }
  double margin() const { return margin_; }
  Eigen::Vector2d CornerPosition(int i, int j) const;
  // Sampled cost and gradient at corner (i, j); no bounds check beyond an assert.
  double CornerCost(int i, int j) const { return cost_[Index(i, j)]; }
  Eigen::Vector2d CornerGradient(int i, int j) const { return gradient_.col(Index(i, j)); }

  // Bounding box of all obstacle vertices, and of the grid (empty for an
  // empty map).
  const Eigen::AlignedBox2d& obstacle_box() const { return obstacle_box_; }
  Eigen::AlignedBox2d grid_box() const;

  // Wall-clock time the constructor spent building the map, milliseconds.
  double build_time_ms() const { return build_time_ms_; }

 private:
  int Index(int i, int j) const;

  int nx_ = 0, ny_ = 0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double resolution_ = 1.0;
  double margin_ = 0.0;
  Eigen::AlignedBox2d obstacle_box_;
  std::vector<double> cost_;   // nx * ny, index i + nx * j
  Eigen::Matrix2Xd gradient_;  // 2 x (nx * ny), same order
  double build_time_ms_ = 0.0;
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_CONTOUR_MAP_H_
