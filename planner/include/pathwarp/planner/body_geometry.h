// The rectangles of the vehicle's bodies (INTERFACES.md section 3) in each
// body's frame and in the world, and points spread around their outlines.
#ifndef PATHWARP_PLANNER_BODY_GEOMETRY_H_
#define PATHWARP_PLANNER_BODY_GEOMETRY_H_

#include <Eigen/Core>
#include <vector>

#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

// A body's rectangle in its own frame: origin at the axle midpoint, +x along
// the body's heading. rear < 0 < front for the usual layouts.
struct BodyRectangle {
  double rear = 0;   // x of the rear edge (-rear_overhang)
  double front = 0;  // x of the front edge
  double half_width = 0;
};

// One per body: the tractor, then the trailers in order.
std::vector<BodyRectangle> BodyRectangles(const VehicleGeometry& vehicle);

// A point fixed on a body: body index and coordinates in the body frame.
struct BodyPoint {
  int body = 0;
  Eigen::Vector2d p_B = Eigen::Vector2d::Zero();
};

// `count` points spread evenly (by arc length) around the outlines of all
// bodies together, every corner included when count allows: each body gets
// a share proportional to its perimeter, at least its 4 corners when count
// >= 4 per body.
std::vector<BodyPoint> OutlinePoints(const std::vector<BodyRectangle>& rects, int count);

// World position of a body point at state x; dq_dx (2 x n, preallocated) when
// not null.
void BodyPointPosition(const TractorTrailerModel& model, const BodyPoint& point,
                       const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Vector2d* q_W,
                       Eigen::Matrix<double, 2, Eigen::Dynamic>* dq_dx = nullptr);
// The same with dq_dx (2 x n) into any buffer; allocates nothing.
void BodyPointPosition(const TractorTrailerModel& model, const BodyPoint& point,
                       const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Vector2d* q_W,
                       Eigen::Ref<Eigen::Matrix2Xd> dq_dx);
// The same from x's frames (TractorTrailerModel::Frames), computed once for
// all the points of one state: the same values, no sine or cosine here.
void BodyPointPosition(const TractorTrailerModel& model,
                       const TractorTrailerModel::BodyFrames& frames, const BodyPoint& point,
                       const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Vector2d* q_W);
void BodyPointPosition(const TractorTrailerModel& model,
                       const TractorTrailerModel::BodyFrames& frames, const BodyPoint& point,
                       const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Vector2d* q_W,
                       Eigen::Ref<Eigen::Matrix2Xd> dq_dx);

// The four world corners of body `body` at state x, counter-clockwise.
Polygon BodyOutline(const TractorTrailerModel& model, const BodyRectangle& rect,
                    const Eigen::Ref<const Eigen::VectorXd>& x, int body);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_BODY_GEOMETRY_H_
