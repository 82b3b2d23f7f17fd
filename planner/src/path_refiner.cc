#include "pathwarp/planner/path_refiner.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/elapsed.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/is_valid.h"

namespace pathwarp {
namespace {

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
// a converged plan keeps at least this share of the clearance margin from
// every obstacle at every dense sample, so that the replay's tracking error
// (a millimetre) does not turn a touching plan into a collision
constexpr double kRequiredClearanceShare = 0.25;

// what the dense check found, for messages: the worst violation, else the
// clearance shortfall
std::string DenseFinding(const DenseCheckResult& d, double clearance) {
  if (d.max_violation > 0) {
    return d.worst + (d.max_penetration > 0 ? " overlapping by " : " violated by ") +
           FormatNumber(d.max_violation) + " at t = " + FormatNumber(d.worst_time);
  }
  const double floor = kClearanceBetweenSamplesShare * clearance;
  if (d.max_clearance_shortfall <= 0 && d.min_clearance_bound < floor) {
    return d.bound_body +
           (d.min_clearance_bound < 0
                ? std::string(" possibly overlapping between samples")
                : " possibly closer than " + FormatNumber(floor) + " between samples") +
           " (clearance bound " + FormatNumber(d.min_clearance_bound) +
           " at t = " + FormatNumber(d.bound_time) + " with " + std::to_string(d.finest_factor) +
           " samples per path interval)";
  }
  return d.shortfall_body + " closer than the required clearance " + FormatNumber(clearance) +
         " by " + FormatNumber(d.max_clearance_shortfall) +
         " at t = " + FormatNumber(d.shortfall_time);
}

// The verdict on a refinement: a plan is converged only when the dense
// check agrees (dense_ok); the message says what the dense check found.
void DenseVerdict(bool dense_ok, double clearance, RefineSummary* out) {
  out->solver.max_violation = out->dense.max_violation;
  if (out->solver.status == SolverStatus::kConverged && !dense_ok) {
    out->solver.status = SolverStatus::kStalled;
    out->solver.message =
        "converged at the path points, but the dense check found " +
        DenseFinding(out->dense, clearance) +
        (out->exchange_rounds > 0
             ? " after " + std::to_string(out->exchange_rounds) + " rounds of added samples"
             : "");
  } else if (out->solver.status != SolverStatus::kConverged && !dense_ok &&
             out->exchange_rounds > 0) {
    // the exchange rounds ran out of iterations or time: say what they were fixing
    out->solver.message += " in round " + std::to_string(out->exchange_rounds) +
                           " of added samples (the dense check found " +
                           DenseFinding(out->dense, clearance) + ")";
  }
}

// appends the iterations of one exchange round (`round`, without its
// record 0) to `history`, numbered on
void AppendHistory(const std::vector<IterationRecord>& round,
                   std::vector<IterationRecord>* history) {
  for (size_t h = 1; h < round.size(); ++h) {
    IterationRecord r = round[h];
    r.iteration = static_cast<int>(history->size());
    history->push_back(r);
  }
}

}  // namespace

bool RefineOptions::IsValid(std::string* error) const {
  if (dense_factor < 1)
    return Invalid(error, "dense_factor: expected at least 1, got " + std::to_string(dense_factor));
  if (exchange_rounds < 0)
    return Invalid(error, "exchange_rounds: expected >= 0, got " + std::to_string(exchange_rounds));
  if (!(exchange_limit_share > 0 && exchange_limit_share <= 1))
    return Invalid(error, "exchange_limit_share: expected a share in (0, 1], got " +
                              FormatNumber(exchange_limit_share));
  if (!(collision_scale_per_width > 0) || !std::isfinite(collision_scale_per_width))
    return Invalid(error, "collision_scale_per_width: expected a positive number, got " +
                              FormatNumber(collision_scale_per_width));
  return true;
}

PathRefiner::PathRefiner(const Scenario& s, RefineOptions options)
    : scenario_(&s),
      options_(options),
      model_(s.vehicle),
      integrator_(model_, s.planner.harmonics, s.planner.path_points, kSubsteps) {
  if (std::string e; !options_.IsValid(&e)) throw std::invalid_argument("RefineOptions: " + e);
  // limits as state bounds, one penalty row per constraint
  std::vector<StateBoundConstraint::Row> rows;
  if (s.limits.steering)
    rows.push_back({"steering", {{TractorTrailerModel::kSteering, 1.0}}, *s.limits.steering});
  if (s.limits.jackknife) {
    for (int k = 1; k <= model_.num_trailers(); ++k) {
      rows.push_back({"jackknife" + std::to_string(k),
                      {{model_.heading_index(k - 1), 1.0}, {model_.heading_index(k), -1.0}},
                      *s.limits.jackknife});
    }
  }
  if (s.limits.trailer_steering) {
    for (int k = 1; k <= model_.num_trailers(); ++k) {
      if (model_.trailer_steering_index(k) < 0) continue;
      rows.push_back({"trailer" + std::to_string(k) + "_steering",
                      {{model_.trailer_steering_index(k), 1.0}},
                      *s.limits.trailer_steering});
    }
  }
  if (!rows.empty()) {
    limits_ = std::make_unique<StateBoundConstraint>(std::move(rows), kLimitWeight, kLimitMargin);
    constraints_.push_back(limits_.get());
  }

  // obstacles: contour map + body points + obstacle corners
  if (!s.obstacles.empty() && s.collision_points > 0) {
    ContourMapOptions mo;
    mo.resolution = s.vehicle.tractor.width * kMapResolutionPerWidth;
    mo.margin = s.vehicle.tractor.width * kClearancePerWidth;
    map_ = ContourMap(s.obstacles, mo);
    std::vector<Eigen::Vector2d> vertices;
    for (const Polygon& p : s.obstacles) vertices.insert(vertices.end(), p.begin(), p.end());
    const std::vector<BodyRectangle> rects = BodyRectangles(s.vehicle);
    collision_ = std::make_unique<CollisionConstraint>(
        model_, map_, OutlinePoints(rects, s.collision_points), rects, std::move(vertices),
        kCollisionWeight, mo.margin, options_.collision_scale_per_width * s.vehicle.tractor.width);
    constraints_.push_back(collision_.get());
  }
  problem_ = MakeProblem(integrator_);
}

std::unique_ptr<PathProblem> PathRefiner::MakeProblem(const PathIntegrator& integrator) const {
  const Scenario& s = *scenario_;
  auto problem = std::make_unique<PathProblem>(integrator, s.start, s.goal, constraints_);
  if (s.planner.rest_to_rest) {
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(1, integrator.num_parameters());
    E.row(0).head(integrator.basis().size()) =
        integrator.basis().EndValueFunctional();  // u1(0) = u1(1) = 0
    problem->SetLinearEqualities(E);
  }
  return problem;
}

double PathRefiner::RequiredClearance() const {
  const Scenario& s = *scenario_;
  return s.obstacles.empty() || s.collision_points <= 0
             ? 0.0
             : kRequiredClearanceShare * kClearancePerWidth * s.vehicle.tractor.width;
}

SolverOptions PathRefiner::Options(double time_limit_s, int max_iterations) const {
  SolverOptions o;
  o.tolerance = scenario_->planner.tolerance;
  o.max_iterations = max_iterations > 0
                         ? std::min(max_iterations, scenario_->planner.max_iterations)
                         : scenario_->planner.max_iterations;
  o.violation_tolerance = kPathPointViolationShare * scenario_->planner.tolerance;
  o.max_step = kMaxStep;
  // the samples keep the clearance the dense check requires, so that a
  // sample the exchange method adds is a constraint the Newton steps meet
  // (with only "no overlap" there, a sample could pass and the dense check
  // fail at the same time, round after round)
  o.hard_clearance = RequiredClearance();
  o.time_limit_s = std::max(time_limit_s, 1e-3);
  return o;
}

RefineSummary PathRefiner::Refine(Eigen::VectorXd* lambda, double time_limit_s,
                                  int max_iterations) const {
  const auto t0 = SteadyClock::now();
  const Scenario& s = *scenario_;
  const double tol = s.planner.tolerance;
  RefineSummary out;
  out.solver = NewtonSolver(*problem_, Options(time_limit_s, max_iterations)).Solve(lambda);

  // verify between the path points; while it finds a violation, add samples
  // at the violating times (on the dense grid: the exchange integrator takes
  // dense_factor RK4 steps per interval, so dense sample k is its step k)
  std::vector<int> violating;
  const double limit_threshold = options_.exchange_limit_share * tol;
  const double clearance = RequiredClearance();
  out.dense =
      DenseCheck(s, model_, *lambda, options_.dense_factor, &violating, limit_threshold, clearance);
  // the samples keep the clearance, the path between them half of it
  // (dense_check.h, kClearanceBetweenSamplesShare)
  auto dense_ok = [&] {
    return out.dense.CollisionFree() && out.dense.max_clearance_shortfall <= 0 &&
           out.dense.min_clearance_bound >= kClearanceBetweenSamplesShare * clearance &&
           out.dense.max_limit_excursion <= tol;
  };
  if (out.solver.status == SolverStatus::kConverged && !dense_ok() &&
      options_.exchange_rounds > 0) {
    // the exchange problem integrates on the grid of the samples it must
    // meet (its step k is the dense sample k); the grid only grows finer
    // (a finer pass of the certificate), and the samples follow it
    int grid = 0;
    std::unique_ptr<PathIntegrator> fine;
    std::unique_ptr<PathProblem> problem;
    std::vector<int> samples;
    int iterations = out.solver.iterations;
    std::vector<IterationRecord> history = out.solver.history;
    for (int round = 0; round < options_.exchange_rounds; ++round) {
      const int found_grid = out.dense.finest_factor;
      if (found_grid > grid) {
        for (int& k : samples) k *= found_grid / std::max(grid, 1);
        grid = found_grid;
        fine = std::make_unique<PathIntegrator>(model_, s.planner.harmonics, s.planner.path_points,
                                                grid);
        problem = MakeProblem(*fine);
      }
      for (int k : violating)
        if (k > 0) samples.push_back(k * (grid / found_grid));
      problem->SetExtraSamples(samples);
      samples = problem->extra_samples();
      ++out.exchange_rounds;
      out.extra_samples = static_cast<int>(samples.size());
      const double left = time_limit_s - SecondsSince(t0);
      if (left <= 0) break;
      out.solver = NewtonSolver(*problem, Options(left, max_iterations)).Solve(lambda);
      iterations += out.solver.iterations;
      AppendHistory(out.solver.history, &history);
      out.dense = DenseCheck(s, model_, *lambda, options_.dense_factor, &violating, limit_threshold,
                             clearance);
      if (out.solver.status != SolverStatus::kConverged || dense_ok()) break;
    }
    out.solver.iterations = iterations;
    out.solver.history = std::move(history);
  }

  // The iteration or time limit ended the last Newton run on an iterate that
  // meets the scenario's tolerance everywhere: its goal error within the
  // tolerance and the dense check passing (every limit within the tolerance
  // at every sample, no overlap possible between them, the clearance kept).
  // Only the path points' own, stricter target was missed
  // (kPathPointViolationShare of the tolerance: room for the excursions
  // between them, which the dense check has now measured), so the plan is
  // converged. Nothing else is relaxed: a singular or stalled run stays so.
  if (out.solver.status == SolverStatus::kMaxIterations && out.solver.end_point_error <= tol &&
      dense_ok()) {
    out.solver.status = SolverStatus::kConverged;
    out.solver.message =
        "end-point error within tolerance, and every limit within it at every dense sample, no "
        "overlap (" +
        out.solver.message + " before the path points came within " +
        FormatNumber(kPathPointViolationShare) + " of it)";
  }

  // the verdict: a plan is converged only when the dense check agrees
  DenseVerdict(dense_ok(), clearance, &out);
  out.solver.solve_time_ms = 1e3 * SecondsSince(t0);
  return out;
}

}  // namespace pathwarp
