#include "pathwarp/sim/clearance_monitor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "pathwarp/planner/polygon.h"

namespace pathwarp {

ClearanceMonitor::ClearanceMonitor(const ReplayContext& context)
    : c_(context), outline_(4), min_(std::numeric_limits<double>::infinity()) {
  const double mpu = c_.layout->meters_per_unit;
  rects_ = BodyRectangles(c_.scenario->vehicle);
  for (BodyRectangle& r : rects_) {
    r.rear *= mpu;
    r.front *= mpu;
    r.half_width *= mpu;
  }
  for (const Polygon& p : c_.scenario->obstacles) {
    Polygon si;
    for (const Eigen::Vector2d& v : p) si.push_back(mpu * v);
    boxes_.push_back(BoundingBox(si));
    obstacles_.push_back(std::move(si));
  }
}

void ClearanceMonitor::Measure(const ReplayStep& step) {
  if (obstacles_.empty()) return;
  const mjData* d = step.d;
  const ReplayIds& ids = *c_.ids;
  for (size_t b = 0; b < rects_.size(); ++b) {
    // the body's corners, counter-clockwise
    const BodyRectangle& r = rects_[b];
    const Eigen::Vector2d p(d->site_xpos[3 * ids.axle_sites[b]],
                            d->site_xpos[3 * ids.axle_sites[b] + 1]);
    const double heading = (*step.heading)[b];
    const Eigen::Vector2d ex(std::cos(heading), std::sin(heading)), ey(-ex.y(), ex.x());
    outline_[0] = p + r.rear * ex - r.half_width * ey;
    outline_[1] = p + r.front * ex - r.half_width * ey;
    outline_[2] = p + r.front * ex + r.half_width * ey;
    outline_[3] = p + r.rear * ex + r.half_width * ey;
    Eigen::AlignedBox2d box;
    for (const Eigen::Vector2d& q : outline_) box.extend(q);
    for (size_t o = 0; o < obstacles_.size(); ++o) {
      // no closer than the bounding boxes: skip what cannot beat the minimum
      if (box.exteriorDistance(boxes_[o]) >= min_) continue;
      double dist = std::numeric_limits<double>::infinity();
      if (PolygonsIntersect(outline_, obstacles_[o])) {
        dist = 0;
      } else {
        for (const Eigen::Vector2d& q : outline_) {
          dist = std::min(dist, std::abs(SignedDistance(obstacles_[o], q)));
        }
        for (const Eigen::Vector2d& q : obstacles_[o]) {
          dist = std::min(dist, std::abs(SignedDistance(outline_, q)));
        }
      }
      if (dist < min_) {
        min_ = dist;
        f_.min_m = dist;
        f_.body = b == 0 ? "tractor" : "trailer" + std::to_string(b);
        f_.obstacle = static_cast<int>(o);
        f_.time_s = step.t;
      }
    }
  }
}

void ClearanceMonitor::Report(const ReplayStep&, ReplayReport* report) { report->clearance = f_; }

}  // namespace pathwarp
