// How much shorter any plan of a problem could be: a lower bound on the
// tractor's rear-axle path length of every path between two states whose
// angles stay within an envelope, whatever the obstacles (they only add
// constraints). pathwarp_optimizer_bench reports it as `bound` and `room`.
//
// Three arguments; the bound is the largest:
//   tractor         the tractor alone is a car: no rear-axle path with
//                   |steering| <= phi is shorter than the Reeds-Shepp
//                   distance at the turning radius L / tan(phi).
//   trailer K pose  trailer K's axle midpoint P_k and heading theta_k, as the
//                   point (P_k, l_k theta_k) of R^3, move at most G_k times
//                   as fast as the tractor's rear axle (G_k from the hitch
//                   offsets, lengths and the envelope, below), so the tractor
//                   drives at least the straight distance in R^3 between the
//                   trailer's start and end over G_k (the heading change
//                   wrapped to [0, pi]).
//   trailer K path  an unsteered trailer behind unsteered bodies has an axle
//                   path of curvature |tan(psi_k)| / l_k, psi_k the angle of
//                   its hitch's velocity to its axis, at most the jackknife
//                   angle plus atan(|d_k| kappa_{k-1}); below 1.5 rad the
//                   trailer's path is at least the Reeds-Shepp distance at
//                   that radius, and it moves at most |V_k| <= G'_k times the
//                   tractor's speed. (Angles of 1.5 rad or more bound nothing
//                   here: the tractor argument is then the straight
//                   distance, and the trailers' arguments stop.)
// The speed factors, with V_k the velocity of trailer k's hitch (a distance
// d_k behind the preceding axle) and s_k = sqrt(|P_k'|^2 + l_k^2 w_k^2):
//   |V_1| <= sqrt(1 + (d_1 tan(phi) / L)^2) v_0 (P_0' along the tractor's
//   axis, w_0 = v_0 tan(phi) / L); s_k = |V_k| for an unsteered trailer
//   (P_k' = (e_k . V_k) e_k, l_k w_k = n_k . V_k) and, with wheel angle
//   |alpha| <= a, s_k <= sqrt(1 + t^2 + t sqrt(1 + t^2)) |V_k|, t = tan(a)
//   (the largest eigenvalue of the quadratic form of s_k^2 in V_k's
//   components); |V_{k+1}| <= max(1, |d_{k+1}| / l_k) s_k behind an
//   unsteered trailer (P_k' perpendicular to n_k) and
//   sqrt(1 + (d_{k+1} / l_k)^2) s_k behind a steered one.
// Model and notation: TractorTrailerModel (vehicle_model.h).
#ifndef PATHWARP_TESTS_BENCHMARKS_LENGTH_BOUND_H_
#define PATHWARP_TESTS_BENCHMARKS_LENGTH_BOUND_H_

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "pathwarp/planner/scenario.h"

namespace pathwarp::bench {

// The angles every path the bound covers keeps to (radians): |steering|,
// |theta_{k-1} - theta_k| at every hitch (wrapped) and |alpha_k| of every
// steerable trailer. INFINITY: no bound on that angle.
struct AngleEnvelope {
  double steering = INFINITY, jackknife = INFINITY, trailer_steering = INFINITY;
};

struct LengthBound {
  double length = 0;   // the bound, scenario units: the largest argument's
  std::string by;      // "tractor", "trailer K pose" or "trailer K path"
  double tractor = 0;  // the tractor argument's bound alone
  struct Argument {
    std::string name;
    double length = 0;
  };
  std::vector<Argument> arguments;  // every argument that applies, in the order above
};

// The speed factors of trailer k (1-based, index k - 1) within an envelope,
// per unit of the tractor's rear-axle speed v_0 at every state within it:
// |V_k| <= hitch v_0, s_k <= speed v_0, and the curvature of its axle path at
// most `curvature` (INFINITY: no bound). The vector ends before the first
// steerable trailer when envelope.trailer_steering is 1.5 rad or more, and is
// empty when envelope.steering is (no factor is finite then). Throws
// std::invalid_argument for a negative or NaN envelope angle.
struct TrailerSpeedFactors {
  double hitch = 0, speed = 0, curvature = INFINITY;
};
std::vector<TrailerSpeedFactors> TrailerSpeeds(const VehicleGeometry& vehicle,
                                               const AngleEnvelope& envelope);

// The bound between states `from` and `to` (scenario.vehicle's state
// vectors) for scenario.vehicle within `envelope`. Throws
// std::invalid_argument for states of the wrong size or non-finite entries,
// and for a negative or NaN envelope angle.
LengthBound PathLengthBound(const VehicleGeometry& vehicle, const Eigen::VectorXd& from,
                            const Eigen::VectorXd& to, const AngleEnvelope& envelope);

// A path measured on evenly spaced points of normalized time: the tractor's
// rear-axle length (the sum of the chords) and the peaks of its angles.
struct PathTrace {
  double length = 0;
  AngleEnvelope peaks;  // each the largest |angle| over the points (0 without that angle)
  Eigen::VectorXd end;  // the state at the last point
};

// Integrates the plan's coefficients (inputs x (2K+1), as Plan::coefficients)
// from scenario.start on `points` evenly spaced points (RK4, one step each).
PathTrace TracePath(const Scenario& scenario, const Eigen::MatrixXd& coefficients,
                    int points = 1001);

}  // namespace pathwarp::bench

#endif  // PATHWARP_TESTS_BENCHMARKS_LENGTH_BOUND_H_
