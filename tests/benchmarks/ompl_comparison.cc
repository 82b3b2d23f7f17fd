// Peer comparison: the tractor-trailer docking problems (tt-dock-limits,
// tt-dock-collision) solved by OMPL's kinodynamic planners (ompl::control
// SST, KPIECE1, RRT) over several seeds, and by pathwarp's path-space Newton
// planner, in one run. Both see the same problem:
//   - the same kinematics: the ODE x' = f(x) u of pathwarp::TractorTrailerModel
//     (inputs: front-wheel speed in file units per unit normalized time and
//     steering rate in rad per unit time), integrated by RK4;
//   - the same limits, obstacles and collision check: a state is valid when
//     pathwarp::CheckState (exact body rectangles against the obstacle
//     polygons, steering and jackknife limits) finds no violation;
//   - the same goal: the state error max |x - goal| (file units and rad, the
//     planner's end-point error) within the scenario's tolerance (0.01) is an
//     exact solution; a "loose" region (rear axle within 5 in, every angle
//     within 10 deg) is reported too.
// OMPL's control bounds are 1.5 times the largest speed and steering rate of
// pathwarp's own plan, its time horizon free (control durations of 1..20
// steps of 0.01 normalized time).
//
// Usage: pathwarp_ompl_comparison [--seeds N] [--time-limit S] [--output FILE.md]
// Prints a Markdown table; with --output also writes it to FILE.md.
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp {
namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;
using Clock = std::chrono::steady_clock;

constexpr double kLooseDistance = 5.0;                         // in, rear axle
constexpr double kLooseAngle = 10.0 * std::numbers::pi / 180;  // rad, every angle

double WrapAngle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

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
  DockGoal(const oc::SpaceInformationPtr& si, const VehicleSpace& space,
           const TractorTrailerModel& model, const Eigen::VectorXd& goal, double tolerance)
      : ob::GoalSampleableRegion(si), space_(space), model_(model), goal_(goal) {
    threshold_ = tolerance;
  }

  // the closest state is the one of least max(axle distance / 5 in, largest
  // angle error / 10 deg): <= 1 inside the loose region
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
    const double loose = std::max(p / kLooseDistance, a / kLooseAngle);
    if (loose < record_.best_loose) {
      record_.best_loose = loose;
      record_.best = d;
      record_.best_position = p;
      record_.best_angle = a;
      record_.time_to_best = t;
    }
    if (record_.time_to_loose < 0 && p <= kLooseDistance && a <= kLooseAngle) {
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
  Clock::time_point start_;
  mutable Record record_;
};

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

std::string Fmt(double v, const char* format) {
  if (!std::isfinite(v)) return "-";
  char b[48];
  std::snprintf(b, sizeof(b), format, v);
  return b;
}

struct Row {
  std::string problem, planner;
  int runs = 0, exact = 0, loose = 0;
  double time_exact = NAN, time_loose = NAN, time_best = NAN;    // medians, s
  double best = NAN, best_position = NAN, best_angle_deg = NAN;  // medians
  std::string note;
};

Row RunOmpl(const std::string& problem, const Scenario& s, const TractorTrailerModel& model,
            const Eigen::VectorXd& u_max, const std::string& planner_name, int seeds,
            double time_limit) {
  VehicleSpace vs(s, model);
  vs.space()->registerDefaultProjection(std::make_shared<AxleProjection>(vs.space()));
  auto cspace = std::make_shared<oc::RealVectorControlSpace>(vs.space(), model.num_inputs());
  ob::RealVectorBounds cb(model.num_inputs());
  for (int i = 0; i < model.num_inputs(); ++i) {
    cb.setLow(i, -u_max[i]);
    cb.setHigh(i, u_max[i]);
  }
  cspace->setBounds(cb);

  Row row;
  row.problem = problem;
  row.planner = "OMPL " + planner_name;
  std::vector<double> t_exact, t_loose, t_best, best, best_p, best_a;
  for (int seed = 1; seed <= seeds; ++seed) {
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
    oc::SimpleSetup ss(cspace);
    const oc::SpaceInformationPtr& si = ss.getSpaceInformation();
    si->setPropagationStepSize(0.01);
    si->setMinMaxControlDuration(1, 20);
    ss.setStateValidityChecker([&](const ob::State* st) {
      if (!si->satisfiesBounds(st)) return false;
      Eigen::VectorXd x;
      vs.ToVector(st, &x);
      return CheckState(s, model, x).max_violation <= 0;
    });
    ss.setStatePropagator(std::make_shared<Propagator>(si, vs, model));
    ob::ScopedState<> start(vs.space());
    vs.FromVector(s.start, start.get());
    ss.setStartState(start);
    auto goal = std::make_shared<DockGoal>(si, vs, model, s.goal, s.planner.tolerance);
    ss.setGoal(goal);
    if (planner_name == "SST") {
      ss.setPlanner(std::make_shared<oc::SST>(si));
    } else if (planner_name == "KPIECE1") {
      ss.setPlanner(std::make_shared<oc::KPIECE1>(si));
    } else {
      ss.setPlanner(std::make_shared<oc::RRT>(si));
    }
    ss.setup();
    goal->Start();
    ss.solve(ob::timedPlannerTerminationCondition(time_limit));
    const DockGoal::Record& r = goal->record();
    ++row.runs;
    if (r.time_to_exact >= 0) {
      ++row.exact;
      t_exact.push_back(r.time_to_exact);
    }
    if (r.time_to_loose >= 0) {
      ++row.loose;
      t_loose.push_back(r.time_to_loose);
    }
    t_best.push_back(r.time_to_best);
    best.push_back(r.best);
    best_p.push_back(r.best_position);
    best_a.push_back(r.best_angle * 180 / std::numbers::pi);
    std::cerr << "  " << problem << " " << planner_name << " seed " << seed << ": closest "
              << "(max error " << Fmt(r.best, "%.3g") << ", axle " << Fmt(r.best_position, "%.3g")
              << " in, angle " << Fmt(r.best_angle * 180 / std::numbers::pi, "%.3g") << " deg) at "
              << Fmt(r.time_to_best, "%.2f") << " s; loose region "
              << (r.time_to_loose >= 0 ? "at " + Fmt(r.time_to_loose, "%.2f") + " s" : "never")
              << "\n";
  }
  row.time_exact = Median(t_exact);
  row.time_loose = Median(t_loose);
  row.time_best = Median(t_best);
  row.best = Median(best);
  row.best_position = Median(best_p);
  row.best_angle_deg = Median(best_a);
  return row;
}

Row RunPathwarp(const std::string& problem, const std::string& path, int repetitions,
                Plan* plan_out) {
  Row row;
  row.problem = problem;
  row.planner = "pathwarp (Newton, path space)";
  std::vector<double> times;
  Plan plan;
  for (int k = 0; k < repetitions; ++k) {
    const auto t0 = Clock::now();
    plan = PlanScenarioFile(path);
    times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  const SolverSummary& s = plan.summary;
  const bool converged = s.status == SolverStatus::kConverged;
  row.runs = 1;  // deterministic
  row.exact = converged ? 1 : 0;
  row.loose = row.exact;
  row.time_exact = converged ? Median(times) : NAN;
  row.time_loose = row.time_exact;
  row.time_best = Median(times);
  row.best = s.end_point_error;
  row.note =
      std::to_string(s.iterations) + " iterations, max violation " + Fmt(s.max_violation, "%.2g");
  *plan_out = plan;
  return row;
}

std::string Table(const std::vector<Row>& rows, int seeds, double time_limit,
                  const std::string& command) {
  std::ostringstream out;
  out << "| problem | planner | exact (0.01) | loose (5 in, 10 deg) | time to exact, s | "
         "time to loose, s | time to closest, s | closest: axle in | closest: angle deg | "
         "closest: max error |\n";
  out << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Row& r : rows) {
    const bool ours = r.planner.rfind("pathwarp", 0) == 0;
    out << "| " << r.problem << " | " << r.planner << " | " << r.exact << "/" << r.runs << " | "
        << r.loose << "/" << r.runs << " | " << Fmt(r.time_exact, "%.3f") << " | "
        << Fmt(r.time_loose, "%.3f") << " | " << Fmt(r.time_best, "%.3f") << " | "
        << (ours ? "-" : Fmt(r.best_position, "%.3g")) << " | "
        << (ours ? "-" : Fmt(r.best_angle_deg, "%.3g")) << " | " << Fmt(r.best, "%.3g") << " |\n";
  }
  out << "\nOMPL: " << seeds << " seeds per planner, " << Fmt(time_limit, "%g")
      << " s each; medians over the seeds (the time columns over the seeds that reached "
         "that region). A run's closest state is the one of least max(axle distance / 5 in, "
         "largest angle error / 10 deg); max error is max |x - goal| over the state "
         "components (in and rad), the planner's end-point error, exact when <= 0.01. "
         "pathwarp: deterministic, median wall time of 3 solves from the scenario's initial "
         "guess; its max error is the plan's end-point error. Command: `"
      << command << "`\n";
  return out.str();
}

}  // namespace
}  // namespace pathwarp

int main(int argc, char** argv) {
  using namespace pathwarp;
  int seeds = 3;
  double time_limit = 30;
  std::string output;
  std::string command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "pathwarp_ompl_comparison: " << a << " needs a value\n";
        std::exit(1);
      }
      return argv[++i];
    };
    if (a == "--seeds") {
      seeds = std::max(1, std::atoi(value().c_str()));
      command += " --seeds " + std::to_string(seeds);
    } else if (a == "--time-limit") {
      time_limit = std::atof(value().c_str());
      command += " --time-limit " + std::string(argv[i]);
    } else if (a == "--output") {
      output = value();
    } else {
      std::cerr << "usage: pathwarp_ompl_comparison [--seeds N] [--time-limit S] [--output "
                   "FILE.md]\n";
      return a == "--help" || a == "-h" ? 0 : 1;
    }
  }
  if (!(time_limit > 0)) {
    std::cerr << "pathwarp_ompl_comparison: --time-limit: expected a positive number\n";
    return 1;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);

  std::vector<Row> rows;
  for (const std::string problem : {"tt-dock-limits", "tt-dock-collision"}) {
    const std::string path = std::string(PATHWARP_SOURCE_DIR) + "/scenarios/" + problem + ".yaml";
    const Scenario s = LoadScenario(path);
    const TractorTrailerModel model(s.vehicle);
    Plan plan;
    rows.push_back(RunPathwarp(problem, path, 3, &plan));
    std::cerr << problem << ": pathwarp " << rows.back().note << "\n";
    // OMPL's control bounds: 1.5 x the largest inputs of our plan
    const Eigen::VectorXd u_max = 1.5 * plan.inputs.cwiseAbs().colwise().maxCoeff().transpose();
    for (const std::string planner : {"SST", "KPIECE1", "RRT"}) {
      rows.push_back(RunOmpl(problem, s, model, u_max, planner, seeds, time_limit));
    }
  }
  const std::string table = Table(rows, seeds, time_limit, command);
  std::cout << table;
  if (!output.empty()) {
    std::ofstream out(output);
    out << table;
    if (!out) {
      std::cerr << "pathwarp_ompl_comparison: cannot write " << output << "\n";
      return 3;
    }
  }
  return 0;
}
