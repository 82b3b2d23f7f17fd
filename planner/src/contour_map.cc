#include "pathwarp/planner/contour_map.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/polygon.h"

namespace pathwarp {
namespace {

std::string CheckNumber(const char* key, double value, bool positive) {
  const bool ok = std::isfinite(value) && (positive ? value > 0 : value >= 0);
  if (ok) return "";
  std::ostringstream message;
  message << key << ": expected a " << (positive ? "positive" : "non-negative")
          << " finite number, got " << value;
  return message.str();
}

}  // namespace

bool ContourMapOptions::IsValid(std::string* error) const {
  std::string problem = CheckNumber("resolution", resolution, true);
  if (problem.empty()) problem = CheckNumber("margin", margin, false);
  if (problem.empty()) problem = CheckNumber("padding", padding, false);
  if (problem.empty() && max_corners < 4) {
    problem = "max_corners: expected at least 4, got " + std::to_string(max_corners);
  }
  return problem.empty() || Invalid(error, problem);
}

ContourMap::ContourMap(const std::vector<Polygon>& obstacles, const ContourMapOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (std::string problem; !options.IsValid(&problem))
    throw std::invalid_argument("ContourMap: options: " + problem);
  for (int k = 0; k < static_cast<int>(obstacles.size()); ++k) {
    const std::string invalid = ValidatePolygon(obstacles[k]);
    if (!invalid.empty()) {
      throw std::invalid_argument("ContourMap: obstacle " + std::to_string(k) + ": " + invalid);
    }
  }
  resolution_ = options.resolution;
  margin_ = options.margin;
  for (const Polygon& obstacle : obstacles) obstacle_box_.extend(BoundingBox(obstacle));

  if (!obstacles.empty()) {
    // grid: the obstacles' box plus padding, corners every `resolution`
    const double pad = std::max(options.padding, margin_ + resolution_);
    origin_ = obstacle_box_.min() - Eigen::Vector2d::Constant(pad);
    const Eigen::Vector2d extent = obstacle_box_.sizes() + Eigen::Vector2d::Constant(2 * pad);
    const double cx = std::ceil(extent.x() / resolution_) + 1;
    const double cy = std::ceil(extent.y() / resolution_) + 1;
    if (cx * cy > static_cast<double>(options.max_corners)) {
      std::ostringstream message;
      message.precision(15);  // whole numbers print without an exponent below 1e15
      message << "ContourMap: grid would have " << cx << " x " << cy
              << " corners, more than max_corners = " << options.max_corners
              << "; use a coarser resolution";
      throw std::invalid_argument(message.str());
    }
    nx_ = static_cast<int>(cx);
    ny_ = static_cast<int>(cy);
    cost_.assign(static_cast<size_t>(nx_) * ny_, 0.0);
    gradient_.setZero(2, static_cast<Eigen::Index>(nx_) * ny_);

    // per obstacle, only corners within `margin` of its box can have cost > 0
    for (const Polygon& obstacle : obstacles) {
      const Eigen::AlignedBox2d box = BoundingBox(obstacle);
      const Eigen::Vector2d lo = (box.min() - origin_).array() - margin_;
      const Eigen::Vector2d hi = (box.max() - origin_).array() + margin_;
      const int i0 = std::max(0, static_cast<int>(std::ceil(lo.x() / resolution_)));
      const int j0 = std::max(0, static_cast<int>(std::ceil(lo.y() / resolution_)));
      const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor(hi.x() / resolution_)));
      const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor(hi.y() / resolution_)));
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          Eigen::Vector2d grad_d;
          const double d =
              SignedDistanceWithGradient(obstacle, CornerPosition(i, j), nullptr, &grad_d);
          // keep the nearest (deepest) obstacle: c = margin - d
          const double c = margin_ - d;
          const int index = i + nx_ * j;
          if (c > cost_[index]) {
            cost_[index] = c;
            gradient_.col(index) = -grad_d;
          }
        }
      }
    }
  }
  build_time_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

int ContourMap::Index(int i, int j) const {
  assert(i >= 0 && i < nx_ && j >= 0 && j < ny_);
  return i + nx_ * j;
}

Eigen::Vector2d ContourMap::CornerPosition(int i, int j) const {
  return origin_ + resolution_ * Eigen::Vector2d(i, j);
}

Eigen::AlignedBox2d ContourMap::grid_box() const {
  if (nx_ == 0 || ny_ == 0) return Eigen::AlignedBox2d();
  return Eigen::AlignedBox2d(origin_, CornerPosition(nx_ - 1, ny_ - 1));
}

double ContourMap::Cost(const Eigen::Vector2d& p, Eigen::Vector2d* gradient) const {
  if (!p.allFinite()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (gradient != nullptr) gradient->setConstant(nan);
    return nan;
  }
  // grid coordinates; outside the grid the cost is 0
  const double u = (p.x() - origin_.x()) / resolution_;
  const double v = (p.y() - origin_.y()) / resolution_;
  if (nx_ < 2 || ny_ < 2 || u < 0 || v < 0 || u > nx_ - 1 || v > ny_ - 1) {
    if (gradient != nullptr) gradient->setZero();
    return 0;
  }
  // cell (i, j) and the position (fx, fy) in [0, 1]^2 inside it
  const int i = std::min(static_cast<int>(u), nx_ - 2);
  const int j = std::min(static_cast<int>(v), ny_ - 2);
  const double fx = u - i, fy = v - j;
  const int k = i + nx_ * j;
  const double c00 = cost_[k], c10 = cost_[k + 1];
  const double c01 = cost_[k + nx_], c11 = cost_[k + nx_ + 1];
  // bilinear interpolant and its exact derivative
  if (gradient != nullptr) {
    gradient->x() = ((1 - fy) * (c10 - c00) + fy * (c11 - c01)) / resolution_;
    gradient->y() = ((1 - fx) * (c01 - c00) + fx * (c11 - c10)) / resolution_;
  }
  return (1 - fy) * ((1 - fx) * c00 + fx * c10) + fy * ((1 - fx) * c01 + fx * c11);
}

Eigen::Vector2d ContourMap::InterpolatedGradient(const Eigen::Vector2d& p) const {
  if (!p.allFinite()) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  const double u = (p.x() - origin_.x()) / resolution_;
  const double v = (p.y() - origin_.y()) / resolution_;
  if (nx_ < 2 || ny_ < 2 || u < 0 || v < 0 || u > nx_ - 1 || v > ny_ - 1) {
    return Eigen::Vector2d::Zero();
  }
  const int i = std::min(static_cast<int>(u), nx_ - 2);
  const int j = std::min(static_cast<int>(v), ny_ - 2);
  const double fx = u - i, fy = v - j;
  const int k = i + nx_ * j;
  return (1 - fy) * ((1 - fx) * gradient_.col(k) + fx * gradient_.col(k + 1)) +
         fy * ((1 - fx) * gradient_.col(k + nx_) + fx * gradient_.col(k + nx_ + 1));
}

}  // namespace pathwarp
