// What the OMPL comparisons (ompl_comparison.cc, random_ompl.cc) share: the
// vehicle as an OMPL state space (R^3 (x, y, steering) x SO2 per body), the
// projection KPIECE1 grids, the kinematics x' = f(x) u of
// pathwarp::TractorTrailerModel as a state propagator (RK4), the state
// validity check (pathwarp::CheckState: exact body rectangles against the
// obstacle polygons and the limits) and a goal region that records when it
// was first reached.
#ifndef PATHWARP_TESTS_BENCHMARKS_OMPL_VEHICLE_H_
#define PATHWARP_TESTS_BENCHMARKS_OMPL_VEHICLE_H_

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp::ompl_vehicle {

namespace ob = ompl::base;
namespace oc = ompl::control;
using Clock = std::chrono::steady_clock;

inline constexpr double kLooseDistance = 5.0;                         // in, rear axle
inline constexpr double kLooseAngle = 10.0 * std::numbers::pi / 180;  // rad, every angle

inline double WrapAngle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

// the OMPL state space: R^3 (x, y, steering) x SO2 per body heading
class VehicleSpace {
 public:
  VehicleSpace(const Scenario& s, const TractorTrailerModel& model) : model_(model) {
    auto rv = std::make_shared<ob::RealVectorStateSpace>(3);
    ob::RealVectorBounds bounds(3);
    // x, y: the box around start, goal and obstacles, with a margin of a vehicle length
    Eigen::Vector2d lo = s.start.head<2>().cwiseMin(s.goal.head<2>());
    Eigen::Vector2d hi = s.start.head<2>().cwiseMax(s.goal.head<2>());
    for (const Polygon& p : s.obstacles) {
      for (const Eigen::Vector2d& v : p) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
    }
    const double margin = s.vehicle.tractor.length + 40;
    for (int i = 0; i < 2; ++i) {
      bounds.setLow(i, lo[i] - margin);
      bounds.setHigh(i, hi[i] + margin);
    }
    const double steer = s.limits.steering.value_or(std::numbers::pi / 2 - 0.05);
    bounds.setLow(2, -steer);
    bounds.setHigh(2, steer);
    rv->setBounds(bounds);
    auto compound = std::make_shared<ob::CompoundStateSpace>();
    compound->addSubspace(rv, 1.0);
    for (int b = 0; b < model.num_bodies(); ++b) {
      // one radian of heading weighs like a body length
      compound->addSubspace(std::make_shared<ob::SO2StateSpace>(), s.vehicle.tractor.length);
    }
    compound->lock();
    space_ = compound;
  }

  const ob::StateSpacePtr& space() const { return space_; }

  void ToVector(const ob::State* state, Eigen::VectorXd* x) const {
    const auto* c = state->as<ob::CompoundState>();
    const auto* rv = c->as<ob::RealVectorStateSpace::StateType>(0);
    x->resize(model_.num_states());
    (*x)[0] = rv->values[0];
    (*x)[1] = rv->values[1];
    (*x)[2] = rv->values[2];
    for (int b = 0; b < model_.num_bodies(); ++b) {
      (*x)[model_.heading_index(b)] = c->as<ob::SO2StateSpace::StateType>(1 + b)->value;
    }
  }

  void FromVector(const Eigen::VectorXd& x, ob::State* state) const {
    auto* c = state->as<ob::CompoundState>();
    auto* rv = c->as<ob::RealVectorStateSpace::StateType>(0);
    rv->values[0] = x[0];
    rv->values[1] = x[1];
    rv->values[2] = x[2];
    for (int b = 0; b < model_.num_bodies(); ++b) {
      c->as<ob::SO2StateSpace::StateType>(1 + b)->value = WrapAngle(x[model_.heading_index(b)]);
    }
  }

 private:
  const TractorTrailerModel& model_;
  ob::StateSpacePtr space_;
};

// the projection KPIECE1 grids: the rear axle's (x, y)
class AxleProjection : public ob::ProjectionEvaluator {
 public:
  explicit AxleProjection(const ob::StateSpacePtr& space) : ob::ProjectionEvaluator(space) {}
  unsigned int getDimension() const override { return 2; }
  void defaultCellSizes() override { cellSizes_ = {5.0, 5.0}; }
  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> p) const override {
    const auto* rv = state->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(0);
    p[0] = rv->values[0];
    p[1] = rv->values[1];
  }
};

// x' = f(x) u held constant over `duration`, RK4 in steps of at most 0.002
class Propagator : public oc::StatePropagator {
 public:
  Propagator(const oc::SpaceInformationPtr& si, const VehicleSpace& space,
             const TractorTrailerModel& model)
      : oc::StatePropagator(si), space_(space), model_(model) {}

  void propagate(const ob::State* start, const oc::Control* control, const double duration,
                 ob::State* result) const override {
    Eigen::VectorXd x;
    space_.ToVector(start, &x);
    const double* values = control->as<oc::RealVectorControlSpace::ControlType>()->values;
    Eigen::VectorXd u(model_.num_inputs());
    for (int i = 0; i < model_.num_inputs(); ++i) u[i] = values[i];
    const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(duration) / 0.002)));
    const double h = duration / steps;
    const int n = model_.num_states();
    Eigen::VectorXd k1(n), k2(n), k3(n), k4(n);
    for (int k = 0; k < steps; ++k) {
      model_.Evaluate(x, u, k1, nullptr, nullptr);
      model_.Evaluate(x + 0.5 * h * k1, u, k2, nullptr, nullptr);
      model_.Evaluate(x + 0.5 * h * k2, u, k3, nullptr, nullptr);
      model_.Evaluate(x + h * k3, u, k4, nullptr, nullptr);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    space_.FromVector(x, result);
    si_->getStateSpace()->enforceBounds(result);
  }

 private:
  const VehicleSpace& space_;
  const TractorTrailerModel& model_;
};

// the goal: the planner's end-point error max |x - goal| within `tolerance`;
// records, for one run, the closest state seen and when, and when the loose
// region was first reached
class DockGoal : public ob::GoalSampleableRegion {
 public:
  // loose region: rear axle within loose_distance (file units), every angle
  // within loose_angle
  DockGoal(const oc::SpaceInformationPtr& si, const VehicleSpace& space,
           const TractorTrailerModel& model, const Eigen::VectorXd& goal, double tolerance,
           double loose_distance = kLooseDistance, double loose_angle = kLooseAngle)
      : ob::GoalSampleableRegion(si),
        space_(space),
        model_(model),
        goal_(goal),
        loose_distance_(loose_distance),
        loose_angle_(loose_angle) {
    threshold_ = tolerance;
  }

  // the closest state is the one of least max(axle distance / loose distance,
  // largest angle error / loose angle): <= 1 inside the loose region
  struct Record {
    double best_loose = std::numeric_limits<double>::infinity();
    double best = 0;            // its max-norm error (file units and rad)
    double best_position = 0;   // its axle distance (in)
    double best_angle = 0;      // its largest angle error (rad)
    double time_to_best = 0;    // s
    double time_to_loose = -1;  // s; < 0: never
    double time_to_exact = -1;
  };

  void Start() {
    record_ = Record();
    start_ = Clock::now();
  }
  const Record& record() const { return record_; }

  // error parts of one state: max-norm, position, largest angle
  void Errors(const ob::State* st, double* max_norm, double* position, double* angle) const {
    Eigen::VectorXd x;
    space_.ToVector(st, &x);
    *position = std::hypot(x[0] - goal_[0], x[1] - goal_[1]);
    *angle = std::abs(x[2] - goal_[2]);
    *max_norm = std::max({std::abs(x[0] - goal_[0]), std::abs(x[1] - goal_[1]), *angle});
    for (int b = 0; b < model_.num_bodies(); ++b) {
      const int i = model_.heading_index(b);
      const double e = std::abs(WrapAngle(x[i] - goal_[i]));
      *angle = std::max(*angle, e);
      *max_norm = std::max(*max_norm, e);
    }
  }

  double distanceGoal(const ob::State* st) const override {
    double d, p, a;
    Errors(st, &d, &p, &a);
    return d;
  }

  bool isSatisfied(const ob::State* st, double* distance) const override {
    double d, p, a;
    Errors(st, &d, &p, &a);
    if (distance) *distance = d;
    const double t = std::chrono::duration<double>(Clock::now() - start_).count();
    const double loose = std::max(p / loose_distance_, a / loose_angle_);
    if (loose < record_.best_loose) {
      record_.best_loose = loose;
      record_.best = d;
      record_.best_position = p;
      record_.best_angle = a;
      record_.time_to_best = t;
    }
    if (record_.time_to_loose < 0 && p <= loose_distance_ && a <= loose_angle_) {
      record_.time_to_loose = t;
    }
    const bool exact = d <= threshold_;
    if (exact && record_.time_to_exact < 0) record_.time_to_exact = t;
    return exact;
  }

  void sampleGoal(ob::State* st) const override { space_.FromVector(goal_, st); }
  unsigned int maxSampleCount() const override { return 1; }

 private:
  const VehicleSpace& space_;
  const TractorTrailerModel& model_;
  Eigen::VectorXd goal_;
  double loose_distance_, loose_angle_;
  Clock::time_point start_;
  mutable Record record_;
};

// A state is valid when it is inside the space's bounds and CheckState finds
// no violation (scenario and model must outlive the checker).
inline ob::StateValidityCheckerFn ValidityChecker(const ob::SpaceInformation* si,
                                                  const VehicleSpace& space, const Scenario& s,
                                                  const TractorTrailerModel& model) {
  return [si, &space, &s, &model](const ob::State* st) {
    if (!si->satisfiesBounds(st)) return false;
    Eigen::VectorXd x;
    space.ToVector(st, &x);
    return CheckState(s, model, x).max_violation <= 0;
  };
}

}  // namespace pathwarp::ompl_vehicle

#endif  // PATHWARP_TESTS_BENCHMARKS_OMPL_VEHICLE_H_
