#include "pathwarp/planner/dense_check.h"

#include <algorithm>
#include <cmath>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/polygon.h"

namespace pathwarp {
namespace {

struct Checker {
  Checker(const Scenario& s, const TractorTrailerModel& m, double clearance = 0)
      : scenario(s), model(m), clearance(clearance) {
    rects = BodyRectangles(s.vehicle);
    grown = rects;
    for (BodyRectangle& r : grown) {
      r.rear -= clearance;
      r.front += clearance;
      r.half_width += clearance;
    }
    // obstacles are constraints only when the scenario checks collisions
    if (s.collision_points > 0) {
      for (const Polygon& p : s.obstacles) parts.push_back(ConvexDecomposition(p));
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
    if (l.steering)
      note_limit(std::abs(x[TractorTrailerModel::kSteering]) - *l.steering, "steering");
    for (int k = 1; k <= model.num_trailers(); ++k) {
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
              r->shortfall_body =
                  (b == 0 ? std::string("tractor") : "trailer" + std::to_string(b)) +
                  " x obstacles[" + std::to_string(o) + "]";
            }
          }
          const double depth = PenetrationDepth(body, part);
          if (depth > r->max_penetration) r->max_penetration = depth;
          if (depth > r->max_violation) {
            r->max_violation = depth;
            r->worst_time = t;
            r->worst = (b == 0 ? std::string("tractor") : "trailer" + std::to_string(b)) +
                       " x obstacles[" + std::to_string(o) + "]";
          }
        }
      }
    }
    ++r->samples;
  }

  const Scenario& scenario;
  const TractorTrailerModel& model;
  double clearance = 0;
  std::vector<BodyRectangle> rects, grown;
  std::vector<std::vector<Polygon>> parts;
};

}  // namespace

DenseCheckResult DenseCheck(const Scenario& scenario, const TractorTrailerModel& model,
                            const Eigen::VectorXd& lambda, int factor, std::vector<int>* violating,
                            double limit_threshold, double clearance) {
  const int points = factor * (scenario.planner.path_points - 1) + 1;
  // one RK4 step between dense points: steps 5 times shorter than the planner's
  const PathIntegrator integrator(model, scenario.planner.harmonics, points, 1);
  PathData data = integrator.CreateData(/*sensitivity=*/false);
  integrator.Integrate(scenario.start, lambda, &data);
  const Checker checker(scenario, model, clearance);
  DenseCheckResult r;
  if (violating) violating->clear();
  for (int j = 0; j < points; ++j) {
    if (!violating) {
      checker.Check(data.states.col(j), integrator.path_time(j), &r);
      continue;
    }
    DenseCheckResult one;
    checker.Check(data.states.col(j), integrator.path_time(j), &one);
    if (one.max_penetration > 0 || one.max_clearance_shortfall > 0 ||
        one.max_limit_excursion > limit_threshold)
      violating->push_back(j);
    if (one.max_clearance_shortfall > r.max_clearance_shortfall) {
      r.max_clearance_shortfall = one.max_clearance_shortfall;
      r.shortfall_time = one.shortfall_time;
      r.shortfall_body = one.shortfall_body;
    }
    r.samples += one.samples;
    r.max_limit_excursion = std::max(r.max_limit_excursion, one.max_limit_excursion);
    r.max_penetration = std::max(r.max_penetration, one.max_penetration);
    if (one.max_violation > r.max_violation) {
      r.max_violation = one.max_violation;
      r.worst_time = one.worst_time;
      r.worst = one.worst;
    }
  }
  return r;
}

DenseCheckResult CheckState(const Scenario& scenario, const TractorTrailerModel& model,
                            const Eigen::VectorXd& x) {
  DenseCheckResult r;
  Checker(scenario, model).Check(x, 0, &r);
  return r;
}

}  // namespace pathwarp
