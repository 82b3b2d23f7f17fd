// The seed stage of the planning pipeline (seed -> refine -> verify): the
// initial paths that the path-space Newton iteration may start from, in rank
// order, and the portfolio that refines them until one converges.
//
// Ranks: a guess the scenario gives (coefficients of an earlier plan, or
// piecewise-constant segments) first; then the global search (Hybrid A*,
// hybrid_astar.h, fitted by seed_fit.h), greedy and coarse, then the same
// search finer, forward-then-back, back-then-forward, zero inputs, and last
// the greedy search again with its angle limits backed off further
// (kCautiousLimitBackoff: for the paths whose fit Newton cannot pull back
// inside a limit from the usual back-off). Rank 0
// runs alone; when it does not converge the others run on a small thread
// pool. The answer is deterministic: the lowest-ranked seed that converges
// wins, whatever the thread timing (seeds ranked above a known success are
// skipped, never preferred); only the wall-clock limit can cut a seed short.
#ifndef PATHWARP_PLANNER_SEED_PORTFOLIO_H_
#define PATHWARP_PLANNER_SEED_PORTFOLIO_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pathwarp/planner/hybrid_astar.h"
#include "pathwarp/planner/path_refiner.h"
#include "pathwarp/planner/plan.h"

namespace pathwarp {

enum class SeedKind {
  kGiven,
  kSegments,
  kSearch,
  kSearchGreedy,
  kForwardBack,
  kBackForward,
  kZero,
  kSearchCautious
};

// "given", "segments", "search", "search-greedy", "forward-back",
// "back-forward", "zero", "search-cautious"
const char* SeedKindName(SeedKind kind);

struct PortfolioOptions {
  int threads = 2;           // workers for the seeds after rank 0 (>= 1)
  double time_limit_s = 10;  // the whole portfolio, seeds and refinement (> 0)

  // true when every field is in range; otherwise false, with "key: expected
  // X, got Y" in *error when not null (pathwarp/planner/is_valid.h).
  bool IsValid(std::string* error = nullptr) const;
};

struct PortfolioResult {
  Eigen::VectorXd lambda;             // the winner's coefficients (or rank 0's when none converged)
  RefineSummary refine;               // its refinement
  std::string seed;                   // its SeedKindName
  SearchReport search;                // of the first search seed that ran
  std::vector<SeedAttempt> attempts;  // in rank order, the seeds that ran
};

// The seeds for a scenario: `given` (m M, PathIntegrator layout) when not
// null, else the scenario's segments when it has any; then the automatic
// ones.
std::vector<SeedKind> SeedRanks(const Scenario& scenario, bool given);

// Runs the portfolio of `ranks` on `refiner`. `given` is the kGiven seed.
// `search_refiner`, when not null, refines the search seeds (kSearch,
// kSearchGreedy) instead: the same scenario with the narrow collision scale
// that suits their near-feasible paths (RefineOptions); it must integrate
// with the same basis and path points as `refiner`.
PortfolioResult RunPortfolio(const PathRefiner& refiner, const std::vector<SeedKind>& ranks,
                             const Eigen::VectorXd* given, const PortfolioOptions& options,
                             const PathRefiner* search_refiner = nullptr);

// A search seed before its refinement: Hybrid A* with `options` from the
// scenario's start to its goal, fitted to the refiner's basis (seed_fit.h,
// holding the refiner's linear equalities). `lambda` is empty when the search
// found nothing (search.message says why); zero coefficients when the start
// is already within the goal region. The portfolio's search seeds and the
// optimization stage's other starts (optimization_stage.h) come from here.
struct SearchSeed {
  SearchReport search;
  Eigen::VectorXd lambda;
};
SearchSeed MakeSearchSeed(const PathRefiner& refiner, const HybridAStarOptions& options);

// The collision scale of the search seeds' refiner (RefineOptions).
constexpr double kSearchSeedCollisionScale = 0.1;

// The angle limits' back-off (rad) of the kSearchCautious seed's search
// (HybridAStarOptions::limit_backoff; the other searches keep its default).
constexpr double kCautiousLimitBackoff = 0.2;

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_SEED_PORTFOLIO_H_
