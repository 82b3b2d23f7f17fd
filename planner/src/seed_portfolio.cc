#include "pathwarp/planner/seed_portfolio.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "pathwarp/planner/elapsed.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/hybrid_astar.h"
#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/seed_fit.h"

namespace pathwarp {
namespace {

// the piecewise-constant guess of the scenario's segments
Eigen::VectorXd SegmentSeed(const Scenario& s, const PathIntegrator& integrator) {
  const int m = integrator.num_inputs(), M = integrator.basis().size();
  std::vector<double> breaks;
  std::vector<std::vector<double>> values(m);
  for (const GuessSegment& g : s.planner.initial_guess.segments) {
    breaks.push_back(g.until);
    values[0].push_back(g.speed);
    values[1].push_back(g.steering_rate);
    for (int k = 0; k < m - 2; ++k) {
      values[2 + k].push_back(k < static_cast<int>(g.trailer_steering_rates.size())
                                  ? g.trailer_steering_rates[k]
                                  : 0.0);
    }
  }
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m * M);
  if (!breaks.empty()) {
    for (int i = 0; i < m; ++i)
      lambda.segment(i * M, M) = integrator.basis().ProjectPiecewiseConstant(breaks, values[i]);
  }
  return lambda;
}

// forward then back (or back then forward) at a speed that covers the
// distance to the goal and the vehicle's length
Eigen::VectorXd ShuttleSeed(const Scenario& s, const PathIntegrator& integrator, int first) {
  double length = s.vehicle.tractor.length;
  for (const TrailerGeometry& t : s.vehicle.trailers) length += t.body_length;
  const double v = 1.5 * std::max((s.goal.head<2>() - s.start.head<2>()).norm(), length);
  const int m = integrator.num_inputs(), M = integrator.basis().size();
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m * M);
  lambda.head(M) = integrator.basis().ProjectPiecewiseConstant({0.5, 1.0}, {first * v, -first * v});
  return lambda;
}

HybridAStarOptions SearchOptions(SeedKind kind, double time_limit_s) {
  HybridAStarOptions o;
  o.time_limit_s = std::max(time_limit_s, 1e-3);
  if (kind == SeedKind::kSearchGreedy || kind == SeedKind::kSearchCautious) {
    o.cell_per_width = 0.4;
    o.heading_bins = 48;
    o.heuristic_weight = 3.0;
    o.clearance_per_width = 0.04;
    o.goal_position_per_width = 0.6;
    o.goal_angle_tolerance = 0.25;
  }
  if (kind == SeedKind::kSearchCautious) o.limit_backoff = kCautiousLimitBackoff;
  return o;
}

struct Outcome {
  bool ran = false;
  Eigen::VectorXd lambda;
  RefineSummary refine;
  SeedAttempt attempt;
  std::optional<SearchReport> search;
};

Outcome RunSeed(const PathRefiner& refiner, SeedKind kind, const Eigen::VectorXd* given,
                double time_limit_s) {
  const auto t0 = SteadyClock::now();
  const Scenario& s = refiner.scenario();
  const PathIntegrator& integrator = refiner.integrator();
  Outcome o;
  o.ran = true;
  o.attempt.seed = SeedKindName(kind);
  switch (kind) {
    case SeedKind::kGiven:
      o.lambda = *given;
      break;
    case SeedKind::kSegments:
      o.lambda = SegmentSeed(s, integrator);
      break;
    case SeedKind::kSearch:
    case SeedKind::kSearchGreedy:
    case SeedKind::kSearchCautious: {
      SearchSeed seed = MakeSearchSeed(refiner, SearchOptions(kind, 0.6 * time_limit_s));
      o.search = seed.search;
      if (!seed.search.found) {
        o.attempt.status = SolverStatus::kInfeasible;
        o.attempt.message = "search: " + seed.search.message;
        o.attempt.time_ms = 1e3 * SecondsSince(t0);
        return o;
      }
      o.lambda = std::move(seed.lambda);
      break;
    }
    case SeedKind::kForwardBack:
      o.lambda = ShuttleSeed(s, integrator, 1);
      break;
    case SeedKind::kBackForward:
      o.lambda = ShuttleSeed(s, integrator, -1);
      break;
    case SeedKind::kZero:
      o.lambda = Eigen::VectorXd::Zero(integrator.num_parameters());
      break;
  }
  const double left = time_limit_s - SecondsSince(t0);
  if (left <= 0) {
    o.attempt.status = SolverStatus::kMaxIterations;
    o.attempt.message = "time limit reached before refinement";
    o.attempt.time_ms = 1e3 * SecondsSince(t0);
    o.refine.solver.status = SolverStatus::kMaxIterations;
    o.refine.solver.message = o.attempt.message;
    return o;
  }
  o.refine = refiner.Refine(&o.lambda, left);
  o.attempt.status = o.refine.solver.status;
  o.attempt.message = o.refine.solver.message;
  o.attempt.iterations = o.refine.solver.iterations;
  o.attempt.time_ms = 1e3 * SecondsSince(t0);
  return o;
}

// throws std::invalid_argument for RunPortfolio's misuse
void CheckPortfolio(const PathRefiner& refiner, const std::vector<SeedKind>& ranks,
                    const Eigen::VectorXd* given, const PortfolioOptions& options,
                    const PathRefiner* search_refiner) {
  if (search_refiner &&
      search_refiner->integrator().num_parameters() != refiner.integrator().num_parameters())
    throw std::invalid_argument("RunPortfolio: the search refiner has another basis");
  if (std::string e; !options.IsValid(&e)) throw std::invalid_argument("PortfolioOptions: " + e);
  if (ranks.empty()) throw std::invalid_argument("RunPortfolio: no seeds");
  for (SeedKind k : ranks) {
    if (k == SeedKind::kGiven && (!given || given->size() != refiner.integrator().num_parameters()))
      throw std::invalid_argument("RunPortfolio: the given seed is missing or has the wrong size");
  }
}

// The seeds of a portfolio in rank order, each run with its refiner (the
// search's for the searched seeds when there is one).
struct Seeds {
  const PathRefiner& refiner;
  const PathRefiner* search_refiner;
  const std::vector<SeedKind>& ranks;
  const Eigen::VectorXd* given;

  Outcome Run(int r, double time_limit_s) const {
    const SeedKind k = ranks[r];
    const bool search =
        k == SeedKind::kSearch || k == SeedKind::kSearchGreedy || k == SeedKind::kSearchCautious;
    return RunSeed(search && search_refiner ? *search_refiner : refiner, k, given, time_limit_s);
  }
};

// Ranks 1 and up on options.threads threads (this one among them) into
// *outcomes; a worker skips ranks above the best success so far (*best:
// they could not win). An exception in a worker (a bug, or std::bad_alloc)
// is rethrown here after every thread has joined.
template <class TimeLeft>
void RunOnPool(const Seeds& seeds, const PortfolioOptions& options, const TimeLeft& left,
               std::atomic<int>* best, std::vector<Outcome>* outcomes) {
  const int R = static_cast<int>(seeds.ranks.size());
  std::atomic<int> next(1);
  std::mutex error_mutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (int r = next++; r < R; r = next++) {
      if (r > best->load() || left() <= 0) continue;
      Outcome o;
      try {
        o = seeds.Run(r, left());
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = R;  // stop the others too
        return;
      }
      if (o.attempt.status == SolverStatus::kConverged) {
        int b = best->load();
        while (r < b && !best->compare_exchange_weak(b, r)) {
        }
      }
      (*outcomes)[r] = std::move(o);
    }
  };
  const int threads = std::min(options.threads, R - 1);
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// "no seed converged: SEED: STATUS (MESSAGE); ..."
std::string NoneConvergedMessage(const std::vector<SeedAttempt>& attempts) {
  std::ostringstream m;
  m << "no seed converged:";
  for (const SeedAttempt& a : attempts) {
    m << " " << a.seed << ": " << SolverStatusName(a.status);
    if (!a.message.empty()) m << " (" << a.message << ")";
    m << ";";
  }
  std::string text = m.str();
  text.pop_back();
  return text;
}

}  // namespace

SearchSeed MakeSearchSeed(const PathRefiner& refiner, const HybridAStarOptions& options) {
  const Scenario& s = refiner.scenario();
  const PathIntegrator& integrator = refiner.integrator();
  HybridAStar search(s, refiner.model(), options);
  const HybridAStarResult r = search.Search();
  SearchSeed seed;
  SearchReport& rep = seed.search;
  rep.ran = true;
  rep.found = r.found;
  rep.expansions = r.expansions;
  rep.generated = r.generated;
  rep.time_ms = r.time_ms;
  rep.length = r.length;
  rep.cusps = r.cusps;
  rep.message = r.message;
  if (!r.found) return seed;
  SeedFitOptions fit;
  fit.linear_equalities = refiner.problem().linear_equalities();
  seed.lambda = r.segments.empty()
                    ? Eigen::VectorXd::Zero(integrator.num_parameters())
                    : FitSearchSeed(r.segments, refiner.model(), s.start, s.goal, integrator, fit);
  return seed;
}

const char* SeedKindName(SeedKind kind) {
  switch (kind) {
    case SeedKind::kGiven:
      return "given";
    case SeedKind::kSegments:
      return "segments";
    case SeedKind::kSearch:
      return "search";
    case SeedKind::kSearchGreedy:
      return "search-greedy";
    case SeedKind::kForwardBack:
      return "forward-back";
    case SeedKind::kBackForward:
      return "back-forward";
    case SeedKind::kZero:
      return "zero";
    case SeedKind::kSearchCautious:
      return "search-cautious";
  }
  return "unknown";
}

bool PortfolioOptions::IsValid(std::string* error) const {
  if (threads < 1)
    return Invalid(error, "threads: expected at least 1, got " + std::to_string(threads));
  if (!(time_limit_s > 0) || !std::isfinite(time_limit_s))
    return Invalid(error,
                   "time_limit_s: expected a positive number, got " + FormatNumber(time_limit_s));
  return true;
}

std::vector<SeedKind> SeedRanks(const Scenario& s, bool given) {
  std::vector<SeedKind> ranks;
  if (given) {
    ranks.push_back(SeedKind::kGiven);
  } else if (!s.planner.initial_guess.segments.empty()) {
    ranks.push_back(SeedKind::kSegments);
  }
  // the greedy search first: on the randomized benchmark it solves as many
  // problems as the finer search (189 against 190 of 204) at about two
  // thirds of the CPU time
  // (docs/performance.md); the finer search is the fallback. The cautious
  // search comes last, so that it decides only where every other seed fails
  // (on held-out seeds of that benchmark, where the others' paths end
  // against the steering or jackknife limit; docs/performance.md)
  for (SeedKind k : {SeedKind::kSearchGreedy, SeedKind::kSearch, SeedKind::kForwardBack,
                     SeedKind::kBackForward, SeedKind::kZero, SeedKind::kSearchCautious}) {
    ranks.push_back(k);
  }
  return ranks;
}

PortfolioResult RunPortfolio(const PathRefiner& refiner, const std::vector<SeedKind>& ranks,
                             const Eigen::VectorXd* given, const PortfolioOptions& options,
                             const PathRefiner* search_refiner) {
  CheckPortfolio(refiner, ranks, given, options, search_refiner);
  const Seeds seeds{refiner, search_refiner, ranks, given};
  const auto t0 = SteadyClock::now();
  const int R = static_cast<int>(ranks.size());
  std::vector<Outcome> outcomes(R);
  auto left = [&] { return options.time_limit_s - SecondsSince(t0); };

  // rank 0 alone, then the rest on the pool
  outcomes[0] = seeds.Run(0, left());
  std::atomic<int> best(outcomes[0].attempt.status == SolverStatus::kConverged ? 0 : R);
  if (best.load() == R && R > 1) RunOnPool(seeds, options, left, &best, &outcomes);

  // the winner and what each seed up to it did
  PortfolioResult result;
  const int winner = best.load() < R ? best.load() : 0;
  for (int r = 0; r < R; ++r) {
    if (!outcomes[r].ran) continue;
    // only seeds at or below the winner's rank are reported: the others ran
    // on a timing-dependent schedule
    if (best.load() < R && r > winner) continue;
    result.attempts.push_back(outcomes[r].attempt);
    if (outcomes[r].search && !result.search.ran) result.search = *outcomes[r].search;
  }
  Outcome& w = outcomes[winner];
  result.seed = SeedKindName(ranks[winner]);
  result.refine = w.refine;
  result.lambda =
      w.lambda.size() ? w.lambda : Eigen::VectorXd::Zero(refiner.integrator().num_parameters());
  if (best.load() == R) {
    // none converged: say what each seed did, in one line
    result.refine.solver.message = NoneConvergedMessage(result.attempts);
    if (w.attempt.status == SolverStatus::kInfeasible)
      result.refine.solver.status = SolverStatus::kInfeasible;
  }
  return result;
}

}  // namespace pathwarp
