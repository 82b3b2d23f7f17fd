// The map lambda -> path: integrates x' = f(x) u(t), u(t) = Lambda phi(t),
// from x(0) = x0 over t in [0, 1] with classical Runge-Kutta (RK4), and the
// forward sensitivity S(t) = dx(t)/dlambda alongside it.
//
// The sensitivity is the exact derivative of the discrete RK4 map (each stage
// differentiated: K = A(x_s) S_s + B(x_s) dU/dlambda), so it matches finite
// differences of the integrated path to rounding error, and the Newton steps
// see the Jacobian of the function they are solving. Forward sensitivities
// are chosen over an adjoint pass because every path point's dx_j/dlambda is
// needed (path constraints, later the replay's linearization), which a single
// adjoint sweep would not give; their cost, 4 (n^2 + n m) P per RK4 step, is
// a few milliseconds at most for the vehicles here (docs/performance.md).
#ifndef PATHWARP_PLANNER_PATH_INTEGRATOR_H_
#define PATHWARP_PLANNER_PATH_INTEGRATOR_H_

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "pathwarp/planner/fourier_basis.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

// Coefficient layout: lambda (P = m M) stacks the rows of the m x M matrix
// Lambda, i.e. lambda[i * M + k] multiplies phi_k in input i.

// Mutable workspace of a PathIntegrator (Pinocchio-style Data): results and
// scratch; create one per thread with PathIntegrator::CreateData().
struct PathData {
  Eigen::MatrixXd states;                    // n x N, column j = x(t_j)
  Eigen::MatrixXd inputs;                    // m x N, column j = u(t_j)
  std::vector<Eigen::MatrixXd> sensitivity;  // N matrices n x P: dx(t_j)/dlambda
  // extra samples between the path points (the exchange method of the
  // continuous-time constraints, see PathIntegrator::SetExtraSamples): the
  // RK4 step indices k, increasing, each sample the state after step k, at
  // time k / ((N - 1) substeps)
  std::vector<int> extra_steps;
  Eigen::MatrixXd extra_states;                    // n x E
  std::vector<Eigen::MatrixXd> extra_sensitivity;  // E matrices n x P (with sensitivity)
  // scratch
  Eigen::VectorXd u, x, xs, k1, k2, k3, k4;
  Eigen::MatrixXd S, S_next, C, A1, A2, A3, A4, B1, B2, B3, B4, T, Pm, Q21, Q31, Q32, Q41, Q42, W,
      WB1, WB2, WB4;
};

class PathIntegrator {
 public:
  // path_points N >= 2 evenly spaced in [0, 1]; substeps >= 1 RK4 steps
  // between consecutive path points. The model must outlive the integrator.
  // The basis at the RK4 nodes comes from a process-wide table shared by
  // every integrator with the same harmonics and node count (BasisTable).
  PathIntegrator(const KinematicModel& model, int harmonics, int path_points, int substeps);

  const KinematicModel& model() const { return *model_; }
  const FourierBasis& basis() const { return basis_; }
  int num_states() const { return model_->num_states(); }
  int num_inputs() const { return model_->num_inputs(); }
  int num_parameters() const { return num_inputs() * basis_.size(); }
  int path_points() const { return path_points_; }
  int substeps() const { return substeps_; }
  double path_time(int j) const { return static_cast<double>(j) / (path_points_ - 1); }

  // A workspace; without `sensitivity` it holds no dx/dlambda matrices and
  // serves Integrate() only (the dense check integrates 1001 points).
  PathData CreateData(bool sensitivity = true) const;

  // Asks `data` to record the states (and, when it has sensitivity buffers,
  // the sensitivities) after the RK4 steps `steps` too, each in
  // [1, (N - 1) substeps]; duplicates are dropped. Throws
  // std::invalid_argument for a step out of range. Allocates (once).
  void SetExtraSamples(std::vector<int> steps, PathData* data) const;
  // Normalized time of RK4 step k.
  double step_time(int k) const {
    return static_cast<double>(k) / ((path_points_ - 1) * substeps_);
  }

  // Fills data->states and data->inputs. Allocates nothing.
  void Integrate(const Eigen::Ref<const Eigen::VectorXd>& x0, const Eigen::VectorXd& lambda,
                 PathData* data) const;
  // Also fills data->sensitivity. Allocates nothing.
  void IntegrateWithSensitivity(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                const Eigen::VectorXd& lambda, PathData* data) const;

  // u(t) = Lambda phi(t); phi is scratch of size M.
  void Inputs(const Eigen::VectorXd& lambda, double t, Eigen::Ref<Eigen::VectorXd> phi,
              Eigen::Ref<Eigen::VectorXd> u) const;

 private:
  template <bool kSensitivity>
  void Run(const Eigen::Ref<const Eigen::VectorXd>& x0, const Eigen::VectorXd& lambda,
           PathData* d) const;
  // u at half-step node `node` of the fixed grid
  void NodeInputs(const Eigen::VectorXd& lambda, int node, Eigen::VectorXd* u) const;
  // one RK4 step of the state from the basis node `node` (t, t + h/2, t + h
  // at node, node + 1, node + 2); with the stage linearizations when
  // kSensitivity
  template <bool kSensitivity>
  void StateStep(const Eigen::VectorXd& lambda, int node, double h, PathData* d) const;
  // the same step's S <- T S + sum_s W_s B_s phi_s^T, from the stage
  // linearizations of StateStep<true>
  void SensitivityStep(int node, double h, PathData* d) const;

  const KinematicModel* model_;
  FourierBasis basis_;
  int path_points_;
  int substeps_;
  // M x (2 (N-1) substeps + 1): phi at every half step (shared, read-only)
  std::shared_ptr<const Eigen::MatrixXd> phi_nodes_;
};

// phi(i / (nodes - 1)) for i = 0 .. nodes - 1 in the columns of an M x nodes
// matrix, the same numbers as FourierBasis::Evaluate gives. Tables are kept
// for reuse up to kBasisTableCacheBytes in all (least recently used out; a
// table larger than that is made for its caller alone), so
// that the dense check's integrators (a 0.66 MB table at 1001 path points
// and 20 harmonics, made at every check) do not take fresh pages from the
// kernel each time. Thread-safe; the tables are immutable.
constexpr size_t kBasisTableCacheBytes = size_t{64} << 20;
std::shared_ptr<const Eigen::MatrixXd> BasisTable(const FourierBasis& basis, int nodes);

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PATH_INTEGRATOR_H_
