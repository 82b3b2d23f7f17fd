#include "pathwarp/planner/vehicle_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pathwarp/planner/math_util.h"

namespace pathwarp {
namespace {

using RowScratch = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxStates>;
using PlanarScratch = Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxStates>;

inline Eigen::Vector2d E(double a) { return {std::cos(a), std::sin(a)}; }
// n(a) = (-sin a, cos a) from e(a): one sine and cosine serve both
inline Eigen::Vector2d Perp(const Eigen::Vector2d& e) { return {-e.y(), e.x()}; }

// One body's axle velocity P and yaw rate w per unit front-wheel speed, and
// their derivatives dP (2 x n) and dw (1 x n) by the state (when A is wanted);
// e, nrm: e(theta) and n(theta) of the body's heading, for the body behind.
struct BodyRates {
  explicit BodyRates(int n) : dP(2, n), dw(1, n) {}
  Eigen::Vector2d P;
  double w = 0;
  PlanarScratch dP;
  RowScratch dw;
  Eigen::Vector2d e, nrm;
};

// The tractor: P0' = cos(phi) e(theta0), w0 = sin(phi) / L, into `body`,
// xdot (zeroed first) and, when A is not null, A's rows.
void TractorRates(const Eigen::Ref<const Eigen::VectorXd>& x, double wheelbase, BodyRates* body_io,
                  Eigen::Ref<Eigen::VectorXd> xdot, Eigen::MatrixXd* A) {
  using M = TractorTrailerModel;
  BodyRates& body = *body_io;
  const bool want_a = A != nullptr;
  const double phi = x[M::kSteering], th0 = x[M::kHeading];
  const double cphi = std::cos(phi), sphi = std::sin(phi);
  const Eigen::Vector2d e0 = E(th0), n0 = Perp(e0);
  body.e = e0;
  body.nrm = n0;
  body.P = cphi * e0;         // axle velocity of the current body
  body.w = sphi / wheelbase;  // yaw rate of the current body
  if (want_a) {
    body.dP.setZero();
    body.dw.setZero();
    body.dP.col(M::kSteering) = -sphi * e0;
    body.dP.col(M::kHeading) = cphi * n0;
    body.dw(M::kSteering) = cphi / wheelbase;
  }
  xdot.setZero();
  xdot[M::kX] = body.P.x();
  xdot[M::kY] = body.P.y();
  xdot[M::kHeading] = body.w;
  if (want_a) {
    A->row(M::kX) = body.dP.row(0);
    A->row(M::kY) = body.dP.row(1);
    A->row(M::kHeading) = body.dw;
  }
}

// The trailer behind `body` (hitch offset d, length l, heading state ih,
// wheel angle state ia or -1; the body ahead's heading state prev): `body`
// becomes the trailer's, and, when A is not null, the trailer's row of A
// is written.
void TrailerRates(const Eigen::Ref<const Eigen::VectorXd>& x, double d, double l, int prev, int ih,
                  int ia, BodyRates* body_io, Eigen::MatrixXd* A) {
  BodyRates& body = *body_io;
  const bool want_a = A != nullptr;
  const int n = static_cast<int>(body.dw.cols());
  const Eigen::Vector2d& P = body.P;
  const double w = body.w;
  const double th = x[ih], alpha = ia >= 0 ? x[ia] : 0.0;
  const Eigen::Vector2d np = body.nrm, ep = body.e;  // of x[prev], the body ahead
  // hitch velocity V = P' - d w n(theta_prev)
  const Eigen::Vector2d V = P - d * w * np;
  PlanarScratch dV(2, n);
  if (want_a) {
    dV = body.dP - d * np * body.dw;
    dV.col(prev) += d * w * ep;
  }
  // w_k = n(beta) . V / (l cos alpha), beta = theta + alpha; without a
  // wheel angle cos alpha = 1, sin alpha = 0 and e(beta) = e(theta + 0.0):
  // sin(theta) + 0.0, which is sin(theta + 0.0) exactly (-0.0 becomes +0.0)
  const Eigen::Vector2d et = E(th), nt = Perp(et);
  double ca = 1, sa = 0;
  Eigen::Vector2d eb(et.x(), et.y() + 0.0);
  Eigen::Vector2d nb = Perp(eb);
  if (ia >= 0) {
    ca = std::cos(alpha);
    sa = std::sin(alpha);
    eb = E(th + alpha);
    nb = Perp(eb);
  }
  const double nv = nb.dot(V);
  const double wk = nv / (l * ca);
  // P'_k = V - l w_k n(theta)
  const Eigen::Vector2d Pk = V - l * wk * nt;
  if (want_a) {
    RowScratch dnv = nb.transpose() * dV;
    const double ev = eb.dot(V);
    dnv(ih) -= ev;
    if (ia >= 0) dnv(ia) -= ev;
    RowScratch dwk = dnv / (l * ca);
    if (ia >= 0) dwk(ia) += nv * sa / (l * ca * ca);
    body.dP = dV - l * nt * dwk;
    body.dP.col(ih) += l * wk * et;
    body.dw = dwk;
    A->row(ih) = dwk;
  }
  body.P = Pk;
  body.w = wk;
  body.e = et;
  body.nrm = nt;
}

}  // namespace

// ---------------------------------------------------------------- unicycle

void UnicycleModel::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& u,
                             Eigen::Ref<Eigen::VectorXd> xdot, Eigen::MatrixXd* A,
                             Eigen::MatrixXd* B) const {
  const double c = std::cos(x[2]), s = std::sin(x[2]);
  xdot << u[0] * c, u[0] * s, u[1];
  if (A) {
    A->setZero();
    (*A)(0, 2) = -u[0] * s;
    (*A)(1, 2) = u[0] * c;
  }
  if (B) {
    B->setZero();
    (*B)(0, 0) = c;
    (*B)(1, 0) = s;
    (*B)(2, 1) = 1;
  }
}

Eigen::VectorXd UnicycleModel::InputScale() const { return Eigen::Vector2d(length_scale_, 1.0); }

// ---------------------------------------------------------- tractor-trailer

TractorTrailerModel::TractorTrailerModel(double wheelbase, std::vector<Trailer> trailers)
    : wheelbase_(wheelbase), trailers_(std::move(trailers)) {
  if (!(wheelbase_ > 0)) throw std::invalid_argument("wheelbase must be positive");
  for (const Trailer& t : trailers_) {
    if (!(t.length > 0)) throw std::invalid_argument("trailer length must be positive");
    if (!std::isfinite(t.hitch_offset)) throw std::invalid_argument("hitch offset not finite");
    num_steerable_ += t.steerable ? 1 : 0;
  }
  num_states_ = 4 + num_trailers() + num_steerable_;
  if (num_states_ > kMaxStates) {
    throw std::invalid_argument("too many trailers: " + std::to_string(num_states_) +
                                " states, at most " + std::to_string(kMaxStates));
  }
  int next = 4 + num_trailers();
  for (const Trailer& t : trailers_) steer_state_.push_back(t.steerable ? next++ : -1);
}

static std::vector<TractorTrailerModel::Trailer> TrailersOf(const VehicleGeometry& g) {
  std::vector<TractorTrailerModel::Trailer> out;
  for (const TrailerGeometry& t : g.trailers)
    out.push_back({t.hitch_offset, t.length, t.steerable});
  return out;
}

TractorTrailerModel::TractorTrailerModel(const VehicleGeometry& geometry)
    : TractorTrailerModel(geometry.tractor.wheelbase, TrailersOf(geometry)) {}

void TractorTrailerModel::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& u,
                                   Eigen::Ref<Eigen::VectorXd> xdot, Eigen::MatrixXd* A,
                                   Eigen::MatrixXd* B) const {
  const int n = num_states_;
  // everything below is per unit front-wheel speed (u1 = 1): f1(x) and its
  // Jacobian J1; then x' = u1 f1 + u2 e_phi + sum u_s e_alpha_s and A = u1 J1.
  if (A) A->setZero();

  // the tractor, then each trailer from the body ahead of it
  BodyRates body(n);
  TractorRates(x, wheelbase_, &body, xdot, A);
  int prev = kHeading;  // heading index of the preceding body
  for (int k = 0; k < num_trailers(); ++k) {
    const int ih = kHeading + 1 + k;
    TrailerRates(x, trailers_[k].hitch_offset, trailers_[k].length, prev, ih, steer_state_[k],
                 &body, A);
    xdot[ih] = body.w;
    prev = ih;
  }

  // scale by u1 and add the directly actuated angles
  const double u1 = u[0];
  if (B) {
    B->setZero();
    B->col(0) = xdot;
    (*B)(kSteering, 1) = 1;
  }
  xdot *= u1;
  if (A) *A *= u1;
  xdot[kSteering] = u[1];
  for (int k = 0; k < num_trailers(); ++k) {
    const int ia = steer_state_[k];
    if (ia < 0) continue;
    const int iu = ia - n + num_inputs();
    xdot[ia] = u[iu];
    if (B) (*B)(ia, iu) = 1;
  }
}

Eigen::VectorXd TractorTrailerModel::InputScale() const {
  Eigen::VectorXd s = Eigen::VectorXd::Ones(num_inputs());
  s[0] = wheelbase_;
  return s;
}

std::vector<std::string> TractorTrailerModel::StateNames() const {
  std::vector<std::string> names = {"x", "y", "steering", "heading"};
  for (int k = 1; k <= num_trailers(); ++k)
    names.push_back("trailer" + std::to_string(k) + "_heading");
  for (int k = 1; k <= num_trailers(); ++k) {
    if (trailers_[k - 1].steerable) names.push_back("trailer" + std::to_string(k) + "_steering");
  }
  return names;
}

std::vector<std::string> TractorTrailerModel::InputNames() const {
  std::vector<std::string> names = {"speed", "steering_rate"};
  for (int k = 1; k <= num_trailers(); ++k) {
    if (trailers_[k - 1].steerable)
      names.push_back("trailer" + std::to_string(k) + "_steering_rate");
  }
  return names;
}

namespace {
// the frames of bodies 0..last only (none for last < 0)
void FramesUpTo(const Eigen::Ref<const Eigen::VectorXd>& x, int last,
                TractorTrailerModel::BodyFrames* frames) {
  for (int b = 0; b <= last; ++b) frames->e[b] = E(x[TractorTrailerModel::kHeading + b]);
}
}  // namespace

void TractorTrailerModel::Frames(const Eigen::Ref<const Eigen::VectorXd>& x,
                                 BodyFrames* frames) const {
  FramesUpTo(x, num_bodies() - 1, frames);
}

void TractorTrailerModel::BodyPose(const BodyFrames& frames,
                                   const Eigen::Ref<const Eigen::VectorXd>& x, int body,
                                   Eigen::Vector2d* p_W, double* heading) const {
  // p_k = p_{k-1} - d_k e(theta_{k-1}) - l_k e(theta_k)
  Eigen::Vector2d p(x[kX], x[kY]);
  for (int k = 1; k <= body; ++k) {
    const Trailer& tr = trailers_[k - 1];
    p -= tr.hitch_offset * frames.e[k - 1] + tr.length * frames.e[k];
  }
  *p_W = p;
  if (heading) *heading = x[kHeading + body];
}

void TractorTrailerModel::BodyPoseJacobian(const BodyFrames& frames, int body,
                                           Eigen::Ref<Eigen::Matrix2Xd> dp_dx) const {
  dp_dx.setZero();
  dp_dx(0, kX) = 1;
  dp_dx(1, kY) = 1;
  for (int k = 1; k <= body; ++k) {
    const Trailer& tr = trailers_[k - 1];
    dp_dx.col(kHeading + k - 1) -= tr.hitch_offset * Perp(frames.e[k - 1]);
    dp_dx.col(kHeading + k) -= tr.length * Perp(frames.e[k]);
  }
}

void TractorTrailerModel::BodyPose(const Eigen::Ref<const Eigen::VectorXd>& x, int body,
                                   Eigen::Vector2d* p_W, double* heading,
                                   Eigen::Matrix<double, 2, Eigen::Dynamic>* dp_dx) const {
  // the tractor's pose and Jacobian need no frame
  BodyFrames frames;
  FramesUpTo(x, body > 0 ? body : -1, &frames);
  BodyPose(frames, x, body, p_W, heading);
  if (dp_dx) BodyPoseJacobian(frames, body, *dp_dx);
}

void TractorTrailerModel::BodyPoseJacobian(const Eigen::Ref<const Eigen::VectorXd>& x, int body,
                                           Eigen::Ref<Eigen::Matrix2Xd> dp_dx) const {
  BodyFrames frames;
  FramesUpTo(x, body > 0 ? body : -1, &frames);
  BodyPoseJacobian(frames, body, dp_dx);
}

std::pair<double, double> AckermannWheelAngles(double wheelbase, double track, double phi) {
  const double t = std::tan(phi);
  const double lt = wheelbase * t;
  return {std::atan2(lt, wheelbase - 0.5 * track * t), std::atan2(lt, wheelbase + 0.5 * track * t)};
}

BodyMotionWork::BodyMotionWork(const TractorTrailerModel& model)
    : u(Eigen::VectorXd::Zero(model.num_inputs())),
      xdot(Eigen::VectorXd::Zero(model.num_states())),
      dp(Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, model.num_states())) {
  u[0] = 1;  // unit forward speed (the steering rates move no body)
}

void UnitSpeedRates(const TractorTrailerModel& model, const Eigen::Ref<const Eigen::VectorXd>& x,
                    BodyMotionWork* work) {
  model.Evaluate(x, work->u, work->xdot, nullptr, nullptr);
}

void BodyMotion(const TractorTrailerModel& model, const Eigen::Ref<const Eigen::VectorXd>& x,
                int body, BodyMotionWork* work, Eigen::Vector2d* v_B, double* w) {
  Eigen::Vector2d p_W;
  double heading = 0;
  model.BodyPose(x, body, &p_W, &heading, &work->dp);
  const Eigen::Vector2d v_W = work->dp * work->xdot;
  const double c = std::cos(heading), s = std::sin(heading);
  *v_B = Eigen::Vector2d(c * v_W.x() + s * v_W.y(), -s * v_W.x() + c * v_W.y());
  *w = work->xdot[model.heading_index(body)];
}

double RollingWheelAngle(const Eigen::Vector2d& v) {
  double delta = std::atan2(v.y(), v.x());
  if (delta > 0.5 * kPi) delta -= kPi;
  if (delta < -0.5 * kPi) delta += kPi;
  return delta;
}

double TrailerWheelAngle(const TractorTrailerModel& model,
                         const Eigen::Ref<const Eigen::VectorXd>& x, int trailer, double track,
                         BodyMotionWork* work) {
  Eigen::Vector2d v_B;
  double w = 0;
  UnitSpeedRates(model, x, work);
  BodyMotion(model, x, trailer, work, &v_B, &w);
  double worst = 0;
  for (const double y : {0.5 * track, -0.5 * track}) {
    worst =
        std::max(worst, std::abs(RollingWheelAngle(WheelVelocity(v_B, w, Eigen::Vector2d(0, y)))));
  }
  return worst;
}

}  // namespace pathwarp
