// The refinement stage of the planning pipeline (seed -> refine -> verify):
// the path-space Newton iteration of the paper from a seed, then the exact
// dense check between the path points, and where that finds a violation the
// exchange method for the semi-infinite constraint: penalty samples are
// added at the violating times and Newton continues from where it stopped,
// until the dense check passes or the rounds run out.
//
// A converged result reaches the goal within the tolerance, keeps every limit
// within the tolerance at every dense sample, and has no overlap at all with
// an obstacle at any dense sample (collision is hard; the clearance margin of
// the contour map is the target the penalties aim for).
#ifndef PATHWARP_PLANNER_PATH_REFINER_H_
#define PATHWARP_PLANNER_PATH_REFINER_H_

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "pathwarp/planner/collision_constraint.h"
#include "pathwarp/planner/contour_map.h"
#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/path_constraint.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/path_problem.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

struct RefineOptions {
  int dense_factor = 10;    // dense samples per path-point interval
  int exchange_rounds = 4;  // rounds of added samples after the first solve
  // a limit is sampled between the path points where the dense check finds
  // it beyond this share of the tolerance
  double exchange_limit_share = 0.5;
  // collision depths enter the exterior penalty in units of this many
  // tractor widths. Wide (1): deep penetrations of a rough guess (a trailer
  // half through a wall) stay out of the penalty's flat, saturated part.
  // Narrow (0.1, the search seeds'): a near-feasible seed's last centimetres
  // of clearance keep a steep penalty, where a wide scale leaves its slope
  // nearly flat and Newton creeps (docs/method.md)
  double collision_scale_per_width = 1.0;

  // true when every field is in range; otherwise false, with "key: expected
  // X, got Y" in *error when not null (pathwarp/planner/is_valid.h).
  bool IsValid(std::string* error = nullptr) const;
};

struct RefineSummary {
  SolverSummary solver;  // the last Newton run; iterations summed over the rounds
  DenseCheckResult dense;
  int exchange_rounds = 0;  // rounds with added samples
  int extra_samples = 0;    // samples added in all
};

class PathRefiner {
 public:
  // Builds the model, the constraints (limits, contour map and collision
  // rows) and the path problem of a valid scenario (ValidateScenario).
  // Immutable afterwards: Refine may run concurrently on one refiner.
  explicit PathRefiner(const Scenario& scenario, RefineOptions options = {});
  PathRefiner(const PathRefiner&) = delete;
  PathRefiner& operator=(const PathRefiner&) = delete;

  const Scenario& scenario() const { return *scenario_; }
  const TractorTrailerModel& model() const { return model_; }
  const PathIntegrator& integrator() const { return integrator_; }
  // the path-point problem the Newton iteration solves first
  const PathProblem& problem() const { return *problem_; }

  // Newton from *lambda (m M), then verify and exchange; *lambda receives the
  // last iterate. `time_limit_s` (> 0) bounds the whole call; each Newton run
  // takes at most the scenario's planner.max_iterations iterations, and at
  // most `max_iterations` when that is positive.
  RefineSummary Refine(Eigen::VectorXd* lambda, double time_limit_s, int max_iterations = 0) const;

  // the clearance a converged plan keeps from every obstacle at every dense
  // sample, and kClearanceBetweenSamplesShare of it between them by the dense
  // check's certificate (scenario units; 0 without obstacles)
  double RequiredClearance() const;

 private:
  SolverOptions Options(double time_limit_s, int max_iterations) const;
  std::unique_ptr<PathProblem> MakeProblem(const PathIntegrator& integrator) const;

  const Scenario* scenario_;
  RefineOptions options_;
  TractorTrailerModel model_;
  PathIntegrator integrator_;
  std::unique_ptr<StateBoundConstraint> limits_;
  ContourMap map_;
  std::unique_ptr<CollisionConstraint> collision_;
  std::vector<const PathConstraint*> constraints_;
  std::unique_ptr<PathProblem> problem_;
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_PATH_REFINER_H_
