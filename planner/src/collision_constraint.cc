#include "pathwarp/planner/collision_constraint.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pathwarp {

CollisionConstraint::CollisionConstraint(const TractorTrailerModel& model, const ContourMap& map,
                                         std::vector<BodyPoint> points,
                                         std::vector<BodyRectangle> rects,
                                         std::vector<Eigen::Vector2d> obstacle_vertices,
                                         double weight, double margin, double penalty_scale)
    : model_(&model),
      map_(&map),
      points_(std::move(points)),
      rects_(std::move(rects)),
      vertices_(std::move(obstacle_vertices)),
      weight_(weight),
      margin_(margin),
      penalty_scale_(penalty_scale) {
  if (!(penalty_scale > 0)) throw std::invalid_argument("CollisionConstraint: scale must be > 0");
  if (static_cast<int>(rects_.size()) != model.num_bodies()) {
    throw std::invalid_argument("CollisionConstraint: one rectangle per body expected");
  }
  if (!(margin >= 0)) throw std::invalid_argument("CollisionConstraint: margin must be >= 0");
}

std::string CollisionConstraint::RowName(int row) const {
  const int np = static_cast<int>(points_.size());
  if (row < np) return "collision_point" + std::to_string(row);
  return "collision_corners_body" + std::to_string(row - np);
}

void CollisionConstraint::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                   Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> dc_dx,
                                   bool jacobian) const {
  const int n = model_->num_states();
  Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxStates> dq(2, n);
  // every body's heading sine and cosine, once for all points and bodies
  TractorTrailerModel::BodyFrames frames;
  model_->Frames(x, &frames);
  // body points against the contour map
  for (size_t i = 0; i < points_.size(); ++i) {
    Eigen::Vector2d q, grad;
    if (jacobian) {
      BodyPointPosition(*model_, frames, points_[i], x, &q, dq);
      c[i] = map_->Cost(q, &grad) - margin_;
      dc_dx.row(i) = grad.transpose() * dq;
    } else {
      BodyPointPosition(*model_, frames, points_[i], x, &q);
      c[i] = map_->Cost(q) - margin_;
    }
  }
  // obstacle vertices against the body rectangles
  for (size_t b = 0; b < rects_.size(); ++b) {
    const int row = static_cast<int>(points_.size() + b);
    const BodyRectangle& r = rects_[b];
    Eigen::Vector2d p;
    double th = 0;
    model_->BodyPose(frames, x, static_cast<int>(b), &p, &th);
    const double ct = frames.e[b].x(), st = frames.e[b].y();
    double best = -std::numeric_limits<double>::infinity();
    int best_v = -1, best_side = -1;
    for (size_t v = 0; v < vertices_.size(); ++v) {
      const Eigen::Vector2d d = vertices_[v] - p;
      const double a = ct * d.x() + st * d.y();   // along the body
      const double s = -st * d.x() + ct * d.y();  // to the left
      // inward distances to the rear, front, right and left sides
      const double sides[4] = {a - r.rear, r.front - a, r.half_width + s, r.half_width - s};
      int k = 0;
      for (int j = 1; j < 4; ++j) k = sides[j] < sides[k] ? j : k;
      if (sides[k] > best) {
        best = sides[k];
        best_v = static_cast<int>(v);
        best_side = k;
      }
    }
    if (best_v < 0) {
      c[row] = -std::numeric_limits<double>::infinity();
      if (jacobian) dc_dx.row(row).setZero();
      continue;
    }
    c[row] = best;
    if (jacobian) {
      // d/dx of the active side distance of the deepest vertex: it depends on
      // the body's axle position p(x) and heading th(x)
      model_->BodyPoseJacobian(frames, static_cast<int>(b), dq);
      const auto& Jp = dq;
      const Eigen::Vector2d d = vertices_[best_v] - p;
      // a = e . d, s = n . d with e = (ct, st), n = (-st, ct)
      const Eigen::Vector2d e(ct, st), nn(-st, ct);
      const double da_dth = nn.dot(d), ds_dth = -e.dot(d);
      Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxStates> g(1, n);
      double sign_a = 0, sign_s = 0;
      switch (best_side) {
        case 0:
          sign_a = 1;
          break;
        case 1:
          sign_a = -1;
          break;
        case 2:
          sign_s = 1;
          break;
        default:
          sign_s = -1;
          break;
      }
      // da/dx = -e^T dp/dx + da/dth dth/dx, likewise for s
      g = -(sign_a * e + sign_s * nn).transpose() * Jp;
      g(model_->heading_index(static_cast<int>(b))) += sign_a * da_dth + sign_s * ds_dth;
      dc_dx.row(row) = g;
    }
  }
}

}  // namespace pathwarp
