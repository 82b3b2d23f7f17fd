// Kinematic models x' = f(x) u of driftless wheeled vehicles (paper-notes
// section 5) with analytic linearizations A = d(f(x)u)/dx and B = f(x).
#ifndef PATHWARP_PLANNER_VEHICLE_MODEL_H_
#define PATHWARP_PLANNER_VEHICLE_MODEL_H_

#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/planner/scenario.h"

namespace pathwarp {

// Largest state dimension any model may have; derivative scratch lives on the
// stack with this bound so that Evaluate() never allocates.
inline constexpr int kMaxStates = 32;

// A driftless system x' = f(x) u. Implementations are immutable and
// thread-compatible: Evaluate() is const and allocates nothing.
class KinematicModel {
 public:
  virtual ~KinematicModel() = default;

  virtual int num_states() const = 0;  // n
  virtual int num_inputs() const = 0;  // m

  // xdot = f(x) u (n). When A is not null it receives d(f(x)u)/dx (n x n);
  // when B is not null it receives f(x) (n x m). A and B must already have
  // their sizes; outputs must not alias the inputs.
  virtual void Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& u,
                        Eigen::Ref<Eigen::VectorXd> xdot, Eigen::MatrixXd* A,
                        Eigen::MatrixXd* B) const = 0;

  // True for components compared modulo 2 pi (headings); false for positions
  // and wheel angles.
  virtual bool IsPeriodic(int i) const = 0;

  // Scale per input (m) that makes the inputs comparable: the solver works on
  // lambda_i / scale_i. Speed-like inputs scale with a body length so that a
  // unit change of either input turns the vehicle by a similar amount.
  virtual Eigen::VectorXd InputScale() const = 0;

  virtual std::vector<std::string> StateNames() const = 0;
  virtual std::vector<std::string> InputNames() const = 0;
};

// The unicycle: state (x, y, theta), inputs (v, omega). The simplest test model.
class UnicycleModel final : public KinematicModel {
 public:
  explicit UnicycleModel(double length_scale = 1.0) : length_scale_(length_scale) {}
  int num_states() const override { return 3; }
  int num_inputs() const override { return 2; }
  void Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> xdot,
                Eigen::MatrixXd* A, Eigen::MatrixXd* B) const override;
  bool IsPeriodic(int i) const override { return i == 2; }
  Eigen::VectorXd InputScale() const override;
  std::vector<std::string> StateNames() const override { return {"x", "y", "heading"}; }
  std::vector<std::string> InputNames() const override { return {"speed", "turn_rate"}; }

 private:
  double length_scale_;
};

// Front-wheel-drive car pulling zero or more trailers hitched off-axle, any of
// them with steerable wheels.
//
// State: x, y (tractor rear-axle midpoint), phi (steering), theta_0 (tractor
// heading), theta_1..theta_T (absolute trailer headings), then alpha_s for
// each steerable trailer (its wheel angle relative to its own axis).
// Inputs: u1 front-wheel speed, u2 steering rate, then alpha_s' per steerable
// trailer.
//
// Recursion (paper-notes section 5), with P' the world velocity of a body's
// axle midpoint and w its yaw rate: the tractor has P0' = u1 cos(phi) e(theta_0),
// w0 = u1 sin(phi) / L. Trailer k hitches a distance d_k behind the preceding
// axle, so its hitch moves with V = P'_{k-1} - d_k w_{k-1} n(theta_{k-1}); its
// wheels roll along e(theta_k + alpha_k), which gives
//   w_k = n(theta_k + alpha_k) . V / (l_k cos(alpha_k)),
//   P'_k = V - l_k w_k n(theta_k),
// where e(a) = (cos a, sin a), n(a) = (-sin a, cos a); alpha_k = 0 for a
// trailer without steering. Singular at alpha_k = +-90 deg.
class TractorTrailerModel final : public KinematicModel {
 public:
  struct Trailer {
    double hitch_offset = 0;  // d: behind the preceding axle (< 0: in front)
    double length = 1;        // l: hitch to this trailer's axle (> 0)
    bool steerable = false;
  };

  // Throws std::invalid_argument for a non-positive wheelbase or trailer
  // length, or more states than kMaxStates.
  TractorTrailerModel(double wheelbase, std::vector<Trailer> trailers);
  explicit TractorTrailerModel(const VehicleGeometry& geometry);

  int num_states() const override { return num_states_; }
  int num_inputs() const override { return 2 + num_steerable_; }
  void Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> xdot,
                Eigen::MatrixXd* A, Eigen::MatrixXd* B) const override;
  bool IsPeriodic(int i) const override { return i >= 3 && i < 4 + num_trailers(); }
  Eigen::VectorXd InputScale() const override;
  std::vector<std::string> StateNames() const override;
  std::vector<std::string> InputNames() const override;

  double wheelbase() const { return wheelbase_; }
  const std::vector<Trailer>& trailers() const { return trailers_; }
  int num_trailers() const { return static_cast<int>(trailers_.size()); }
  int num_steerable() const { return num_steerable_; }
  int num_bodies() const { return 1 + num_trailers(); }

  // state indices
  static constexpr int kX = 0, kY = 1, kSteering = 2, kHeading = 3;
  // heading of body b (0: tractor, k: trailer k)
  int heading_index(int body) const { return kHeading + body; }
  // wheel-angle state of trailer k (1-based), or -1 if it does not steer
  int trailer_steering_index(int trailer) const { return steer_state_[trailer - 1]; }
  // input driving that wheel angle, or -1
  int trailer_steering_input(int trailer) const {
    return steer_state_[trailer - 1] < 0 ? -1
                                         : steer_state_[trailer - 1] - num_states_ + num_inputs();
  }

  // Pose of body b's axle midpoint in the world: p_W (2) and heading; when
  // dp_dx is not null it receives dp_W/dx (2 x n, preallocated).
  void BodyPose(const Eigen::Ref<const Eigen::VectorXd>& x, int body, Eigen::Vector2d* p_W,
                double* heading, Eigen::Matrix<double, 2, Eigen::Dynamic>* dp_dx = nullptr) const;
  // dp_W/dx of body b's axle midpoint (2 x n) into any 2 x n buffer (e.g. on
  // the stack); allocates nothing.
  void BodyPoseJacobian(const Eigen::Ref<const Eigen::VectorXd>& x, int body,
                        Eigen::Ref<Eigen::Matrix2Xd> dp_dx) const;

  // The heading unit vectors e(theta_b) = (cos, sin) of every body at one
  // state, each computed once: the poses and Jacobians of many points at one
  // state share them (the two calls below give exactly what BodyPose and
  // BodyPoseJacobian of that state give). On the stack; allocates nothing.
  struct BodyFrames {
    std::array<Eigen::Vector2d, kMaxStates> e;
  };
  void Frames(const Eigen::Ref<const Eigen::VectorXd>& x, BodyFrames* frames) const;
  // BodyPose(x, body, p_W, heading) from x's frames
  void BodyPose(const BodyFrames& frames, const Eigen::Ref<const Eigen::VectorXd>& x, int body,
                Eigen::Vector2d* p_W, double* heading) const;
  // BodyPoseJacobian(x, body, dp_dx) from x's frames
  void BodyPoseJacobian(const BodyFrames& frames, int body,
                        Eigen::Ref<Eigen::Matrix2Xd> dp_dx) const;

 private:
  double wheelbase_;
  std::vector<Trailer> trailers_;
  std::vector<int> steer_state_;  // per trailer: state index of alpha or -1
  int num_steerable_ = 0;
  int num_states_ = 4;
};

// Steering angles (rad, positive left) of the left and right wheels of an
// axle that, with the instantaneous centre of rotation on the line through
// the reference axle, corresponds to the bicycle-model angle phi:
//   tan(delta) = L tan(phi) / (L -+ (track / 2) tan(phi))   (- left, + right)
// so the inner wheel turns more: atan(L / (L / tan(phi) - track / 2)).
// wheelbase L > 0, track >= 0 in any common length unit.
std::pair<double, double> AckermannWheelAngles(double wheelbase, double track, double phi);

// Buffers of UnitSpeedRates and BodyMotion (default-constructed: empty, to
// be assigned BodyMotionWork(model) before use).
struct BodyMotionWork {
  BodyMotionWork() = default;
  explicit BodyMotionWork(const TractorTrailerModel& model);
  Eigen::VectorXd u, xdot;                      // unit forward speed; x'
  Eigen::Matrix<double, 2, Eigen::Dynamic> dp;  // d(axle midpoint)/dx
};

// How the bodies move at state x when the tractor drives at unit forward
// speed: UnitSpeedRates puts x' into work->xdot; then BodyMotion gives body
// b's (0: tractor, k: trailer k) axle-midpoint velocity in its own frame
// (*v_B) and its yaw rate (*w). A wheel at p_BW in that frame moves at
// v_B + w z x p_BW (WheelVelocity). Allocate nothing.
void UnitSpeedRates(const TractorTrailerModel& model, const Eigen::Ref<const Eigen::VectorXd>& x,
                    BodyMotionWork* work);
void BodyMotion(const TractorTrailerModel& model, const Eigen::Ref<const Eigen::VectorXd>& x,
                int body, BodyMotionWork* work, Eigen::Vector2d* v_B, double* w);
inline Eigen::Vector2d WheelVelocity(const Eigen::Vector2d& v_B, double w,
                                     const Eigen::Vector2d& p_BW) {
  return v_B + w * Eigen::Vector2d(-p_BW.y(), p_BW.x());
}
// The angle (rad, within +-pi/2) a wheel moving at v (its body's frame)
// points at to roll without slip: along v, pointing forward-ish.
double RollingWheelAngle(const Eigen::Vector2d& v);

// The larger magnitude of the angles that trailer k's (1-based, steerable)
// wheels, at (0, +-track/2) in its axle frame, must point at so that they
// roll without slip at state x: the replay's wheel commands
// (sim/wheel_commands.h) come from the same functions. This is the Ackermann
// angle of the trailer's wheel angle only when its hitch moves along its
// axis: otherwise the tractor's motion turns the trailer too, and a wheel can
// need more than the Ackermann angle of the wheel-angle limit.
double TrailerWheelAngle(const TractorTrailerModel& model,
                         const Eigen::Ref<const Eigen::VectorXd>& x, int trailer, double track,
                         BodyMotionWork* work);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_VEHICLE_MODEL_H_
