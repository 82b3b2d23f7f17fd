#include "pathwarp/planner/path_problem.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pathwarp {

double WrappedDifference(const KinematicModel& model, int i, double x, double y) {
  double d = x - y;
  if (model.IsPeriodic(i)) {
    constexpr double kTwoPi = 2 * std::numbers::pi;
    d = std::remainder(d, kTwoPi);  // in [-pi, pi]
  }
  return d;
}

PathProblem::PathProblem(const PathIntegrator& integrator, Eigen::VectorXd x0, Eigen::VectorXd goal,
                         std::vector<const PathConstraint*> constraints)
    : integrator_(&integrator),
      x0_(std::move(x0)),
      goal_(std::move(goal)),
      constraints_(std::move(constraints)),
      E_(0, integrator.num_parameters()) {
  const int n = integrator.num_states();
  if (x0_.size() != n || goal_.size() != n) {
    throw std::invalid_argument("PathProblem: start and goal need " + std::to_string(n) +
                                " components");
  }
  for (const PathConstraint* c : constraints_) num_penalty_rows_ += c->num_rows();
}

void PathProblem::SetLinearEqualities(Eigen::MatrixXd E) {
  if (E.cols() != num_parameters()) throw std::invalid_argument("E has the wrong column count");
  E_ = std::move(E);
}

PathWorkspace PathProblem::CreateWorkspace() const {
  PathWorkspace ws;
  ws.path = integrator_->CreateData();
  const int n = integrator_->num_states();
  ws.c.setZero(num_penalty_rows_);
  ws.dc.setZero(num_penalty_rows_, n);
  ws.D.setZero(num_penalty_rows_, n);
  return ws;
}

PathMetrics PathProblem::Evaluate(const Eigen::VectorXd& lambda, PathWorkspace* ws,
                                  Eigen::Ref<Eigen::VectorXd> r,
                                  Eigen::Ref<Eigen::MatrixXd>* G_or_null) const {
  const bool jac = G_or_null != nullptr;
  const KinematicModel& model = integrator_->model();
  const int n = integrator_->num_states(), N = integrator_->path_points();
  const int p = num_penalty_rows_, q = num_linear_rows();
  if (jac) {
    integrator_->IntegrateWithSensitivity(x0_, lambda, &ws->path);
  } else {
    integrator_->Integrate(x0_, lambda, &ws->path);
  }
  PathMetrics m;

  // end-point rows
  for (int i = 0; i < n; ++i) {
    r[i] = WrappedDifference(model, i, ws->path.states(i, N - 1), goal_[i]);
    m.end_point_error = std::max(m.end_point_error, std::abs(r[i]));
  }
  if (jac) G_or_null->topRows(n) = ws->path.sensitivity[N - 1];

  // penalty rows: z = gamma sum_j g(c(x_j)), dz = gamma sum_j g'(c) dc/dx S_j
  auto z = r.segment(n, p);
  z.setZero();
  if (jac) G_or_null->middleRows(n, p).setZero();
  for (int j = 0; j < N && p > 0; ++j) {
    int row = 0;
    for (const PathConstraint* con : constraints_) {
      const int k = con->num_rows();
      con->Evaluate(ws->path.states.col(j), ws->c.segment(row, k), ws->dc.middleRows(row, k), jac);
      row += k;
    }
    bool active = false;
    row = 0;
    for (const PathConstraint* con : constraints_) {
      for (int k = 0; k < con->num_rows(); ++k, ++row) {
        const double c = ws->c[row];
        m.max_violation = std::max(m.max_violation, c);
        double dg = 0;
        const double inv_scale = 1.0 / con->penalty_scale();
        z[row] +=
            con->weight() * ExteriorPenalty((c + con->margin()) * inv_scale, jac ? &dg : nullptr);
        if (jac) {
          ws->D.row(row) = (con->weight() * dg * inv_scale) * ws->dc.row(row);
          active = active || dg != 0;
        }
      }
    }
    if (jac && active) G_or_null->middleRows(n, p).noalias() += ws->D * ws->path.sensitivity[j];
  }

  // linear equality rows
  if (q > 0) {
    r.tail(q).noalias() = E_ * lambda;
    if (jac) G_or_null->bottomRows(q) = E_;
  }
  m.residual_norm = r.norm();
  return m;
}

PathMetrics PathProblem::Residual(const Eigen::VectorXd& lambda, PathWorkspace* ws,
                                  Eigen::Ref<Eigen::VectorXd> r) const {
  return Evaluate(lambda, ws, r, nullptr);
}

PathMetrics PathProblem::ResidualAndJacobian(const Eigen::VectorXd& lambda, PathWorkspace* ws,
                                             Eigen::Ref<Eigen::VectorXd> r,
                                             Eigen::Ref<Eigen::MatrixXd> G) const {
  if (G.rows() != num_residuals() || G.cols() != num_parameters()) {
    throw std::invalid_argument("PathProblem: G has the wrong size");
  }
  return Evaluate(lambda, ws, r, &G);
}

Eigen::MatrixXd PathProblem::ConstraintValues(const PathData& path) const {
  const int N = static_cast<int>(path.states.cols());
  Eigen::MatrixXd values(num_penalty_rows_, N);
  Eigen::MatrixXd dc(num_penalty_rows_, integrator_->num_states());
  for (int j = 0; j < N; ++j) {
    int row = 0;
    for (const PathConstraint* con : constraints_) {
      const int k = con->num_rows();
      con->Evaluate(path.states.col(j), values.col(j).segment(row, k), dc.middleRows(row, k),
                    false);
      row += k;
    }
  }
  return values;
}

}  // namespace pathwarp
