#include "pathwarp/sim/wheel_commands.h"

#include <cmath>
#include <vector>

namespace pathwarp {
namespace {}  // namespace

TractorTrailerModel SiModel(const VehicleLayout& layout) {
  std::vector<TractorTrailerModel::Trailer> trailers;
  for (const BodyLayout& b : layout.trailers) {
    trailers.push_back({b.hitch_offset, b.wheelbase, b.steerable});
  }
  return TractorTrailerModel(layout.tractor.wheelbase, trailers);
}

WheelCommandMap::WheelCommandMap(const VehicleLayout& layout)
    : layout_(&layout), model_(SiModel(layout)) {
  const auto add = [this, &layout](const BodyLayout& b, int body) {
    for (const WheelLayout& w : b.wheels) {
      wheels_.push_back({&w, body, w.radius - layout.wheel_sink});
    }
  };
  add(layout.tractor, 0);
  for (size_t k = 0; k < layout.trailers.size(); ++k)
    add(layout.trailers[k], static_cast<int>(k) + 1);
}

WheelCommandData WheelCommandMap::CreateData() const {
  WheelCommandData d;
  d.motion = BodyMotionWork(model_);
  return d;
}

void WheelCommandMap::Compute(const Eigen::Ref<const Eigen::VectorXd>& x,
                              const Eigen::Ref<const Eigen::VectorXd>& u, WheelCommandData* data,
                              WheelCommands* out) const {
  out->steer_angle.resize(wheels_.size());
  out->spin_rate.resize(wheels_.size());
  // body velocities at unit forward speed: they do not depend on the other inputs
  UnitSpeedRates(model_, x, &data->motion);
  const BodyLayout& tractor = layout_->tractor;
  const auto [front_left, front_right] =
      AckermannWheelAngles(tractor.wheelbase, tractor.track, x[TractorTrailerModel::kSteering]);

  int body = -1;
  Eigen::Vector2d v_B = Eigen::Vector2d::Zero();  // axle-midpoint velocity in the body frame
  double w = 0;                                   // yaw rate
  for (size_t i = 0; i < wheels_.size(); ++i) {
    const Wheel& wheel = wheels_[i];
    if (wheel.body != body) {
      body = wheel.body;
      BodyMotion(model_, x, body, &data->motion, &v_B, &w);
    }
    // the wheel centre's velocity in the body frame
    const Eigen::Vector2d v = WheelVelocity(v_B, w, wheel.layout->p_BW);
    double delta = 0;
    if (!wheel.layout->steer_joint.empty()) {
      delta = body == 0 ? (wheel.layout->left ? front_left : front_right) : RollingWheelAngle(v);
    }
    out->steer_angle[i] = delta;
    out->spin_rate[i] =
        u[0] * (v.x() * std::cos(delta) + v.y() * std::sin(delta)) / wheel.rolling_radius;
  }
}

double WheelCommandMap::BicycleAngle(double left_angle, double right_angle) const {
  const double L = layout_->tractor.wheelbase, b = 0.5 * layout_->tractor.track;
  // tan(phi) = L tan(delta) / (L +- b tan(delta)) (+ left, - right)
  const double left =
      std::atan2(L * std::sin(left_angle), L * std::cos(left_angle) + b * std::sin(left_angle));
  const double right =
      std::atan2(L * std::sin(right_angle), L * std::cos(right_angle) - b * std::sin(right_angle));
  return 0.5 * (left + right);
}

}  // namespace pathwarp
