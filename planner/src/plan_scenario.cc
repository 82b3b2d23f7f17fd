#include "pathwarp/planner/plan_scenario.h"

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/collision_constraint.h"
#include "pathwarp/planner/contour_map.h"
#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/input_limits.h"
#include "pathwarp/planner/path_constraint.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/path_problem.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string CheckPositive(const std::string& key, double v) {
  if (!std::isfinite(v) || !(v > 0)) return key + ": expected a positive number, got " + Num(v);
  return "";
}

// RK4 steps between consecutive path points (accuracy: tests/planner/
// path_integrator_test.cc compares against 256 substeps: 4e-4 at 2 substeps
// on the docking plan, 25 times below the default tolerance).
constexpr int kSubsteps = 2;

// penalty weights gamma and back-offs (docs/method.md). The limits act from
// kLimitMargin inside the limit, so that the flat bottom of g (g'(0) = 0)
// lies inside the feasible set and points just short of a limit already
// pull the path back; feasibility is judged on the limit itself, so the
// iteration ends long before the penalty of the back-off reaches zero.
constexpr double kLimitWeight = 1.0;
constexpr double kLimitMargin = 0.05;  // rad
// collision rows weigh less than the end-point rows in the line search (the
// min-norm step does not depend on row weights while G has full row rank)
constexpr double kCollisionWeight = 0.3;
// collision depths enter the penalty in units of the tractor width: deep
// penetrations (a trailer half through a wall) stay out of the flat,
// saturated part of g, where its slope vanishes
constexpr double kCollisionScalePerWidth = 1.0;
// trust region of the Newton step in the scaled coefficients (speed per
// wheelbase, angle rates in rad): SolverOptions::max_step
constexpr double kMaxStep = 5.0;
// the path points must be within this share of the tolerance, leaving the
// rest for excursions between them (checked densely afterwards)
constexpr double kPathPointViolationShare = 0.5;
// contour map grid spacing and clearance margin, per tractor width (1 in and
// 0.5 in for the paper's 22 in wide vehicle)
constexpr double kMapResolutionPerWidth = 1.0 / 22.0;
constexpr double kClearancePerWidth = 0.5 / 22.0;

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
  const int n = s.vehicle.num_states();
  for (const auto& [key, v] : {std::pair{"start", &s.start}, std::pair{"goal", &s.goal}}) {
    if (v->size() != n) {
      return std::string(key) + ": expected a state of " + std::to_string(n) + " components, got " +
             std::to_string(v->size());
    }
    if (!v->allFinite()) return std::string(key) + ": expected finite numbers";
  }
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
  if (s.collision_points < 0) return "collision_points: expected a non-negative integer";
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    if (std::string p = ValidatePolygon(s.obstacles[i]); !p.empty()) {
      return "obstacles[" + std::to_string(i) + "]: expected a simple polygon: " + p;
    }
  }
  const PlannerSettings& p = s.planner;
  if (p.harmonics < 0) return "planner.harmonics: expected a non-negative integer";
  if (p.path_points < 2) return "planner.path_points: expected at least 2";
  if (!(e = CheckPositive("planner.tolerance", p.tolerance)).empty()) return e;
  if (p.max_iterations < 0) return "planner.max_iterations: expected a non-negative integer";
  const auto& segs = p.initial_guess.segments;
  double prev = 0;
  for (size_t i = 0; i < segs.size(); ++i) {
    const std::string key = "planner.initial_guess[" + std::to_string(i) + "]";
    if (!(segs[i].until > prev) || segs[i].until > 1) {
      return key + ".until: expected increasing times in (0, 1], got " + Num(segs[i].until);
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

Plan PlanScenario(const Scenario& s, const Eigen::MatrixXd* initial_coefficients) {
  if (std::string e = ValidateScenario(s); !e.empty()) throw std::invalid_argument(e);

  const TractorTrailerModel model(s.vehicle);
  const int m = model.num_inputs();
  const PathIntegrator integrator(model, s.planner.harmonics, s.planner.path_points, kSubsteps);
  const FourierBasis& basis = integrator.basis();
  const int M = basis.size();

  // limits as state bounds, one penalty row per constraint
  std::vector<StateBoundConstraint::Row> rows;
  if (s.limits.steering)
    rows.push_back({"steering", {{TractorTrailerModel::kSteering, 1.0}}, *s.limits.steering});
  if (s.limits.jackknife) {
    for (int k = 1; k <= model.num_trailers(); ++k) {
      rows.push_back({"jackknife" + std::to_string(k),
                      {{model.heading_index(k - 1), 1.0}, {model.heading_index(k), -1.0}},
                      *s.limits.jackknife});
    }
  }
  if (s.limits.trailer_steering) {
    for (int k = 1; k <= model.num_trailers(); ++k) {
      if (model.trailer_steering_index(k) < 0) continue;
      rows.push_back({"trailer" + std::to_string(k) + "_steering",
                      {{model.trailer_steering_index(k), 1.0}},
                      *s.limits.trailer_steering});
    }
  }
  std::unique_ptr<StateBoundConstraint> limits;
  std::vector<const PathConstraint*> constraints;
  if (!rows.empty()) {
    limits = std::make_unique<StateBoundConstraint>(std::move(rows), kLimitWeight, kLimitMargin);
    constraints.push_back(limits.get());
  }

  // start and goal must be feasible themselves
  for (const auto& [key, x] : {std::pair{"start", &s.start}, std::pair{"goal", &s.goal}}) {
    const DenseCheckResult r = CheckState(s, model, *x);
    if (r.max_violation > 0) {
      throw std::invalid_argument(std::string(key) + ": infeasible: " + r.worst + " by " +
                                  Num(r.max_violation) +
                                  (r.max_penetration > 0 ? " (overlap)" : " rad"));
    }
  }

  // obstacles: contour map + body points + obstacle corners
  ContourMap map;
  std::unique_ptr<CollisionConstraint> collision;
  if (!s.obstacles.empty() && s.collision_points > 0) {
    ContourMapOptions mo;
    mo.resolution = s.vehicle.tractor.width * kMapResolutionPerWidth;
    mo.margin = s.vehicle.tractor.width * kClearancePerWidth;
    map = ContourMap(s.obstacles, mo);
    std::vector<Eigen::Vector2d> vertices;
    for (const Polygon& p : s.obstacles) vertices.insert(vertices.end(), p.begin(), p.end());
    const std::vector<BodyRectangle> rects = BodyRectangles(s.vehicle);
    collision = std::make_unique<CollisionConstraint>(
        model, map, OutlinePoints(rects, s.collision_points), rects, std::move(vertices),
        kCollisionWeight, mo.margin, kCollisionScalePerWidth * s.vehicle.tractor.width);
    constraints.push_back(collision.get());
  }

  PathProblem problem(integrator, s.start, s.goal, constraints);
  if (s.planner.rest_to_rest) {
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(1, integrator.num_parameters());
    E.row(0).head(M) = basis.EndValueFunctional();  // u1(0) = u1(1) = 0
    problem.SetLinearEqualities(E);
  }

  // initial guess
  Eigen::VectorXd lambda(integrator.num_parameters());
  if (initial_coefficients) {
    if (initial_coefficients->rows() != m || initial_coefficients->cols() != M) {
      throw std::invalid_argument("initial coefficients: expected " + std::to_string(m) + " x " +
                                  std::to_string(M) + ", got " +
                                  std::to_string(initial_coefficients->rows()) + " x " +
                                  std::to_string(initial_coefficients->cols()));
    }
    for (int i = 0; i < m; ++i) lambda.segment(i * M, M) = initial_coefficients->row(i).transpose();
  } else {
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
    lambda.setZero();
    if (!breaks.empty()) {
      for (int i = 0; i < m; ++i)
        lambda.segment(i * M, M) = basis.ProjectPiecewiseConstant(breaks, values[i]);
    }
  }

  SolverOptions options;
  options.tolerance = s.planner.tolerance;
  options.max_iterations = s.planner.max_iterations;
  options.violation_tolerance = kPathPointViolationShare * s.planner.tolerance;
  options.max_step = kMaxStep;
  const NewtonSolver solver(problem, options);
  Plan plan;
  plan.summary = solver.Solve(&lambda);

  // verify between the path points: max_violation is the dense figure, and
  // a plan is converged only when that is within tolerance too
  const DenseCheckResult dense = DenseCheck(s, model, lambda);
  plan.summary.max_violation = dense.max_violation;
  if (plan.summary.status == SolverStatus::kConverged &&
      dense.max_violation > s.planner.tolerance) {
    plan.summary.status = SolverStatus::kStalled;
    plan.summary.message = "converged at the path points, but the dense check found " +
                           dense.worst + " violated by " + Num(dense.max_violation) +
                           " at t = " + Num(dense.worst_time);
  }

  // sample the result at the path points
  PathData data = integrator.CreateData(/*sensitivity=*/false);
  integrator.Integrate(s.start, lambda, &data);
  plan.scenario = s.name;
  plan.units = s.units;
  plan.state_names = model.StateNames();
  plan.input_names = model.InputNames();
  plan.harmonics = s.planner.harmonics;
  plan.coefficients.resize(m, M);
  for (int i = 0; i < m; ++i) plan.coefficients.row(i) = lambda.segment(i * M, M).transpose();
  plan.t.resize(integrator.path_points());
  for (int j = 0; j < integrator.path_points(); ++j) plan.t[j] = integrator.path_time(j);
  plan.states = data.states.transpose();
  plan.inputs = data.inputs.transpose();
  return plan;
}

}  // namespace pathwarp
