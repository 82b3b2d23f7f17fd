#include "pathwarp/planner/dense_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/polygon.h"

namespace pathwarp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// the motion of a body point over an interval is its chord between the two
// samples times this factor: a point whose direction of travel turns by at
// most phi over the interval travels at most chord / cos(phi / 2), and
// intervals where a body turns by more than kMaxTurn are sampled finer
constexpr double kArcPerChord = 1.05;  // 1 / cos(0.31)
constexpr double kMaxTurn = 0.3;       // rad of body heading per interval
// obstacles farther than this (in tractor widths) from a body's bounding
// box enter the certificate by the distance between the boxes (a lower
// bound on the exact distance)
constexpr double kExactDistanceWidths = 1.0;

std::string PairName(int body, size_t obstacle) {
  return (body == 0 ? std::string("tractor") : "trailer" + std::to_string(body)) + " x obstacles[" +
         std::to_string(obstacle) + "]";
}

double BoxDistance(const Eigen::AlignedBox2d& a, const Eigen::AlignedBox2d& b) {
  const Eigen::Vector2d gap =
      (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(Eigen::Vector2d::Zero());
  return gap.norm();
}

// One body at one sample: its corners (counter-clockwise, the order of
// BodyOutline), its heading, and a lower bound on its distance to the
// obstacles (negative: overlap) with the obstacle that bounds it.
struct BodySample {
  Polygon corners;
  double heading = 0;
  double clearance = kInf;
  size_t obstacle = 0;
};

struct Checker {
  Checker(const Scenario& s, const TractorTrailerModel& m, double clearance = 0,
          bool check_limits = true)
      : scenario(s),
        model(m),
        clearance(clearance),
        floor(kClearanceBetweenSamplesShare * clearance),
        check_limits(check_limits) {
    rects = BodyRectangles(s.vehicle);
    grown = rects;
    for (BodyRectangle& r : grown) {
      r.rear -= clearance;
      r.front += clearance;
      r.half_width += clearance;
    }
    // obstacles are constraints only when the scenario checks collisions
    if (s.collision_points > 0) {
      for (const Polygon& p : s.obstacles) {
        parts.push_back(ConvexDecomposition(p));
        boxes.push_back(BoundingBox(p));
      }
    }
    exact_distance = kExactDistanceWidths * s.vehicle.tractor.width;
  }

  bool checks_obstacles() const { return !parts.empty(); }

  // body b at state x for the certificate
  void Sample(const Eigen::VectorXd& x, int b, BodySample* out) const {
    out->corners = BodyOutline(model, rects[b], x, b);
    out->heading = x[model.heading_index(b)];
    out->clearance = kInf;
    const Eigen::AlignedBox2d box = BoundingBox(out->corners);
    for (size_t o = 0; o < parts.size(); ++o) {
      double c = BoxDistance(box, boxes[o]);
      if (c <= exact_distance) {
        c = kInf;
        for (const Polygon& part : parts[o]) c = std::min(c, ConvexSeparation(out->corners, part));
      }
      if (c < out->clearance) {
        out->clearance = c;
        out->obstacle = o;
      }
    }
  }

  void Check(const Eigen::VectorXd& x, double t, DenseCheckResult* r) const {
    auto note_limit = [&](double excess, const std::string& what) {
      if (excess > r->max_limit_excursion) r->max_limit_excursion = excess;
      if (excess > r->max_violation) {
        r->max_violation = excess;
        r->worst_time = t;
        r->worst = what;
      }
    };
    const Limits& l = scenario.limits;
    if (check_limits && l.steering)
      note_limit(std::abs(x[TractorTrailerModel::kSteering]) - *l.steering, "steering");
    for (int k = 1; check_limits && k <= model.num_trailers(); ++k) {
      if (l.jackknife) {
        const double d =
            std::remainder(x[model.heading_index(k - 1)] - x[model.heading_index(k)], 2 * M_PI);
        note_limit(std::abs(d) - *l.jackknife, "jackknife" + std::to_string(k));
      }
      if (l.trailer_steering && model.trailer_steering_index(k) >= 0) {
        note_limit(std::abs(x[model.trailer_steering_index(k)]) - *l.trailer_steering,
                   "trailer" + std::to_string(k) + "_steering");
      }
    }
    for (int b = 0; b < model.num_bodies(); ++b) {
      const Polygon body = BodyOutline(model, rects[b], x, b);
      const Polygon grown_body = clearance > 0 ? BodyOutline(model, grown[b], x, b) : Polygon{};
      for (size_t o = 0; o < parts.size(); ++o) {
        for (const Polygon& part : parts[o]) {
          if (clearance > 0) {
            const double short_by = PenetrationDepth(grown_body, part);
            if (short_by > r->max_clearance_shortfall) {
              r->max_clearance_shortfall = short_by;
              r->shortfall_time = t;
              r->shortfall_body = PairName(b, o);
            }
          }
          const double depth = PenetrationDepth(body, part);
          if (depth > r->max_penetration) r->max_penetration = depth;
          if (depth > r->max_violation) {
            r->max_violation = depth;
            r->worst_time = t;
            r->worst = PairName(b, o);
          }
        }
      }
    }
    ++r->samples;
  }

  const Scenario& scenario;
  const TractorTrailerModel& model;
  double clearance = 0;
  double floor = 0;  // the bound an interval must reach to be certified
  bool check_limits = true;
  std::vector<BodyRectangle> rects, grown;
  std::vector<std::vector<Polygon>> parts;
  std::vector<Eigen::AlignedBox2d> boxes;  // of each whole obstacle
  double exact_distance = 0;
};

// The bound of one interval for one body, from the samples at its ends.
struct IntervalBound {
  double bound = kInf;
  double motion = 0;  // M: chord of the farthest-moving corner times kArcPerChord
  size_t obstacle = 0;
  bool turns_too_far = false;
};

IntervalBound BoundBetween(const BodySample& a, const BodySample& b) {
  IntervalBound r;
  double chord = 0;
  for (size_t i = 0; i < a.corners.size(); ++i)
    chord = std::max(chord, (b.corners[i] - a.corners[i]).norm());
  r.motion = kArcPerChord * chord;
  r.turns_too_far = std::abs(std::remainder(b.heading - a.heading, 2 * M_PI)) > kMaxTurn;
  r.bound = std::min({a.clearance, b.clearance, 0.5 * (a.clearance + b.clearance - r.motion)});
  r.obstacle = a.clearance <= b.clearance ? a.obstacle : b.obstacle;
  return r;
}

// Adds `one` (the checks of one sample) to the running result `r`.
void Accumulate(const DenseCheckResult& one, DenseCheckResult* r) {
  if (one.max_clearance_shortfall > r->max_clearance_shortfall) {
    r->max_clearance_shortfall = one.max_clearance_shortfall;
    r->shortfall_time = one.shortfall_time;
    r->shortfall_body = one.shortfall_body;
  }
  r->samples += one.samples;
  r->max_limit_excursion = std::max(r->max_limit_excursion, one.max_limit_excursion);
  r->max_penetration = std::max(r->max_penetration, one.max_penetration);
  if (one.max_violation > r->max_violation) {
    r->max_violation = one.max_violation;
    r->worst_time = one.worst_time;
    r->worst = one.worst;
  }
}

// The samples of one pass: states on a grid of `factor` samples per path
// interval, the body samples at the grid points in `wanted` (all when
// empty), and the bound of every interval between two of them.
class Pass {
 public:
  Pass(const Scenario& s, const TractorTrailerModel& model, const Eigen::VectorXd& lambda,
       int factor)
      : integrator_(model, s.planner.harmonics, factor * (s.planner.path_points - 1) + 1, 1),
        data_(integrator_.CreateData(/*sensitivity=*/false)) {
    integrator_.Integrate(s.start, lambda, &data_);
  }
  int points() const { return integrator_.path_points(); }
  double time(int j) const { return integrator_.path_time(j); }
  Eigen::VectorXd state(int j) const { return data_.states.col(j); }

 private:
  PathIntegrator integrator_;
  PathData data_;
};

// One first-pass interval (j -> j + 1) whose certificate is being refined,
// or its final bound.
struct OpenInterval {
  int j = 0;
  double bound = kInf;
  double time = 0;
  int body = 0;
  size_t obstacle = 0;
  bool open = true;  // not yet certified
  // the uncertified sub-intervals of the last grid it was bounded on (the
  // indices of their first samples there)
  std::vector<int> uncertified;
  int level = 0;  // of that grid: factor 2^level samples per path interval
};

// Lowers iv's bound by the interval (time t0 -> t1) between the body
// samples prev and cur; opens it when that does not certify `floor`.
void BoundInterval(const std::vector<BodySample>& prev, const std::vector<BodySample>& cur,
                   double t0, double t1, double floor, OpenInterval* iv, double* max_motion,
                   bool* out_uncertified = nullptr) {
  for (size_t b = 0; b < prev.size(); ++b) {
    const IntervalBound ib = BoundBetween(prev[b], cur[b]);
    if (max_motion) *max_motion = std::max(*max_motion, ib.motion);
    const bool uncertified = ib.bound < floor || ib.turns_too_far;
    if (uncertified) iv->open = true;
    if (uncertified && out_uncertified) *out_uncertified = true;
    if (ib.bound < iv->bound) {
      iv->bound = ib.bound;
      iv->time = 0.5 * (t0 + t1);
      iv->body = static_cast<int>(b);
      iv->obstacle = ib.obstacle;
    }
  }
}

// Bounds the first-pass interval iv again on the grid of `pass`, `sub`
// times finer; its samples are checked for overlaps (into *r). An overlap
// keeps it open while its samples are farther apart than the required
// clearance (checker.clearance): the exchange method needs a grid whose
// samples, kept that clear, certify the interval (samples far apart can
// each be clear while the body overlaps between them).
void RefineInterval(const Checker& checker, const Checker& collisions, const Pass& pass, int sub,
                    OpenInterval* iv, DenseCheckResult* r) {
  const int bodies = checker.model.num_bodies();
  std::vector<BodySample> prev(bodies), cur(bodies);
  iv->bound = kInf;
  iv->open = false;
  iv->uncertified.clear();
  bool overlap = false;
  double motion = 0;
  for (int i = iv->j * sub; i <= (iv->j + 1) * sub; ++i) {
    const Eigen::VectorXd x = pass.state(i);
    DenseCheckResult one;
    collisions.Check(x, pass.time(i), &one);
    Accumulate(one, r);
    overlap = overlap || one.max_penetration > 0;
    for (int b = 0; b < bodies; ++b) checker.Sample(x, b, &cur[b]);
    if (i > iv->j * sub) {
      bool uncertified = false;
      BoundInterval(prev, cur, pass.time(i - 1), pass.time(i), checker.floor, iv, &motion,
                    &uncertified);
      if (uncertified) iv->uncertified.push_back(i - 1);
    }
    std::swap(prev, cur);
  }
  if (overlap) iv->open = motion > checker.clearance;
}

// The first pass on the grid of `first` (`factor` samples per path
// interval): every check at every sample into *r, the samples to add into
// *found, and, when the checker checks obstacles, each interval's bound (an
// interval is open when that does not certify it).
std::vector<OpenInterval> FirstPass(const Checker& checker, const Pass& first, int factor,
                                    double limit_threshold, DenseCheckResult* r,
                                    std::vector<std::pair<int, int>>* found) {
  const int points = first.points();
  const bool certify = checker.checks_obstacles();
  const int bodies = checker.model.num_bodies();
  std::vector<BodySample> prev(bodies), cur(bodies);
  std::vector<OpenInterval> intervals(certify ? points - 1 : 0);
  for (int j = 0; j < points; ++j) {
    const Eigen::VectorXd x = first.state(j);
    DenseCheckResult one;
    checker.Check(x, first.time(j), &one);
    if (one.max_penetration > 0 || one.max_clearance_shortfall > 0 ||
        one.max_limit_excursion > limit_threshold)
      found->emplace_back(j, factor);
    Accumulate(one, r);
    if (!certify) continue;
    for (int b = 0; b < bodies; ++b) checker.Sample(x, b, &cur[b]);
    if (j > 0) {
      OpenInterval& iv = intervals[j - 1];
      iv.j = j - 1;
      iv.open = false;
      BoundInterval(prev, cur, first.time(j - 1), first.time(j), checker.floor, &iv,
                    &r->max_step_motion);
      // an overlap measured at an end: nothing to refine
      for (int b = 0; b < bodies; ++b)
        if (prev[b].clearance < 0 || cur[b].clearance < 0) iv.open = false;
    }
    std::swap(prev, cur);
  }
  return intervals;
}

// The open intervals bounded again on grids 2, 4, ... times finer, while
// any is open and within the refinements' budget (collisions only there:
// the limits and the clearance requirement are judged on the first grid).
void RefineOpenIntervals(const Scenario& scenario, const TractorTrailerModel& model,
                         const Eigen::VectorXd& lambda, const Checker& checker, int factor,
                         std::vector<OpenInterval>* intervals, DenseCheckResult* r) {
  const Checker collisions(scenario, model, 0, /*check_limits=*/false);
  for (int level = 1; level <= kMaxDenseRefinements; ++level) {
    const int fine_factor = factor << level;
    if (fine_factor * (scenario.planner.path_points - 1) + 1 > kMaxDenseSamples) break;
    const bool any_open = std::any_of(intervals->begin(), intervals->end(),
                                      [](const OpenInterval& iv) { return iv.open; });
    if (!any_open) break;
    const Pass fine(scenario, model, lambda, fine_factor);
    r->finest_factor = fine_factor;
    const int sub = 1 << level;
    for (OpenInterval& iv : *intervals) {
      if (!iv.open) continue;
      RefineInterval(checker, collisions, fine, sub, &iv, r);
      iv.level = level;
    }
  }
}

// The samples the intervals still need into *found, and the smallest
// clearance bound into *r.
void CollectIntervals(const std::vector<OpenInterval>& intervals, int factor, DenseCheckResult* r,
                      std::vector<std::pair<int, int>>* found) {
  for (const OpenInterval& iv : intervals) {
    if (iv.open && iv.uncertified.empty()) {
      // not refined (no finer grid within the budget): both ends
      found->emplace_back(iv.j, factor);
      found->emplace_back(iv.j + 1, factor);
    }
    // not certified on the finest grid: both ends of each such sub-interval
    const int grid = factor * (1 << iv.level);
    for (int i : iv.uncertified) {
      found->emplace_back(i, grid);
      found->emplace_back(i + 1, grid);
    }
    if (iv.bound < r->min_clearance_bound) {
      r->min_clearance_bound = iv.bound;
      r->bound_time = iv.time;
      r->bound_body = PairName(iv.body, iv.obstacle);
    }
  }
}

// the found samples as indices on the finest grid (finest_factor samples
// per path interval), sorted and unique, into *violating
void ReportViolating(const std::vector<std::pair<int, int>>& found, int finest_factor,
                     std::vector<int>* violating) {
  for (const auto& [k, grid] : found) violating->push_back(k * (finest_factor / grid));
  std::sort(violating->begin(), violating->end());
  violating->erase(std::unique(violating->begin(), violating->end()), violating->end());
}

}  // namespace

DenseCheckResult DenseCheck(const Scenario& scenario, const TractorTrailerModel& model,
                            const Eigen::VectorXd& lambda, int factor, std::vector<int>* violating,
                            double limit_threshold, double clearance) {
  const Checker checker(scenario, model, clearance);
  DenseCheckResult r;
  r.finest_factor = factor;
  if (violating) violating->clear();
  // what the exchange method should sample: (index, samples per path
  // interval of its grid); on the finest grid at the end
  std::vector<std::pair<int, int>> found;

  // first pass: every check at every sample, and each interval's bound
  std::vector<OpenInterval> intervals = FirstPass(checker, Pass(scenario, model, lambda, factor),
                                                  factor, limit_threshold, &r, &found);
  if (checker.checks_obstacles()) {
    // the uncertified intervals again on finer grids, then what they found
    RefineOpenIntervals(scenario, model, lambda, checker, factor, &intervals, &r);
    CollectIntervals(intervals, factor, &r, &found);
  }
  if (violating) ReportViolating(found, r.finest_factor, violating);
  return r;
}

DenseCheckResult CheckState(const Scenario& scenario, const TractorTrailerModel& model,
                            const Eigen::VectorXd& x) {
  DenseCheckResult r;
  Checker(scenario, model).Check(x, 0, &r);
  return r;
}

}  // namespace pathwarp
