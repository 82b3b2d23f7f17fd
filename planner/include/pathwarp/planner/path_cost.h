// The cost of the optimization stage (path_optimizer.h): planner.objective's
// weighted terms of a path and their analytic gradient.
//
// The cost J(lambda) = sum_k w_k T_k(lambda) / n_k, with the terms T_k on the
// path points t_j of the refiner's integrator (h = 1 / (N - 1)):
//   length          sum_j rho(p_{j+1} - p_j), p the tractor's rear-axle
//                   midpoint, rho(d) = sqrt(|d|^2 + eps^2) - eps, eps = 1e-6 wheelbase
//   trailer_length  the same for the last trailer's axle midpoint
//   cusps           sum_j rho_c(s_{j+1} - s_j) / 2 with s_j = tanh(u1_j / u_eps),
//                   u_eps = 25 % of the reference plan's mean |u1|, rho_c as rho
//                   with eps = 0.001:
//                   each change of direction counts about 1 (the rest-to-rest
//                   ends add a constant 1)
//   cusp_sharpness  sum_j rho_c(s_{j+1} - s_j) / 2 (phi_j^2 + phi_{j+1}^2) / 2:
//                   the steering angle squared where the direction changes
//   steering_effort sum_j w_j |u_{2..m}(t_j)|^2, trapezoid weights w_j (the
//                   integral of the squared steering rates over normalized time)
//   peak_steering_rate (sum_j w_j sum_i (u_ij^2 + e^2)^{p/2})^{1/p}, p = 16,
//                   over the steering-rate inputs i >= 1 (a smooth maximum)
// and the normalizers n_k = max(T_k(lambda_0), floor_k) fixed at the
// feasibility-only plan lambda_0 (floors: a wheelbase for the lengths, 1 for
// the cusps, 0.01 rad^2 for the sharpness, 1 rad^2 for the effort and 1 rad
// for the peak rate), so that the weights are unitless. The analytic gradient
// uses the integrator's forward sensitivities (tested against finite
// differences in tests/planner/path_optimizer_test.cc).
#ifndef PATHWARP_PLANNER_PATH_COST_H_
#define PATHWARP_PLANNER_PATH_COST_H_

#include <Eigen/Core>

#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

// Workspace of PathCost::Evaluate (create one per thread).
struct PathCostWorkspace {
  PathData path;
  Eigen::VectorXd phi, u;
  Eigen::Matrix<double, 2, Eigen::Dynamic> dp_dx;
  Eigen::MatrixXd positions;  // 2 x N of the body being measured
  Eigen::MatrixXd dpos;       // 2 x P per path point (reused)
  Eigen::MatrixXd dpos_prev;
};

class PathCost {
 public:
  // `integrator` (of `model`) must outlive the cost. The normalizers come
  // from `reference` (the feasibility-only plan, P coefficients).
  PathCost(const TractorTrailerModel& model, const PathIntegrator& integrator,
           const ObjectiveSettings& weights, Eigen::VectorXd x0, const Eigen::VectorXd& reference);

  PathCostWorkspace CreateWorkspace() const;

  // The terms and J at lambda; when `gradient` is not null it receives dJ/dlambda
  // (P, resized on first use). Allocates nothing after the first call.
  ObjectiveTerms Evaluate(const Eigen::VectorXd& lambda, PathCostWorkspace* ws,
                          Eigen::VectorXd* gradient = nullptr) const;

  const ObjectiveTerms& normalizers() const { return norm_; }

 private:
  ObjectiveTerms Terms(const Eigen::VectorXd& lambda, PathCostWorkspace* ws,
                       Eigen::VectorXd* gradient) const;
  // polygon length of body b's axle midpoint; adds weight * dL/dlambda
  double BodyLength(int body, PathCostWorkspace* ws, double weight,
                    Eigen::VectorXd* gradient) const;

  const TractorTrailerModel* model_;
  const PathIntegrator* integrator_;
  ObjectiveSettings weights_;
  Eigen::VectorXd x0_;
  double length_eps_ = 0;  // rho's smoothing, scenario units
  double speed_eps_ = 0;   // u_eps of the direction indicator
  ObjectiveTerms norm_;    // n_k (cost unused)
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PATH_COST_H_
