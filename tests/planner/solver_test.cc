#include "pathwarp/planner/solver.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/path_constraint.h"
#include "pathwarp/planner/path_integrator.h"
#include "pathwarp/planner/path_problem.h"
#include "pathwarp/planner/vehicle_model.h"
#include "planner/test_scenarios.h"

// the iteration loop must not allocate
#include "planner/allocation_counter.h"

namespace pathwarp {
namespace {

TEST(SolverOptions, ValidateNamesTheProblem) {
  EXPECT_EQ(ValidationError(SolverOptions()), "");
  SolverOptions o;
  o.tolerance = -1;
  EXPECT_NE(ValidationError(o).find("tolerance"), std::string::npos);
  o = SolverOptions();
  o.step_lengths = {};
  EXPECT_NE(ValidationError(o).find("step_lengths"), std::string::npos);
  o = SolverOptions();
  o.max_iterations = -2;
  EXPECT_NE(ValidationError(o).find("max_iterations"), std::string::npos);
  o = SolverOptions();
  o.hard_clearance = -0.1;
  EXPECT_NE(ValidationError(o).find("hard_clearance"), std::string::npos);
  o.hard_clearance = NAN;
  EXPECT_NE(ValidationError(o).find("hard_clearance"), std::string::npos);
}

// the IsValid convention: false, and "key: expected X, got Y" when asked
TEST(SolverOptions, IsValidSaysKeyExpectedAndGot) {
  SolverOptions o;
  std::string error = "untouched";
  EXPECT_TRUE(o.IsValid(&error));
  EXPECT_EQ(error, "untouched");
  o.tolerance = 0;
  EXPECT_FALSE(o.IsValid());  // no message wanted
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error, "tolerance: expected a positive number, got 0");
  o = SolverOptions();
  o.singular_threshold = 2;
  EXPECT_EQ(ValidationError(o), "singular_threshold: expected (0, 1), got 2");
}

TEST(SolverStatus, Names) {
  EXPECT_STREQ(SolverStatusName(SolverStatus::kConverged), "converged");
  EXPECT_STREQ(SolverStatusName(SolverStatus::kMaxIterations), "max_iterations");
  EXPECT_STREQ(SolverStatusName(SolverStatus::kStalled), "stalled");
  EXPECT_STREQ(SolverStatusName(SolverStatus::kSingular), "singular");
}

TEST(NewtonSolver, RejectsInvalidOptions) {
  const UnicycleModel model;
  const PathIntegrator in(model, 3, 11, 2);
  const PathProblem problem(in, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 0));
  SolverOptions o;
  o.tolerance = 0;
  EXPECT_THROW(NewtonSolver(problem, o), std::invalid_argument);
}

// Every step the solver takes lowers |r| by at least the factor
// 1 - min_relative_decrease (SolverOptions): the history's residual norms
// fall strictly, and a solve that finds no such step stops.
void ExpectEveryStepDecreases(const SolverSummary& s, const SolverOptions& o) {
  for (size_t i = 1; i < s.history.size(); ++i) {
    EXPECT_LT(s.history[i].residual_norm,
              (1 - o.min_relative_decrease) * s.history[i - 1].residual_norm)
        << "iteration " << s.history[i].iteration;
  }
}

// The rest-to-rest row E lambda = 0 (the speed is zero at both ends) holds
// exactly in a converged solve, even one that starts at a plan which reaches
// the goal but not from rest: the solver first projects the guess onto
// E lambda = 0 (the stop tests look at the end point and the violations
// only, so without it such a start would be returned as converged), and the
// minimum-norm Newton steps keep it there.
TEST(NewtonSolver, ConvergedSolveHoldsTheLinearEqualities) {
  const UnicycleModel model;
  const PathIntegrator in(model, 3, 21, 2);
  SolverOptions o;
  o.tolerance = 1e-8;
  // a plan to the goal that drives off at speed 0.5
  const PathProblem free(in, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 1, 0));
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(in.num_parameters());
  lambda[0] = 0.5;                      // a constant speed: 0.5 at both ends
  lambda[in.basis().size() + 2] = 1.0;  // turning left, then right
  ASSERT_EQ(NewtonSolver(free, o).Solve(&lambda).status, SolverStatus::kConverged);

  PathProblem rest(in, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 1, 0));
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(1, in.num_parameters());
  E.row(0).head(in.basis().size()) = in.basis().EndValueFunctional();
  rest.SetLinearEqualities(E);
  ASSERT_GT(std::abs((E * lambda)[0]), 0.01) << "the start is not at rest";
  const SolverSummary s = NewtonSolver(rest, o).Solve(&lambda);
  ASSERT_EQ(s.status, SolverStatus::kConverged) << s.message;
  EXPECT_GT(s.iterations, 0);
  EXPECT_LE(std::abs((E * lambda)[0]), 1e-12 * lambda.norm());
  EXPECT_LE(s.end_point_error, o.tolerance);
  ExpectEveryStepDecreases(s, o);
}

// Parallel parking of a unicycle: converges quadratically near the end.
TEST(NewtonSolver, UnicycleSidewaysConverges) {
  const UnicycleModel model;
  const PathIntegrator in(model, 3, 21, 2);
  const PathProblem problem(in, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 1, 0));
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(in.num_parameters());
  lambda[0] = 0.5;                      // drive forward ...
  lambda[in.basis().size() + 2] = 1.0;  // ... turning left, then right
  SolverOptions o;
  o.tolerance = 1e-8;
  const SolverSummary s = NewtonSolver(problem, o).Solve(&lambda);
  EXPECT_EQ(s.status, SolverStatus::kConverged) << s.message;
  EXPECT_LE(s.end_point_error, 1e-8);
  ASSERT_GE(s.history.size(), 3u);
  // the last steps are full Newton steps with a fast decrease
  const IterationRecord& last = s.history.back();
  const IterationRecord& prev = s.history[s.history.size() - 2];
  EXPECT_LT(last.end_point_error, 0.1 * prev.end_point_error);
  EXPECT_EQ(static_cast<int>(s.history.size()), s.iterations + 1);
  ExpectEveryStepDecreases(s, o);
  // the line search stops once |r| grows again after a decrease: a full
  // step is the third of the lengths 2, 1.4, 1, 0.7, ... and the fourth, whose
  // |r| is larger, ends the stage (the lengths left are never evaluated)
  ASSERT_EQ(o.step_lengths.size(), 10u);
  int full_steps = 0;
  for (size_t i = 1; i < s.history.size(); ++i) {
    EXPECT_GT(s.history[i].trials, 0);
    EXPECT_LT(s.history[i].trials, 10) << "iteration " << i;
    if (s.history[i].step == 1.0) {
      ++full_steps;
      EXPECT_EQ(s.history[i].trials, 4) << "iteration " << i;
    }
  }
  EXPECT_GE(full_steps, 2);
  EXPECT_EQ(s.history[0].trials, 0);
}

// From rest the linearization only reaches the directions of B(x0): y is not
// reachable, G loses rank and the damped step is taken (and reported).
TEST(NewtonSolver, DampedFallbackWhenTheJacobianLosesRank) {
  const UnicycleModel model;
  const PathIntegrator in(model, 3, 21, 2);
  const PathProblem problem(in, Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 1, 0.5));
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(in.num_parameters());
  SolverOptions o;
  o.max_iterations = 30;
  const SolverSummary s = NewtonSolver(problem, o).Solve(&lambda);
  ASSERT_GE(s.history.size(), 2u);
  EXPECT_TRUE(s.history[1].damped);
  EXPECT_EQ(s.status, SolverStatus::kConverged) << s.message;
  ExpectEveryStepDecreases(s, o);
}

// A workspace made once serves every solve of its problem: a second solve in
// a workspace another solve left dirty gives, bit for bit, the first's
// result; one made for another problem is refused.
TEST(NewtonSolver, ReusedWorkspaceGivesTheSameSolve) {
  const UnicycleModel model;
  const PathIntegrator in(model, 3, 21, 2);
  const PathProblem problem(in, Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 1, 0.5));
  SolverOptions o;
  o.max_iterations = 30;
  const NewtonSolver solver(problem, o);
  Eigen::VectorXd fresh = Eigen::VectorXd::Zero(in.num_parameters());
  const SolverSummary a = solver.Solve(&fresh);

  SolverWorkspace ws(problem);
  Eigen::VectorXd other = Eigen::VectorXd::Constant(in.num_parameters(), 0.3);
  solver.Solve(&other, &ws);  // leaves the workspace dirty
  Eigen::VectorXd reused = Eigen::VectorXd::Zero(in.num_parameters());
  const SolverSummary b = solver.Solve(&reused, &ws);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(fresh, reused);

  const PathIntegrator smaller(model, 2, 21, 2);
  const PathProblem other_problem(smaller, Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 1, 0.5));
  SolverWorkspace wrong(other_problem);
  EXPECT_THROW(solver.Solve(&reused, &wrong), std::invalid_argument);
}

// A goal that no path reaches inside the constraints: the solver stops with
// a status other than converged, never loops forever or throws.
TEST(NewtonSolver, ImpossibleGoalEndsWithAStatus) {
  const UnicycleModel model;
  const PathIntegrator in(model, 2, 21, 2);
  // |theta| <= 0.05 everywhere yet the goal heading is 1 rad
  const StateBoundConstraint bound({{"heading", {{2, 1.0}}, 0.05}}, 1.0);
  const PathProblem problem(in, Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 1.0), {&bound});
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(in.num_parameters());
  lambda[0] = 1;
  SolverOptions o;
  o.max_iterations = 40;
  const SolverSummary s = NewtonSolver(problem, o).Solve(&lambda);
  EXPECT_NE(s.status, SolverStatus::kConverged);
  EXPECT_FALSE(s.message.empty());
  EXPECT_GT(s.max_violation, 0.01);
  // it stops where no step lowers |r| enough, having lowered it at every step
  EXPECT_EQ(s.status, SolverStatus::kStalled) << s.message;
  ExpectEveryStepDecreases(s, o);
}

TEST(NewtonSolver, IterationLoopDoesNotAllocate) {
  const Scenario sc = testing::PaperDockFree();
  const TractorTrailerModel model(sc.vehicle);
  const PathIntegrator in(model, 20, 101, 2);
  const StateBoundConstraint limits(
      {{"steering", {{2, 1.0}}, 0.6}, {"jackknife1", {{3, 1.0}, {4, -1.0}}, 1.2}}, 1.0);
  PathProblem problem(in, sc.start, sc.goal, {&limits});
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(1, in.num_parameters());
  E.row(0).head(in.basis().size()) = in.basis().EndValueFunctional();
  problem.SetLinearEqualities(E);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(in.num_parameters());
  lambda.head(in.basis().size()) =
      in.basis().ProjectPiecewiseConstant({0.333, 0.667, 1.0}, {150, -150, 150});
  long at_first = -1, at_last = -1;
  int calls = 0;
  SolverOptions o;
  o.max_iterations = 5;
  o.callback = [&](const IterationRecord&) {
    if (calls++ == 0) at_first = testing::AllocationCount();
    at_last = testing::AllocationCount();
  };
  const NewtonSolver solver(problem, o);
  const SolverSummary s = solver.Solve(&lambda);
  ASSERT_GE(calls, 3) << SolverStatusName(s.status);
  EXPECT_EQ(at_last - at_first, 0) << "allocations inside the iteration loop";
}

TEST(AllocationCounter, CountsAllocations) {
  const long before = testing::AllocationCount();
  void* p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(testing::AllocationCount() - before, 1);
}

}  // namespace
}  // namespace pathwarp
