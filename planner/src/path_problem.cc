#include "pathwarp/planner/path_problem.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pathwarp/planner/math_util.h"

namespace pathwarp {

double WrappedDifference(const KinematicModel& model, int i, double x, double y) {
  double d = x - y;
  if (model.IsPeriodic(i)) {
    d = WrapAngle(d);  // in [-pi, pi]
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

void PathProblem::SetExtraSamples(std::vector<int> steps) {
  PathData probe;
  integrator_->SetExtraSamples(steps, &probe);  // validates, sorts, dedupes
  extra_steps_ = std::move(probe.extra_steps);
}

PathWorkspace PathProblem::CreateWorkspace() const {
  PathWorkspace ws;
  ws.path = integrator_->CreateData();
  if (!extra_steps_.empty()) integrator_->SetExtraSamples(extra_steps_, &ws.path);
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

  // penalty rows: z = gamma sum_j g(c(x_j)), dz = gamma sum_j g'(c) dc/dx S_j,
  // over the path points and the extra samples
  auto z = r.segment(n, p);
  z.setZero();
  if (jac) G_or_null->middleRows(n, p).setZero();
  if (p > 0) {
    for (int j = 0; j < N; ++j) {
      AddSample(ws->path.states.col(j), jac ? &ws->path.sensitivity[j] : nullptr, ws, z, G_or_null,
                &m);
    }
    for (int e = 0; e < static_cast<int>(ws->path.extra_steps.size()); ++e) {
      AddSample(ws->path.extra_states.col(e), jac ? &ws->path.extra_sensitivity[e] : nullptr, ws, z,
                G_or_null, &m);
    }
  }

  // linear equality rows
  if (q > 0) {
    r.tail(q).noalias() = E_ * lambda;
    if (jac) G_or_null->bottomRows(q) = E_;
  }
  m.residual_norm = r.norm();
  return m;
}

void PathProblem::AddSample(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::MatrixXd* S,
                            PathWorkspace* ws, Eigen::Ref<Eigen::VectorXd> z,
                            Eigen::Ref<Eigen::MatrixXd>* G, PathMetrics* m) const {
  const bool jac = G != nullptr;
  const int n = integrator_->num_states(), p = num_penalty_rows_;
  int row = 0;
  for (const PathConstraint* con : constraints_) {
    const int k = con->num_rows();
    con->Evaluate(x, ws->c.segment(row, k), ws->dc.middleRows(row, k), jac);
    row += k;
  }
  bool active = false;
  row = 0;
  for (const PathConstraint* con : constraints_) {
    const double inv_scale = 1.0 / con->penalty_scale();
    for (int k = 0; k < con->num_rows(); ++k, ++row) {
      const double c = ws->c[row];
      m->max_violation = std::max(m->max_violation, c);
      if (con->hard()) {
        m->max_hard_violation = std::max(m->max_hard_violation, c);
        m->max_hard_value = std::max(m->max_hard_value, c);
      }
      double dg = 0;
      z[row] +=
          con->weight() * ExteriorPenalty((c + con->margin()) * inv_scale, jac ? &dg : nullptr);
      if (jac) {
        ws->D.row(row) = (con->weight() * dg * inv_scale) * ws->dc.row(row);
        active = active || dg != 0;
      }
    }
  }
  if (jac && active) G->middleRows(n, p).noalias() += ws->D * (*S);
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
