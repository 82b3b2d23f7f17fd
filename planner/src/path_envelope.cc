#include "pathwarp/planner/path_envelope.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace pathwarp {

int NumEnvelopeAngles(const TractorTrailerModel& model) { return 1 + 2 * model.num_trailers(); }

double EnvelopeAngle(const TractorTrailerModel& model, const Eigen::MatrixXd& states, int i,
                     int j) {
  const int T = model.num_trailers();
  if (i == 0) return states(TractorTrailerModel::kSteering, j);
  if (i <= T) return states(model.heading_index(i - 1), j) - states(model.heading_index(i), j);
  const int a = model.trailer_steering_index(i - T);
  return a >= 0 ? states(a, j) : 0.0;
}

Eigen::VectorXd EnvelopePeaks(const TractorTrailerModel& model, const Eigen::MatrixXd& states) {
  Eigen::VectorXd peaks = Eigen::VectorXd::Zero(NumEnvelopeAngles(model));
  for (int j = 0; j < states.cols(); ++j)
    for (int i = 0; i < peaks.size(); ++i)
      peaks[i] = std::max(peaks[i], std::abs(EnvelopeAngle(model, states, i, j)));
  return peaks;
}

Eigen::VectorXd EnvelopeGradient(const TractorTrailerModel& model, const PathData& path, int i,
                                 int j) {
  const int T = model.num_trailers();
  const Eigen::MatrixXd& S = path.sensitivity[j];
  if (i == 0) return S.row(TractorTrailerModel::kSteering).transpose();
  if (i <= T)
    return (S.row(model.heading_index(i - 1)) - S.row(model.heading_index(i))).transpose();
  return S.row(model.trailer_steering_index(i - T)).transpose();
}

bool WorstEnvelopeExcess(const TractorTrailerModel& model, const Eigen::MatrixXd& states,
                         const Eigen::VectorXd& caps, int* angle, int* point) {
  double worst = 1e-9;
  bool found = false;
  for (int j = 0; j < states.cols(); ++j) {
    for (int i = 0; i < caps.size(); ++i) {
      const double excess = std::abs(EnvelopeAngle(model, states, i, j)) - caps[i];
      if (excess > worst) {
        worst = excess;
        *angle = i;
        *point = j;
        found = true;
      }
    }
  }
  return found;
}

Eigen::VectorXd EnvelopeCaps(const Scenario& s, const Eigen::VectorXd& peaks) {
  const int T = s.vehicle.num_trailers();
  Eigen::VectorXd caps = peaks;
  const auto cap = [&](const std::optional<double>& limit, double physical, int i) {
    if (limit) {
      caps[i] = std::numeric_limits<double>::infinity();
    } else if (physical > 0) {
      caps[i] = std::max(caps[i], physical);
    }
  };
  cap(s.limits.steering, s.vehicle.tractor.max_steering, 0);
  for (int k = 1; k <= T; ++k) {
    cap(s.limits.jackknife, 0, k);
    cap(s.limits.trailer_steering, s.vehicle.trailers[k - 1].max_steering, T + k);
  }
  return caps;
}

Eigen::VectorXd WheelCaps(const Scenario& s, const TractorTrailerModel& model,
                          const Eigen::MatrixXd& reference_states, BodyMotionWork* work) {
  const int T = model.num_trailers();
  Eigen::VectorXd caps = Eigen::VectorXd::Constant(T + 1, std::numeric_limits<double>::infinity());
  for (int k = 1; k <= T; ++k) {
    const TrailerGeometry& g = s.vehicle.trailers[k - 1];
    const double range = g.max_steering > 0          ? g.max_steering
                         : s.limits.trailer_steering ? std::abs(*s.limits.trailer_steering)
                                                     : 0.0;
    if (model.trailer_steering_index(k) < 0 || !(range > 0)) continue;
    const double track = g.track > 0 ? g.track : s.vehicle.tractor.track;
    const auto [inner, outer] = AckermannWheelAngles(g.length, track, range);
    caps[k] = std::max(std::abs(inner), std::abs(outer)) + s.planner.tolerance;
    for (int j = 0; j < reference_states.cols(); ++j)
      caps[k] =
          std::max(caps[k], TrailerWheelAngle(model, reference_states.col(j), k, track, work));
  }
  return caps;
}

bool WheelsOutside(const Scenario& s, const TractorTrailerModel& model,
                   const Eigen::MatrixXd& states, const Eigen::VectorXd& caps,
                   BodyMotionWork* work) {
  for (int k = 1; k < caps.size(); ++k) {
    if (!std::isfinite(caps[k])) continue;
    const TrailerGeometry& g = s.vehicle.trailers[k - 1];
    const double track = g.track > 0 ? g.track : s.vehicle.tractor.track;
    for (int j = 0; j < states.cols(); ++j) {
      if (TrailerWheelAngle(model, states.col(j), k, track, work) > caps[k] + 1e-9) return true;
    }
  }
  return false;
}

}  // namespace pathwarp
