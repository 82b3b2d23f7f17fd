#include "pathwarp/planner/optimization_stage.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/planner/elapsed.h"
#include "pathwarp/planner/path_optimizer.h"
#include "pathwarp/planner/seed_portfolio.h"

namespace pathwarp {

HybridAStarOptions LengthSearchOptions(int k, bool trailers, double time_limit_s) {
  HybridAStarOptions o;
  o.reverse_cost = 1.0;
  o.switch_per_width = 0.5;
  o.heuristic_weight = k == 0 ? 1.5 : trailers ? 2.0 : 1.0;
  o.time_limit_s = std::max(time_limit_s, 1e-3);
  return o;
}

namespace {

struct StartResult {
  OptimizeStart record;
  OptimizeSummary summary;
  Eigen::VectorXd lambda;
};

// One other start (LengthSearchOptions(k)) until `deadline`: search (half of
// the time left), fit, refine, descend, into *r.
void RunOtherStart(const PathRefiner& refiner, const PathRefiner& near,
                   const Eigen::VectorXd& reference, int k, SteadyClock::time_point deadline,
                   StartResult* r_out) {
  const auto ts = SteadyClock::now();
  const Scenario& s = refiner.scenario();
  StartResult& r = *r_out;
  const auto left = [&] {
    return std::chrono::duration<double>(deadline - SteadyClock::now()).count();
  };
  SearchSeed seed = MakeSearchSeed(
      near, LengthSearchOptions(k, refiner.model().num_trailers() > 0, 0.5 * left()));
  r.record.search_length = seed.search.length;
  // refined as the seed stage refines its search seeds, then `refiner`'s
  // own verdict (OptimizePath's precondition)
  RefineSummary rs;
  const auto refined = [&](const PathRefiner& by) {
    rs = by.Refine(&seed.lambda, std::max(left(), 1e-3));
    return rs.solver.status == SolverStatus::kConverged;
  };
  if (!seed.search.found) {
    r.record.message = "search: " + seed.search.message;
  } else if (!refined(near) || !refined(refiner)) {
    r.record.message = std::string("refinement: ") + SolverStatusName(rs.solver.status);
  } else {
    OptimizeOptions options;
    options.time_budget_s = std::max(left(), 1e-3);
    r.lambda = seed.lambda;
    r.summary = OptimizePath(refiner, s.planner.objective, reference, &r.lambda, options);
    if (r.summary.accepted == 0) {
      r.summary.end_point_error = rs.solver.end_point_error;
      r.summary.max_violation = rs.solver.max_violation;
    }
    r.record.message = r.summary.message;
    if (r.summary.message != kOptimizeStartOutside && r.summary.message != kOptimizeStartTooClose) {
      r.record.descended = true;
      r.record.cost = r.summary.after.cost;
      r.record.accepted = r.summary.accepted;
    }
  }
  r.record.time_ms = 1e3 * SecondsSince(ts);
}

// The other starts still to run: each thread of the stage takes the next one
// not taken (`next`) until none is left; after `deadline` a start taken is
// only recorded. A thread builds its narrow-scale refiner (the search
// seeds', kSearchSeedCollisionScale) when it takes its first start.
void RunOtherStarts(const PathRefiner& refiner, const Eigen::VectorXd& reference,
                    SteadyClock::time_point deadline, std::atomic<int>* next,
                    std::vector<StartResult>* out) {
  std::unique_ptr<PathRefiner> near;
  for (int k = (*next)++; k < static_cast<int>(out->size()); k = (*next)++) {
    StartResult& r = (*out)[k];
    r.record.start = "length-search-" + std::to_string(k + 1);
    if (SteadyClock::now() >= deadline) {
      r.record.message = "no time left";
      continue;
    }
    if (!near) {
      RefineOptions near_options;
      near_options.collision_scale_per_width = kSearchSeedCollisionScale;
      near = std::make_unique<PathRefiner>(refiner.scenario(), near_options);
    }
    RunOtherStart(refiner, *near, reference, k, deadline, &r);
  }
}

}  // namespace

void RunOptimizationStage(const PathRefiner& refiner, double time_left_s, Eigen::VectorXd* lambda,
                          Plan* plan) {
  const ObjectiveSettings& objective = refiner.scenario().planner.objective;
  if (plan->summary.status != SolverStatus::kConverged || !objective.enabled()) return;
  const PathIntegrator& integ = refiner.integrator();
  const int m = integ.num_inputs(), M = integ.basis().size();
  PathData data = integ.CreateData(/*sensitivity=*/false);
  integ.Integrate(refiner.scenario().start, *lambda, &data);
  plan->feasible_states = data.states.transpose();
  plan->feasible_coefficients.resize(m, M);
  for (int i = 0; i < m; ++i)
    plan->feasible_coefficients.row(i) = lambda->segment(i * M, M).transpose();
  const auto t0 = SteadyClock::now();
  const double budget_s = std::max(std::min(objective.time_budget, time_left_s), 1e-3);
  const Eigen::VectorXd reference = *lambda;
  // the other starts on a second thread, the feasibility-only plan's descent
  // here; then this thread takes the other starts not yet taken
  const auto deadline = t0 + std::chrono::duration_cast<SteadyClock::duration>(
                                 std::chrono::duration<double>(budget_s));
  std::vector<StartResult> results(objective.restarts);
  std::atomic<int> next{0};
  std::future<void> others;
  if (objective.restarts > 0) {
    others = std::async(std::launch::async, RunOtherStarts, std::cref(refiner),
                        std::cref(reference), deadline, &next, &results);
  }
  OptimizeOptions options;
  options.time_budget_s = budget_s;
  OptimizeSummary best = OptimizePath(refiner, objective, reference, lambda, options);
  RunOtherStarts(refiner, reference, deadline, &next, &results);
  if (others.valid()) others.get();
  OptimizeStart first;
  first.start = "feasible";
  first.descended = true;
  first.message = best.message;
  first.cost = best.after.cost;
  first.accepted = best.accepted;
  first.time_ms = best.time_ms;
  std::vector<OptimizeStart> starts = {first};
  const ObjectiveTerms before = best.before;
  bool changed = best.accepted > 0;
  for (StartResult& r : results) {
    if (r.record.descended && r.record.cost < best.after.cost) {
      best = std::move(r.summary);
      best.start = r.record.start;
      *lambda = std::move(r.lambda);
      changed = true;
    }
    starts.push_back(std::move(r.record));
  }
  best.before = before;
  best.starts = std::move(starts);
  best.time_ms = 1e3 * SecondsSince(t0);
  plan->optimization = std::move(best);
  if (changed) {
    plan->summary.end_point_error = plan->optimization.end_point_error;
    plan->summary.max_violation = plan->optimization.max_violation;
  }
}

}  // namespace pathwarp
