// Collision of the vehicle's bodies with obstacles as path constraints
// (Divelbiss & Wen 1997, section IV): points spread around the body outlines
// are mapped through the kinematics and looked up in the contour map; and,
// because an obstacle corner can poke into a body side between two sampled
// points, every obstacle vertex is also tested against every body rectangle.
//
// Rows (each summed over the path points by the penalty):
//  - one per body point: c = cost(q) - margin, where cost is the contour
//    map's depth-plus-margin at the point's world position q(x); the penalty
//    acts on c + margin = cost, i.e. it starts `margin` outside an obstacle;
//  - one per body: c = max over obstacle vertices v of the depth of v inside
//    the body rectangle (min over its four sides of the inward distance;
//    negative outside), back-off `margin` likewise.
// What remains uncovered at the path points: an obstacle feature narrower
// than the spacing of the body points that crosses a body edge with none of
// its vertices inside the body (a thin wall crossing a corner diagonally is
// caught by the points, a thin wall crossing mid-edge with its ends outside
// is not). The dense check (dense_check.h) measures exact rectangle-polygon
// overlap between and at the path points and reports it.
#ifndef PATHWARP_PLANNER_COLLISION_CONSTRAINT_H_
#define PATHWARP_PLANNER_COLLISION_CONSTRAINT_H_

#include <Eigen/Core>
#include <vector>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/contour_map.h"
#include "pathwarp/planner/path_constraint.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

class CollisionConstraint final : public PathConstraint {
 public:
  // `model` and `map` must outlive the constraint; `margin` is the map's
  // clearance margin (its ContourMapOptions::margin).
  CollisionConstraint(const TractorTrailerModel& model, const ContourMap& map,
                      std::vector<BodyPoint> points, std::vector<BodyRectangle> rects,
                      std::vector<Eigen::Vector2d> obstacle_vertices, double weight, double margin,
                      double penalty_scale);

  int num_rows() const override { return static_cast<int>(points_.size() + rects_.size()); }
  std::string RowName(int row) const override;
  double weight() const override { return weight_; }
  double margin() const override { return margin_; }
  double penalty_scale() const override { return penalty_scale_; }
  bool hard() const override { return true; }  // no overlap at all
  void Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> c,
                Eigen::Ref<Eigen::MatrixXd> dc_dx, bool jacobian) const override;

  const std::vector<BodyPoint>& points() const { return points_; }

 private:
  const TractorTrailerModel* model_;
  const ContourMap* map_;
  std::vector<BodyPoint> points_;
  std::vector<BodyRectangle> rects_;
  std::vector<Eigen::Vector2d> vertices_;
  double weight_;
  double margin_;
  double penalty_scale_;
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_COLLISION_CONSTRAINT_H_
