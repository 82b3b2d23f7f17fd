#include "pathwarp/planner/seed_fit.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pathwarp {
namespace {

// smooth step from 0 (z <= -1) to 1 (z >= 1)
double Ramp(double z) {
  if (z <= -1) return 0;
  if (z >= 1) return 1;
  return 0.5 - 0.5 * std::cos(0.5 * M_PI * (z + 1));
}

// A piecewise-constant angle with smooth transitions: value[0] before the
// first transition, value[k + 1] after transition k at time[k] (half-width
// width[k]).
struct AngleProfile {
  std::vector<double> value, time, width;
  double operator()(double t) const {
    double a = value[0];
    for (size_t k = 0; k < time.size(); ++k)
      a += (value[k + 1] - value[k]) * Ramp((t - time[k]) / width[k]);
    return a;
  }
};

}  // namespace

Eigen::VectorXd FitSearchSeed(const std::vector<SearchSegment>& segments,
                              const TractorTrailerModel& model, const Eigen::VectorXd& start,
                              const Eigen::VectorXd& goal, const FourierBasis& basis) {
  if (segments.empty()) throw std::invalid_argument("FitSearchSeed: no segments");
  const int m = model.num_inputs(), M = basis.size(), K = basis.harmonics();
  const int S = static_cast<int>(segments.size());

  // runs: maximal groups of segments with one direction
  std::vector<int> run_of(S);
  std::vector<double> run_length;
  for (int i = 0; i < S; ++i) {
    if (i == 0 || segments[i].direction != segments[i - 1].direction) run_length.push_back(0);
    run_of[i] = static_cast<int>(run_length.size()) - 1;
    run_length.back() += segments[i].length;
  }
  const int R = static_cast<int>(run_length.size());
  double total = 0;
  for (double l : run_length) total += l;
  // durations: proportional to length, plus a share that keeps short runs
  // long enough for the basis to resolve them
  const double extra = 0.25 * total / R + 0.5 * model.wheelbase();
  std::vector<double> run_start(R + 1, 0.0);
  double sum = 0;
  for (double l : run_length) sum += l + extra;
  for (int r = 0; r < R; ++r) run_start[r + 1] = run_start[r] + (run_length[r] + extra) / sum;
  run_start[R] = 1.0;

  // arc length within a run: s(theta) = L (theta - sin(2 pi theta) / 2 pi),
  // speed L (1 - cos 2 pi theta) / tau: at rest at both ends
  auto theta_at = [](double fraction) {  // inverse of s / L by Newton
    double th = fraction;
    for (int it = 0; it < 30; ++it) {
      const double f = th - std::sin(2 * M_PI * th) / (2 * M_PI) - fraction;
      const double df = 1 - std::cos(2 * M_PI * th);
      if (std::abs(f) < 1e-13) break;
      th -= f / std::max(df, 1e-3);
      th = std::clamp(th, 0.0, 1.0);
    }
    return th;
  };
  // segment end times
  std::vector<double> seg_end(S);
  {
    double within = 0;
    for (int i = 0; i < S; ++i) {
      const int r = run_of[i];
      if (i > 0 && run_of[i - 1] != r) within = 0;
      within += segments[i].length;
      const double tau = run_start[r + 1] - run_start[r];
      seg_end[i] = run_start[r] + tau * theta_at(std::min(1.0, within / run_length[r]));
    }
  }

  // angle profiles: steering, then each steerable trailer's wheel angle
  const int ns = model.num_steerable();
  std::vector<int> state_index = {TractorTrailerModel::kSteering};
  for (int k = 1; k <= model.num_trailers(); ++k)
    if (model.trailer_steering_index(k) >= 0)
      state_index.push_back(model.trailer_steering_index(k));
  std::vector<AngleProfile> angles(1 + ns);
  for (int a = 0; a <= ns; ++a) {
    AngleProfile& p = angles[a];
    auto seg_angle = [&](int i) {
      return a == 0 ? segments[i].steering : segments[i].trailer_steering[a - 1];
    };
    p.value.push_back(start[state_index[a]]);
    // transition into segment 0 right after the start, where the speed is low
    const double first_span = seg_end[0] - run_start[0];
    p.time.push_back(0.3 * first_span);
    p.width.push_back(0.3 * first_span);
    p.value.push_back(seg_angle(0));
    for (int i = 0; i + 1 < S; ++i) {
      const double left = seg_end[i] - (i > 0 ? seg_end[i - 1] : 0.0);
      const double right = seg_end[i + 1] - seg_end[i];
      p.time.push_back(seg_end[i]);
      p.width.push_back(std::max(1e-6, 0.3 * std::min(left, right)));
      p.value.push_back(seg_angle(i + 1));
    }
    const double last_span = seg_end[S - 1] - (S > 1 ? seg_end[S - 2] : 0.0);
    p.time.push_back(1.0 - 0.3 * last_span);
    p.width.push_back(0.3 * last_span);
    p.value.push_back(goal[state_index[a]]);
  }

  // samples of the profiles
  const int Q = std::max(400, 12 * M);
  Eigen::MatrixXd Phi(Q, M);
  Eigen::VectorXd speed(Q);
  Eigen::MatrixXd angle(Q, 1 + ns);
  Eigen::VectorXd phi(M);
  for (int q = 0; q < Q; ++q) {
    const double t = (q + 0.5) / Q;
    basis.Evaluate(t, phi);
    Phi.row(q) = phi.transpose();
    int r = static_cast<int>(std::upper_bound(run_start.begin(), run_start.end(), t) -
                             run_start.begin()) -
            1;
    r = std::clamp(r, 0, R - 1);
    const double tau = run_start[r + 1] - run_start[r];
    const double th = (t - run_start[r]) / tau;
    int dir = 1;
    for (int i = 0; i < S; ++i)
      if (run_of[i] == r) {
        dir = segments[i].direction;
        break;
      }
    for (int a = 0; a <= ns; ++a) angle(q, a) = angles[a](t);
    const double v = dir * run_length[r] / tau * (1 - std::cos(2 * M_PI * th));  // rear axle
    speed[q] = v / std::cos(angle(q, 0));
  }

  // least squares: speed directly; angles minus their linear trend, then
  // differentiated term by term (cos k -> sin k and back), the trend's slope
  // in the constant term
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Phi);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m * M);
  lambda.head(M) = qr.solve(speed);
  Eigen::VectorXd tq(Q);
  for (int q = 0; q < Q; ++q) tq[q] = (q + 0.5) / Q;
  for (int a = 0; a <= ns; ++a) {
    const double a0 = start[state_index[a]], a1 = goal[state_index[a]];
    const Eigen::VectorXd rest = angle.col(a) - (Eigen::VectorXd::Constant(Q, a0) + (a1 - a0) * tq);
    const Eigen::VectorXd c = qr.solve(rest);
    Eigen::VectorXd rate = Eigen::VectorXd::Zero(M);
    rate[0] = a1 - a0;
    for (int k = 1; k <= K; ++k) {
      const double w = 2 * M_PI * k;
      rate[2 * k - 1] = w * c[2 * k];   // d/dt (b sin wt) = w b cos wt
      rate[2 * k] = -w * c[2 * k - 1];  // d/dt (a cos wt) = -w a sin wt
    }
    lambda.segment((1 + a) * M, M) = rate;
  }
  return lambda;
}

}  // namespace pathwarp
