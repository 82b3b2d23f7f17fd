#include "pathwarp/planner/path_integrator.h"

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>

namespace pathwarp {
namespace {

struct TableCache {
  struct Entry {
    int harmonics = 0, nodes = 0;
    std::shared_ptr<const Eigen::MatrixXd> table;
    std::uint64_t used = 0;  // the cache's clock at the last lookup
  };
  std::mutex mutex;
  std::vector<Entry> entries;
  size_t bytes = 0;
  std::uint64_t clock = 0;

  // the table of (harmonics, nodes), marked as used now, or null; under the
  // lock
  std::shared_ptr<const Eigen::MatrixXd> Find(int harmonics, int nodes) {
    for (Entry& e : entries) {
      if (e.harmonics == harmonics && e.nodes == nodes) {
        e.used = ++clock;
        return e.table;
      }
    }
    return nullptr;
  }
};

// never destroyed: a thread still planning while the process exits finds
// it whole
TableCache& Tables() {
  static TableCache& cache = *new TableCache;
  return cache;
}

size_t TableBytes(const Eigen::MatrixXd& table) {
  return sizeof(double) * static_cast<size_t>(table.size());
}

}  // namespace

std::shared_ptr<const Eigen::MatrixXd> BasisTable(const FourierBasis& basis, int nodes) {
  if (nodes < 2) throw std::invalid_argument("BasisTable: nodes must be >= 2");
  TableCache& cache = Tables();
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    if (auto found = cache.Find(basis.harmonics(), nodes)) return found;
  }
  // made outside the lock (another thread may make the same one meanwhile:
  // the first stored wins, both are the same numbers)
  auto table = std::make_shared<Eigen::MatrixXd>(basis.size(), nodes);
  for (int i = 0; i < nodes; ++i)
    basis.Evaluate(static_cast<double>(i) / (nodes - 1), table->col(i));
  std::lock_guard<std::mutex> lock(cache.mutex);
  if (auto found = cache.Find(basis.harmonics(), nodes)) return found;
  const size_t bytes = TableBytes(*table);
  if (bytes > kBasisTableCacheBytes) return table;  // never kept: evict nothing for it
  while (!cache.entries.empty() && cache.bytes + bytes > kBasisTableCacheBytes) {
    auto oldest = std::min_element(
        cache.entries.begin(), cache.entries.end(),
        [](const TableCache::Entry& a, const TableCache::Entry& b) { return a.used < b.used; });
    cache.bytes -= TableBytes(*oldest->table);
    cache.entries.erase(oldest);
  }
  cache.entries.push_back({basis.harmonics(), nodes, table, ++cache.clock});
  cache.bytes += bytes;
  return table;
}

PathIntegrator::PathIntegrator(const KinematicModel& model, int harmonics, int path_points,
                               int substeps)
    : model_(&model), basis_(harmonics), path_points_(path_points), substeps_(substeps) {
  if (path_points < 2) throw std::invalid_argument("path_points must be >= 2");
  if (substeps < 1) throw std::invalid_argument("substeps must be >= 1");
  // the basis at every RK4 node (half steps), shared by all integrations
  phi_nodes_ = BasisTable(basis_, 2 * (path_points_ - 1) * substeps_ + 1);
}

PathData PathIntegrator::CreateData(bool sensitivity) const {
  const int n = num_states(), m = num_inputs(), P = num_parameters();
  PathData d;
  d.states.setZero(n, path_points_);
  d.inputs.setZero(m, path_points_);
  if (sensitivity) d.sensitivity.assign(path_points_, Eigen::MatrixXd::Zero(n, P));
  d.u.setZero(m);
  for (Eigen::VectorXd* v : {&d.x, &d.xs, &d.k1, &d.k2, &d.k3, &d.k4}) v->setZero(n);
  d.S.setZero(n, P);
  d.S_next.setZero(n, P);
  d.C.setZero(n, 3);
  for (Eigen::MatrixXd* A :
       {&d.A1, &d.A2, &d.A3, &d.A4, &d.T, &d.Pm, &d.Q21, &d.Q31, &d.Q32, &d.Q41, &d.Q42, &d.W}) {
    A->setZero(n, n);
  }
  for (Eigen::MatrixXd* B : {&d.B1, &d.B2, &d.B3, &d.B4, &d.WB1, &d.WB2, &d.WB4}) B->setZero(n, m);
  return d;
}

void PathIntegrator::SetExtraSamples(std::vector<int> steps, PathData* d) const {
  const int last = (path_points_ - 1) * substeps_;
  for (int k : steps) {
    if (k < 1 || k > last) {
      throw std::invalid_argument("PathIntegrator: extra sample step " + std::to_string(k) +
                                  " outside [1, " + std::to_string(last) + "]");
    }
  }
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  const int E = static_cast<int>(steps.size());
  d->extra_steps = std::move(steps);
  d->extra_states.setZero(num_states(), E);
  if (!d->sensitivity.empty()) {
    d->extra_sensitivity.assign(E, Eigen::MatrixXd::Zero(num_states(), num_parameters()));
  } else {
    d->extra_sensitivity.clear();
  }
}

void PathIntegrator::Inputs(const Eigen::VectorXd& lambda, double t,
                            Eigen::Ref<Eigen::VectorXd> phi, Eigen::Ref<Eigen::VectorXd> u) const {
  const int M = basis_.size();
  basis_.Evaluate(t, phi);
  for (int i = 0; i < num_inputs(); ++i) u[i] = lambda.segment(i * M, M).dot(phi);
}

void PathIntegrator::NodeInputs(const Eigen::VectorXd& lambda, int node, Eigen::VectorXd* u) const {
  const int M = basis_.size();
  for (int i = 0; i < num_inputs(); ++i)
    (*u)[i] = lambda.segment(i * M, M).dot(phi_nodes_->col(node));
}

// Classical RK4 on x, and the exact derivative of that discrete map for S.
// With stage linearizations A_s, B_s and b_s = B_s dU_s/dlambda, the RK4
// stages K_s = A_s Z_s + b_s of the sensitivity are linear in S, so one step
// is S+ = T S + sum_s W_s b_s with n x n matrices
//   P1 = A1, P2 = A2 (I + h/2 P1), P3 = A3 (I + h/2 P2), P4 = A4 (I + h P3),
//   T  = I + h/6 (P1 + 2 P2 + 2 P3 + P4),
//   W1 = h/6 (I + 2 Q21 + 2 Q31 + Q41), W2 = h/6 (2 I + 2 Q32 + Q42),
//   W3 = h/6 (2 I + h A4), W4 = h/6 I,
// Q21 = h/2 A2, Q31 = h/2 A3 Q21, Q32 = h/2 A3, Q41 = h A4 Q31, Q42 = h A4 Q32.
// This reassociation costs n^2 P + 3 n P per step instead of 4 (n^2 + n) P
// for differentiating stage by stage, and gives the same numbers.
template <bool kSensitivity>
void PathIntegrator::StateStep(const Eigen::VectorXd& lambda, int node, double h,
                               PathData* d) const {
  const KinematicModel& f = *model_;
  Eigen::MatrixXd* A1 = kSensitivity ? &d->A1 : nullptr;
  Eigen::MatrixXd* A2 = kSensitivity ? &d->A2 : nullptr;
  Eigen::MatrixXd* A3 = kSensitivity ? &d->A3 : nullptr;
  Eigen::MatrixXd* A4 = kSensitivity ? &d->A4 : nullptr;
  Eigen::MatrixXd* B1 = kSensitivity ? &d->B1 : nullptr;
  Eigen::MatrixXd* B2 = kSensitivity ? &d->B2 : nullptr;
  Eigen::MatrixXd* B3 = kSensitivity ? &d->B3 : nullptr;
  Eigen::MatrixXd* B4 = kSensitivity ? &d->B4 : nullptr;
  NodeInputs(lambda, node, &d->u);
  f.Evaluate(d->x, d->u, d->k1, A1, B1);
  NodeInputs(lambda, node + 1, &d->u);
  d->xs = d->x + 0.5 * h * d->k1;
  f.Evaluate(d->xs, d->u, d->k2, A2, B2);
  d->xs = d->x + 0.5 * h * d->k2;
  f.Evaluate(d->xs, d->u, d->k3, A3, B3);
  NodeInputs(lambda, node + 2, &d->u);
  d->xs = d->x + h * d->k3;
  f.Evaluate(d->xs, d->u, d->k4, A4, B4);
  d->x += (h / 6.0) * (d->k1 + 2.0 * d->k2 + 2.0 * d->k3 + d->k4);
}

void PathIntegrator::SensitivityStep(int node, double h, PathData* d) const {
  const int n = num_states(), m = num_inputs(), M = basis_.size();
  const auto I = Eigen::MatrixXd::Identity(n, n);
  // T = I + h/6 (P1 + 2 P2 + 2 P3 + P4), accumulated in d->T
  d->T = d->A1;                                                    // P1
  d->Pm.noalias() = d->A2 + (0.5 * h) * d->A2.lazyProduct(d->A1);  // P2
  d->T += 2.0 * d->Pm;
  d->W.noalias() = d->A3 + (0.5 * h) * d->A3.lazyProduct(d->Pm);  // P3
  d->T += 2.0 * d->W;
  d->Pm.noalias() = d->A4 + h * d->A4.lazyProduct(d->W);  // P4
  d->T += d->Pm;
  d->T *= h / 6.0;
  d->T += I;
  // input weights
  d->Q21 = (0.5 * h) * d->A2;
  d->Q31.noalias() = (0.5 * h) * d->A3.lazyProduct(d->Q21);
  d->Q32 = (0.5 * h) * d->A3;
  d->Q41.noalias() = h * d->A4.lazyProduct(d->Q31);
  d->Q42.noalias() = h * d->A4.lazyProduct(d->Q32);
  d->W = I + 2.0 * d->Q21 + 2.0 * d->Q31 + d->Q41;
  d->WB1.noalias() = (h / 6.0) * d->W.lazyProduct(d->B1);
  d->W = 2.0 * I + 2.0 * d->Q32 + d->Q42;
  d->WB2.noalias() = (h / 6.0) * d->W.lazyProduct(d->B2);
  d->W = 2.0 * I + h * d->A4;
  d->WB2.noalias() += (h / 6.0) * d->W.lazyProduct(d->B3);  // stages 2 and 3 share phi(t + h/2)
  d->WB4 = (h / 6.0) * d->B4;
  // S <- T S + sum_s WB_s phi_s^T, block by block: one n x 3 by 3 x M
  // product per input over the nodes t, t + h/2, t + h
  d->S_next.noalias() = d->T.lazyProduct(d->S);
  d->S.swap(d->S_next);
  const auto phi3 = phi_nodes_->middleCols(node, 3).transpose();
  for (int i = 0; i < m; ++i) {
    d->C.col(0) = d->WB1.col(i);
    d->C.col(1) = d->WB2.col(i);
    d->C.col(2) = d->WB4.col(i);
    d->S.middleCols(i * M, M).noalias() += d->C.lazyProduct(phi3);
  }
}

template <bool kSensitivity>
void PathIntegrator::Run(const Eigen::Ref<const Eigen::VectorXd>& x0, const Eigen::VectorXd& lambda,
                         PathData* d) const {
  // sizes and buffers
  if (x0.size() != num_states() || lambda.size() != num_parameters()) {
    throw std::invalid_argument("PathIntegrator: wrong x0 or lambda size");
  }
  if (kSensitivity && static_cast<int>(d->sensitivity.size()) != path_points_) {
    throw std::invalid_argument("PathIntegrator: the workspace has no sensitivity buffers");
  }
  const int extras = static_cast<int>(d->extra_steps.size());
  if (kSensitivity && static_cast<int>(d->extra_sensitivity.size()) != extras) {
    throw std::invalid_argument("PathIntegrator: extra samples set without sensitivity buffers");
  }
  // the start
  const double h = 1.0 / ((path_points_ - 1) * substeps_);
  d->x = x0;
  if constexpr (kSensitivity) {
    d->S.setZero();
    d->sensitivity[0].setZero();
  }
  d->states.col(0) = d->x;
  NodeInputs(lambda, 0, &d->u);
  d->inputs.col(0) = d->u;
  // the steps, with the samples at the path points and the extra ones
  int e = 0;  // next extra sample
  for (int j = 0; j + 1 < path_points_; ++j) {
    for (int s = 0; s < substeps_; ++s) {
      const int node = 2 * (j * substeps_ + s);  // nodes: t, t + h/2, t + h
      StateStep<kSensitivity>(lambda, node, h, d);
      if constexpr (kSensitivity) SensitivityStep(node, h, d);
      const int k = j * substeps_ + s + 1;
      for (; e < extras && d->extra_steps[e] == k; ++e) {
        d->extra_states.col(e) = d->x;
        if constexpr (kSensitivity) d->extra_sensitivity[e] = d->S;
      }
    }
    d->states.col(j + 1) = d->x;
    if constexpr (kSensitivity) d->sensitivity[j + 1] = d->S;
    NodeInputs(lambda, 2 * (j + 1) * substeps_, &d->u);
    d->inputs.col(j + 1) = d->u;
  }
}

void PathIntegrator::Integrate(const Eigen::Ref<const Eigen::VectorXd>& x0,
                               const Eigen::VectorXd& lambda, PathData* data) const {
  Run<false>(x0, lambda, data);
}

void PathIntegrator::IntegrateWithSensitivity(const Eigen::Ref<const Eigen::VectorXd>& x0,
                                              const Eigen::VectorXd& lambda, PathData* data) const {
  Run<true>(x0, lambda, data);
}

}  // namespace pathwarp
