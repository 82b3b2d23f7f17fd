#include "pathwarp/planner/seed_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/path_problem.h"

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

// arc length within a run: s(theta) = L (theta - sin(2 pi theta) / 2 pi),
// speed L (1 - cos 2 pi theta) / tau: at rest at both ends
// (s / L is increasing on [0, 1], flat at both ends: bisection, which
// Newton's method is not safe for there); the inverse of s / L
double ThetaAt(double fraction) {
  double lo = 0, hi = 1;
  for (int it = 0; it < 60; ++it) {
    const double th = 0.5 * (lo + hi);
    (th - std::sin(2 * M_PI * th) / (2 * M_PI) < fraction ? lo : hi) = th;
  }
  return 0.5 * (lo + hi);
}

// The time law of the searched segments over normalized time: runs and the
// dwells between them, segment end times and the wheel angles' profiles.
struct TimeLaw {
  TimeLaw(const std::vector<SearchSegment>& segments, const TractorTrailerModel& model,
          const Eigen::VectorXd& start, const Eigen::VectorXd& goal);

  // the wheel angle a (0 steering, then each steerable trailer's) of segment i
  double SegmentAngle(int a, int i) const {
    return a == 0 ? segments[i].steering : segments[i].trailer_steering[a - 1];
  }
  // the angle ahead of dwell r, and after it
  double AngleBefore(int a, int r) const {
    return r == 0 ? start[state_index[a]] : SegmentAngle(a, last_seg[r - 1]);
  }
  double AngleAfter(int a, int r) const {
    return r == R ? goal[state_index[a]] : SegmentAngle(a, first_seg[r]);
  }
  double RunEnd(int r) const { return edge[2 * r + 2]; }
  // rear-axle speed at t (0 in the dwells)
  double AxleSpeed(double t) const {
    for (int r = 0; r < R; ++r) {
      if (t < run_start[r] || t > RunEnd(r)) continue;
      const double tau = RunEnd(r) - run_start[r];
      const double th = (t - run_start[r]) / tau;
      return run_direction[r] * run_length[r] / tau * (1 - std::cos(2 * M_PI * th));
    }
    return 0.0;
  }

  const std::vector<SearchSegment>& segments;
  const Eigen::VectorXd& start;
  const Eigen::VectorXd& goal;
  int S = 0, R = 0, ns = 0;
  std::vector<int> run_of;                              // S: the run of each segment
  std::vector<double> run_length;                       // R
  std::vector<int> state_index;                         // 1 + ns: the wheel angles' states
  std::vector<int> first_seg, last_seg, run_direction;  // R
  std::vector<double> edge;          // dwell 0, run 0, dwell 1, ..., run R-1, dwell R
  std::vector<double> run_start;     // R + 1
  std::vector<double> seg_end;       // S
  std::vector<AngleProfile> angles;  // 1 + ns

 private:
  void SplitRuns(const TractorTrailerModel& model);
  void FindWheelAngles(const TractorTrailerModel& model);
  void TimeRunsAndDwells(const TractorTrailerModel& model);
  void TimeSegmentEnds();
  void ProfileAngles();
};

TimeLaw::TimeLaw(const std::vector<SearchSegment>& segments, const TractorTrailerModel& model,
                 const Eigen::VectorXd& start, const Eigen::VectorXd& goal)
    : segments(segments), start(start), goal(goal), S(static_cast<int>(segments.size())) {
  SplitRuns(model);
  FindWheelAngles(model);
  TimeRunsAndDwells(model);
  TimeSegmentEnds();
  ProfileAngles();
  // each run's direction
  run_direction.assign(R, 1);
  for (int r = 0; r < R; ++r) run_direction[r] = segments[first_seg[r]].direction;
}

// runs: maximal groups of segments with one direction; the vehicle comes
// to rest between runs. Backing up with trailers is unstable (an error in
// where the wheels turn grows along the run), so there every change of the
// wheel angles gets a run of its own: the wheels turn at rest and the
// fitted path keeps to the searched one.
void TimeLaw::SplitRuns(const TractorTrailerModel& model) {
  run_of.resize(S);
  const bool unstable_reverse = model.num_trailers() > 0;
  for (int i = 0; i < S; ++i) {
    const bool new_run = i == 0 || segments[i].direction != segments[i - 1].direction ||
                         (unstable_reverse && segments[i].direction < 0);
    if (new_run) run_length.push_back(0);
    run_of[i] = static_cast<int>(run_length.size()) - 1;
    run_length.back() += segments[i].length;
  }
  R = static_cast<int>(run_length.size());
  first_seg.assign(R, -1);
  last_seg.assign(R, -1);
  for (int i = 0; i < S; ++i) {
    if (first_seg[run_of[i]] < 0) first_seg[run_of[i]] = i;
    last_seg[run_of[i]] = i;
  }
}

// the wheel angles: steering, then each steerable trailer's
void TimeLaw::FindWheelAngles(const TractorTrailerModel& model) {
  ns = model.num_steerable();
  state_index = {TractorTrailerModel::kSteering};
  for (int k = 1; k <= model.num_trailers(); ++k)
    if (model.trailer_steering_index(k) >= 0)
      state_index.push_back(model.trailer_steering_index(k));
}

// durations: runs proportional to length plus a share that keeps short
// runs long enough for the basis to resolve them; dwells a share of that.
// Before run r (r = R: after the last) the wheels turn at rest from the
// angles before to the angles after, as the search's primitives assume
// (they start with their wheel angles set); a dwell where nothing turns
// takes no time.
void TimeLaw::TimeRunsAndDwells(const TractorTrailerModel& model) {
  double total = 0;
  for (double l : run_length) total += l;
  const double extra = 0.25 * total / R + 0.5 * model.wheelbase();
  const double dwell_weight = 0.5 * extra;
  std::vector<double> weight;  // dwell 0, run 0, dwell 1, ..., run R-1, dwell R
  double sum = 0;
  for (int r = 0; r <= R; ++r) {
    bool turns = false;
    for (int a = 0; a <= ns; ++a)
      turns = turns || std::abs(AngleAfter(a, r) - AngleBefore(a, r)) > 1e-9;
    weight.push_back(turns ? dwell_weight : 0.0);
    if (r < R) weight.push_back(run_length[r] + extra);
  }
  for (double w : weight) sum += w;
  edge.assign(weight.size() + 1, 0.0);
  for (size_t k = 0; k < weight.size(); ++k) edge[k + 1] = edge[k] + weight[k] / sum;
  edge.back() = 1.0;
  // run r spans [edge[2r + 1], edge[2r + 2]], dwell r [edge[2r], edge[2r + 1]]
  run_start.resize(R + 1);
  for (int r = 0; r < R; ++r) run_start[r] = edge[2 * r + 1];
  run_start[R] = 1.0;
}

// segment end times
void TimeLaw::TimeSegmentEnds() {
  seg_end.resize(S);
  double within = 0;
  for (int i = 0; i < S; ++i) {
    const int r = run_of[i];
    if (i > 0 && run_of[i - 1] != r) within = 0;
    within += segments[i].length;
    const double tau = RunEnd(r) - run_start[r];
    seg_end[i] = run_start[r] + tau * ThetaAt(std::min(1.0, within / run_length[r]));
  }
}

// angle profiles: across every dwell, and within a run at the segment
// boundaries, centred there, while moving
void TimeLaw::ProfileAngles() {
  angles.resize(1 + ns);
  for (int a = 0; a <= ns; ++a) {
    AngleProfile& p = angles[a];
    p.value.push_back(start[state_index[a]]);
    for (int r = 0; r <= R; ++r) {
      const double d0 = edge[2 * r], d1 = edge[2 * r + 1];
      p.time.push_back(0.5 * (d0 + d1));
      p.width.push_back(std::max(1e-9, 0.5 * (d1 - d0)));
      p.value.push_back(AngleAfter(a, r));
      if (r == R) break;
      for (int i = first_seg[r]; i < last_seg[r]; ++i) {
        const double left = seg_end[i] - (i > first_seg[r] ? seg_end[i - 1] : run_start[r]);
        const double right = seg_end[i + 1] - seg_end[i];
        p.time.push_back(seg_end[i]);
        p.width.push_back(std::max(1e-9, 0.3 * std::min(left, right)));
        p.value.push_back(SegmentAngle(a, i + 1));
      }
    }
  }
}

// least squares: the speed directly; each angle in the basis of the
// integrals of the Fourier terms, which is what integrating the fitted rate
// gives (so the fitted angle starts exactly at the start's and has no offset
// from the fit's error at t = 0), with the goal's angle as a heavily
// weighted last row
Eigen::VectorXd FitTimeLaw(const TimeLaw& law, const FourierBasis& basis, int m) {
  const int M = basis.size(), K = basis.harmonics(), ns = law.ns;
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
    for (int a = 0; a <= ns; ++a) angle(q, a) = law.angles[a](t);
    speed[q] = law.AxleSpeed(t) / std::cos(angle(q, 0));
  }

  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Phi);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m * M);
  lambda.head(M) = qr.solve(speed);
  constexpr double kEndWeight = 30;
  Eigen::MatrixXd Psi(Q + 1, M);
  for (int q = 0; q <= Q; ++q) {
    const double t = q < Q ? (q + 0.5) / Q : 1.0;
    const double w = q < Q ? 1.0 : kEndWeight;
    Psi(q, 0) = w * t;
    for (int k = 1; k <= K; ++k) {
      const double f = 2 * M_PI * k;
      Psi(q, 2 * k - 1) = w * std::sin(f * t) / f;    // integral of cos f t
      Psi(q, 2 * k) = w * (1 - std::cos(f * t)) / f;  // integral of sin f t
    }
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_angle(Psi);
  for (int a = 0; a <= ns; ++a) {
    const double a0 = law.start[law.state_index[a]], a1 = law.goal[law.state_index[a]];
    Eigen::VectorXd rise(Q + 1);
    rise.head(Q) = angle.col(a).array() - a0;
    rise[Q] = kEndWeight * (a1 - a0);
    lambda.segment((1 + a) * M, M) = qr_angle.solve(rise);
  }
  return lambda;
}

// the reference: the model driven by the time law's own inputs (the
// angles' rates by central differences of their smooth ramps), sampled at
// the path points (n x N)
Eigen::MatrixXd TrackingReference(const TimeLaw& law, const TractorTrailerModel& model,
                                  const PathIntegrator& integrator) {
  const int m = model.num_inputs(), ns = law.ns;
  const int n = model.num_states(), N = integrator.path_points();
  Eigen::MatrixXd reference(n, N);
  auto inputs_at = [&](double t, Eigen::VectorXd& u) {
    constexpr double h = 1e-6;
    const double phi_t = law.angles[0](t);
    u[0] = law.AxleSpeed(t) / std::cos(phi_t);
    for (int a = 0; a <= ns; ++a) {
      const double lo = std::max(0.0, t - h), hi = std::min(1.0, t + h);
      u[1 + a] = (law.angles[a](hi) - law.angles[a](lo)) / (hi - lo);
    }
  };
  const int steps_per_interval = 16;
  const double dt = 1.0 / ((N - 1) * steps_per_interval);
  Eigen::VectorXd x = law.start, u(m), k1(n), k2(n), k3(n), k4(n);
  reference.col(0) = x;
  for (int j = 1; j < N; ++j) {
    for (int k = 0; k < steps_per_interval; ++k) {
      const double t = ((j - 1) * steps_per_interval + k) * dt;
      inputs_at(t, u);
      model.Evaluate(x, u, k1, nullptr, nullptr);
      inputs_at(t + dt / 2, u);
      model.Evaluate(x + dt / 2 * k1, u, k2, nullptr, nullptr);
      model.Evaluate(x + dt / 2 * k2, u, k3, nullptr, nullptr);
      inputs_at(t + dt, u);
      model.Evaluate(x + dt * k3, u, k4, nullptr, nullptr);
      x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    reference.col(j) = x;
  }
  // the reference ends at the goal: the search stops within its goal
  // region, and the miss (headings taken the same way round as the
  // reference's) is blended in over the last run, smoothly from its start
  const int R = law.R;
  const double t0 = law.run_start[R - 1], t1 = law.RunEnd(R - 1);
  Eigen::VectorXd miss(n);
  for (int i = 0; i < n; ++i)
    miss[i] = WrappedDifference(model, i, law.goal[i], reference(i, N - 1));
  for (int j = 0; j < N; ++j) {
    const double t = integrator.path_time(j);
    if (t <= t0) continue;
    const double z = std::min(1.0, (t - t0) / std::max(1e-9, t1 - t0));
    reference.col(j) += (0.5 - 0.5 * std::cos(M_PI * z)) * miss;
  }
  return reference;
}

// The residuals of the path fit: D (x_j(lambda) - reference_j) for j >= 1,
// the goal weighted end_weight times (positions per wheelbase, angles in
// radians), then the equalities as heavily weighted rows.
struct TrackingResidual {
  static constexpr double kEqualityWeight = 1e3;

  TrackingResidual(const TractorTrailerModel& model, const PathIntegrator& integrator,
                   const Eigen::VectorXd& start, const Eigen::MatrixXd& reference,
                   const SeedFitOptions& options)
      : integrator(integrator),
        start(start),
        reference(reference),
        E(options.linear_equalities),
        end_weight(options.end_weight),
        n(model.num_states()),
        N(integrator.path_points()),
        q(static_cast<int>(E.rows())),
        D(n),
        data(integrator.CreateData(/*sensitivity=*/true)) {
    for (int i = 0; i < n; ++i) D[i] = i < 2 ? 1.0 / model.wheelbase() : 1.0;
  }

  int rows() const { return (N - 1) * n + q; }

  // |r|^2 at lam, the residuals into *r and, when J is not null, their
  // Jacobian into *J
  double operator()(const Eigen::VectorXd& lam, Eigen::VectorXd* r, Eigen::MatrixXd* J) {
    if (J) {
      integrator.IntegrateWithSensitivity(start, lam, &data);
    } else {
      integrator.Integrate(start, lam, &data);
    }
    for (int j = 1; j < N; ++j) {
      const double w = j == N - 1 ? end_weight : 1.0;
      for (int i = 0; i < n; ++i) {
        (*r)[(j - 1) * n + i] = w * D[i] * (data.states(i, j) - reference(i, j));
        if (J) J->row((j - 1) * n + i) = w * D[i] * data.sensitivity[j].row(i);
      }
    }
    if (q > 0) {
      r->tail(q) = kEqualityWeight * (E * lam);
      if (J) J->bottomRows(q) = kEqualityWeight * E;
    }
    return r->squaredNorm();
  }

  const PathIntegrator& integrator;
  const Eigen::VectorXd& start;
  const Eigen::MatrixXd& reference;
  const Eigen::MatrixXd& E;
  const double end_weight;
  const int n, N, q;
  Eigen::VectorXd D;
  PathData data;
};

// Levenberg-Marquardt on |r(lambda)|^2 from *lambda, at most `iterations`
// iterations
void TrackReference(TrackingResidual& residual, int iterations, Eigen::VectorXd* lambda_io) {
  Eigen::VectorXd& lambda = *lambda_io;
  const int P = residual.integrator.num_parameters();
  Eigen::VectorXd r(residual.rows()), r_try(residual.rows());
  Eigen::MatrixXd J(residual.rows(), P);
  double cost = residual(lambda, &r, &J);
  double mu = 1e-3;
  for (int it = 0; it < iterations && std::isfinite(cost); ++it) {
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::MatrixXd A = H;
      A.diagonal().array() += mu * (H.diagonal().array().maxCoeff() + 1e-12);
      const Eigen::VectorXd step = A.ldlt().solve(-g);
      const Eigen::VectorXd trial = lambda + step;
      const double c = residual(trial, &r_try, nullptr);
      if (std::isfinite(c) && c < cost) {
        lambda = trial;
        improved = true;
        mu = std::max(mu / 3, 1e-9);
      } else {
        mu *= 10;
      }
    }
    if (!improved) break;
    const double previous = cost;
    cost = residual(lambda, &r, &J);
    if (previous - cost < 1e-4 * previous) break;
  }
}

}  // namespace

bool SeedFitOptions::IsValid(std::string* error) const {
  if (tracking_iterations < 0)
    return Invalid(error, "tracking_iterations: expected a non-negative integer, got " +
                              std::to_string(tracking_iterations));
  if (!(end_weight > 0) || !std::isfinite(end_weight))
    return Invalid(error,
                   "end_weight: expected a positive number, got " + FormatNumber(end_weight));
  return true;
}

Eigen::VectorXd FitSearchSeed(const std::vector<SearchSegment>& segments,
                              const TractorTrailerModel& model, const Eigen::VectorXd& start,
                              const Eigen::VectorXd& goal, const PathIntegrator& integrator,
                              const SeedFitOptions& options) {
  if (segments.empty()) throw std::invalid_argument("FitSearchSeed: no segments");
  if (std::string e; !options.IsValid(&e)) throw std::invalid_argument("SeedFitOptions: " + e);
  if (options.linear_equalities.rows() > 0 &&
      options.linear_equalities.cols() != integrator.num_parameters())
    throw std::invalid_argument("SeedFitOptions: linear_equalities: expected " +
                                std::to_string(integrator.num_parameters()) + " columns");
  // the time law of the segments, and its inputs fitted to the basis
  const TimeLaw law(segments, model, start, goal);
  Eigen::VectorXd lambda = FitTimeLaw(law, integrator.basis(), model.num_inputs());
  if (options.tracking_iterations == 0) return lambda;
  // the path fitted to the path the time law drives
  const Eigen::MatrixXd reference = TrackingReference(law, model, integrator);
  TrackingResidual residual(model, integrator, start, reference, options);
  TrackReference(residual, options.tracking_iterations, &lambda);
  return lambda;
}

}  // namespace pathwarp
