#include "pathwarp/planner/plan_scenario.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/elapsed.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/input_limits.h"
#include "pathwarp/planner/optimization_stage.h"
#include "pathwarp/planner/path_constraint.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/path_problem.h"
#include "pathwarp/planner/path_refiner.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/planner/seed_portfolio.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {
namespace {

std::string CheckPositive(const std::string& key, double v) {
  if (!std::isfinite(v) || !(v > 0))
    return key + ": expected a positive number, got " + FormatNumber(v);
  return "";
}

// ValidateScenario's stages, in its order: each "" or the first problem it finds

// vehicle.*: positive sizes, finite offsets, at most kMaxStates states
std::string ValidateVehicle(const Scenario& s) {
  std::string e;
  const TractorGeometry& t = s.vehicle.tractor;
  if (!(e = CheckPositive("vehicle.tractor.wheelbase", t.wheelbase)).empty()) return e;
  if (!(e = CheckPositive("vehicle.tractor.length", t.length)).empty()) return e;
  if (!(e = CheckPositive("vehicle.tractor.width", t.width)).empty()) return e;
  if (!(e = CheckPositive("vehicle.tractor.wheel_radius", t.wheel_radius)).empty()) return e;
  if (!(e = CheckPositive("vehicle.tractor.track", t.track)).empty()) return e;
  if (!std::isfinite(t.rear_overhang)) return "vehicle.tractor.rear_overhang: expected a number";
  for (int k = 0; k < s.vehicle.num_trailers(); ++k) {
    const TrailerGeometry& tr = s.vehicle.trailers[k];
    const std::string key = "vehicle.trailers[" + std::to_string(k) + "].";
    if (!std::isfinite(tr.hitch_offset)) return key + "hitch_offset: expected a finite number";
    if (!(e = CheckPositive(key + "length", tr.length)).empty()) return e;
    if (!(e = CheckPositive(key + "width", tr.width)).empty()) return e;
    if (!(e = CheckPositive(key + "body_length", tr.body_length)).empty()) return e;
    if (!(e = CheckPositive(key + "wheel_radius", tr.wheel_radius)).empty()) return e;
    if (!(e = CheckPositive(key + "track", tr.track)).empty()) return e;
  }
  if (s.vehicle.num_states() > kMaxStates) {
    return "vehicle.trailers: too many trailers (" + std::to_string(s.vehicle.num_states()) +
           " states, at most " + std::to_string(kMaxStates) + ")";
  }
  return "";
}

// start, goal: a finite state of the vehicle's size each
std::string ValidateStartAndGoal(const Scenario& s) {
  const int n = s.vehicle.num_states();
  for (const auto& [key, v] : {std::pair{"start", &s.start}, std::pair{"goal", &s.goal}}) {
    if (v->size() != n) {
      return std::string(key) + ": expected a state of " + std::to_string(n) + " components, got " +
             std::to_string(v->size());
    }
    if (!v->allFinite()) return std::string(key) + ": expected finite numbers";
  }
  return "";
}

// limits.*: positive angles, the steering ones below 90 degrees
std::string ValidateLimits(const Scenario& s) {
  const Limits& l = s.limits;
  for (const auto& [key, v] :
       {std::pair{"limits.steering", l.steering}, std::pair{"limits.jackknife", l.jackknife},
        std::pair{"limits.trailer_steering", l.trailer_steering}}) {
    if (v && (!std::isfinite(*v) || !(*v > 0)))
      return std::string(key) + ": expected a positive angle";
  }
  if (l.steering && *l.steering >= M_PI / 2)
    return "limits.steering: expected less than 90 degrees";
  if (l.trailer_steering && *l.trailer_steering >= M_PI / 2) {
    return "limits.trailer_steering: expected less than 90 degrees";
  }
  return "";
}

// collision_points, obstacles: a count, simple polygons
std::string ValidateObstacles(const Scenario& s) {
  if (s.collision_points < 0) return "collision_points: expected a non-negative integer";
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    if (std::string p = ValidatePolygon(s.obstacles[i]); !p.empty()) {
      return "obstacles[" + std::to_string(i) + "]: expected a simple polygon: " + p;
    }
  }
  return "";
}

// planner.*: the basis, the path points, the tolerance and the budgets
std::string ValidatePlannerSettings(const Scenario& s) {
  std::string e;
  const PlannerSettings& p = s.planner;
  if (p.harmonics < 0) return "planner.harmonics: expected a non-negative integer";
  if (p.path_points < 2) return "planner.path_points: expected at least 2";
  if (!(e = CheckPositive("planner.tolerance", p.tolerance)).empty()) return e;
  if (p.max_iterations < 0) return "planner.max_iterations: expected a non-negative integer";
  return CheckPositive("planner.time_limit", p.time_limit);
}

// planner.objective.*: weights in range, a length beside the steering
// rates, the stage's budget and starts
std::string ValidateObjective(const Scenario& s) {
  const ObjectiveSettings& o = s.planner.objective;
  for (const auto& [key, v] :
       {std::pair{"length", o.length}, std::pair{"trailer_length", o.trailer_length},
        std::pair{"cusps", o.cusps}, std::pair{"cusp_sharpness", o.cusp_sharpness},
        std::pair{"steering_effort", o.steering_effort},
        std::pair{"peak_steering_rate", o.peak_steering_rate}}) {
    if (!(v >= 0 && v <= kMaxObjectiveWeight)) {
      return std::string("planner.objective.") + key + ": expected a number from 0 to " +
             FormatNumber(kMaxObjectiveWeight) + ", got " + FormatNumber(v);
    }
  }
  if ((o.steering_effort > 0 || o.peak_steering_rate > 0) &&
      !(o.length > 0 || o.trailer_length > 0)) {
    return "planner.objective: expected a length or trailer_length weight beside "
           "steering_effort and peak_steering_rate (the steering rates are per unit of "
           "normalized time: on their own, ever longer paths lower them)";
  }
  if (std::string e = CheckPositive("planner.objective.time_budget", o.time_budget); !e.empty())
    return e;
  if (o.restarts < 0 || o.restarts > kMaxObjectiveRestarts) {
    return "planner.objective.restarts: expected an integer from 0 to " +
           std::to_string(kMaxObjectiveRestarts) + ", got " + std::to_string(o.restarts);
  }
  return "";
}

// planner.initial_guess: segments in increasing time up to 1, finite
// inputs, no more trailer rates than steerable trailers
std::string ValidateInitialGuess(const Scenario& s) {
  const auto& segs = s.planner.initial_guess.segments;
  double prev = 0;
  for (size_t i = 0; i < segs.size(); ++i) {
    const std::string key = "planner.initial_guess[" + std::to_string(i) + "]";
    if (!(segs[i].until > prev) || segs[i].until > 1) {
      return key + ".until: expected increasing times in (0, 1], got " +
             FormatNumber(segs[i].until);
    }
    if (!std::isfinite(segs[i].speed) || !std::isfinite(segs[i].steering_rate)) {
      return key + ": expected finite speed and steering_rate";
    }
    if (static_cast<int>(segs[i].trailer_steering_rates.size()) > s.vehicle.num_steerable()) {
      return key + ".trailer_steering_rates: more entries than steerable trailers";
    }
    prev = segs[i].until;
  }
  if (!segs.empty() && segs.back().until != 1.0) {
    return "planner.initial_guess: the last segment must end at until: 1";
  }
  return "";
}

// "" when the start and the goal are feasible; else why no path can exist
std::string StartGoalProblem(const Scenario& s, const TractorTrailerModel& model) {
  for (const auto& [key, x] : {std::pair{"start", &s.start}, std::pair{"goal", &s.goal}}) {
    const DenseCheckResult r = CheckState(s, model, *x);
    if (r.max_violation > 0) {
      return std::string(key) + ": infeasible: " + r.worst + " by " +
             FormatNumber(r.max_violation) + (r.max_penetration > 0 ? " (overlap)" : " rad") +
             "; no path can " + (std::string(key) == "start" ? "leave it" : "end there") +
             ", nothing was searched";
    }
  }
  return "";
}

}  // namespace

std::vector<std::string> StateNames(const VehicleGeometry& vehicle) {
  return TractorTrailerModel(vehicle).StateNames();
}

std::vector<std::string> InputNames(const VehicleGeometry& vehicle) {
  return TractorTrailerModel(vehicle).InputNames();
}

std::string ValidateScenario(const Scenario& s) {
  // size limits first: the checks below grow with the sizes (issue 13)
  if (std::string limit = CheckScenarioLimits(s); !limit.empty()) return limit;
  for (const auto check : {ValidateVehicle, ValidateStartAndGoal, ValidateLimits, ValidateObstacles,
                           ValidatePlannerSettings, ValidateObjective, ValidateInitialGuess}) {
    if (std::string e = check(s); !e.empty()) return e;
  }
  return "";
}

Plan PlanScenario(const Scenario& s, const Eigen::MatrixXd* initial_coefficients) {
  if (std::string e = ValidateScenario(s); !e.empty()) throw std::invalid_argument(e);
  const auto t0 = SteadyClock::now();
  const PathRefiner refiner(s);
  const TractorTrailerModel& model = refiner.model();
  const PathIntegrator& integrator = refiner.integrator();
  const int m = model.num_inputs();
  const int M = integrator.basis().size();

  Plan plan;
  plan.scenario = s.name;
  plan.units = s.units;
  plan.state_names = model.StateNames();
  plan.input_names = model.InputNames();
  plan.harmonics = s.planner.harmonics;

  // the given coefficients (chaining from an earlier plan)
  Eigen::VectorXd given;
  if (initial_coefficients) {
    if (initial_coefficients->rows() != m || initial_coefficients->cols() != M) {
      throw std::invalid_argument("initial coefficients: expected " + std::to_string(m) + " x " +
                                  std::to_string(M) + ", got " +
                                  std::to_string(initial_coefficients->rows()) + " x " +
                                  std::to_string(initial_coefficients->cols()));
    }
    given = StackedCoefficients(*initial_coefficients);
  }

  // seed, refine, verify
  Eigen::VectorXd lambda;
  if (std::string why = StartGoalProblem(s, model); !why.empty()) {
    // nothing can be searched: report it as a planning outcome
    plan.summary.status = SolverStatus::kInfeasible;
    plan.summary.message = why;
    lambda = given.size() ? given : Eigen::VectorXd::Zero(integrator.num_parameters());
  } else {
    PortfolioOptions po;
    po.time_limit_s = s.planner.time_limit;
    // the search seeds are refined with the narrow collision scale
    RefineOptions near;
    near.collision_scale_per_width = kSearchSeedCollisionScale;
    const PathRefiner search_refiner(s, near);
    PortfolioResult r = RunPortfolio(refiner, SeedRanks(s, initial_coefficients != nullptr),
                                     initial_coefficients ? &given : nullptr, po, &search_refiner);
    plan.summary = std::move(r.refine.solver);
    plan.seed = r.seed;
    plan.search = std::move(r.search);
    plan.attempts = std::move(r.attempts);
    lambda = std::move(r.lambda);
  }
  // optimize once feasible (optimization_stage.h; off unless planner.objective has a weight)
  RunOptimizationStage(refiner, s.planner.time_limit - SecondsSince(t0), &lambda, &plan);
  plan.summary.solve_time_ms = 1e3 * SecondsSince(t0);

  // sample the result at the path points
  PathData data = integrator.CreateData(/*sensitivity=*/false);
  integrator.Integrate(s.start, lambda, &data);
  plan.coefficients.resize(m, M);
  for (int i = 0; i < m; ++i) plan.coefficients.row(i) = lambda.segment(i * M, M).transpose();
  plan.t.resize(integrator.path_points());
  for (int j = 0; j < integrator.path_points(); ++j) plan.t[j] = integrator.path_time(j);
  plan.states = data.states.transpose();
  plan.inputs = data.inputs.transpose();
  if (plan.summary.status == SolverStatus::kInfeasible) {
    plan.summary.end_point_error = 0;
    for (int i = 0; i < model.num_states(); ++i) {
      plan.summary.end_point_error = std::max(
          plan.summary.end_point_error,
          std::abs(WrappedDifference(model, i, plan.states(plan.states.rows() - 1, i), s.goal[i])));
    }
  }
  return plan;
}

}  // namespace pathwarp
