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

#include "bench_stats.h"
#include "ompl_vehicle.h"
#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/tools/allocator.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp {
namespace {

using bench::Fmt;
using bench::Median;

namespace ob = ompl::base;
namespace oc = ompl::control;
using Clock = std::chrono::steady_clock;
using ompl_vehicle::AxleProjection;
using ompl_vehicle::DockGoal;
using ompl_vehicle::Propagator;
using ompl_vehicle::VehicleSpace;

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
    ss.setStateValidityChecker(ompl_vehicle::ValidityChecker(si.get(), vs, s, model));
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
  TuneAllocator();  // as the pathwarp executables (pathwarp/tools/allocator.h)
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
