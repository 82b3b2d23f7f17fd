// OMPL side by side with pathwarp on the randomized benchmark's problems
// (problem_generator.h; issue 10, item 7). Every problem is solved by
// pathwarp::PlanScenario (counted as in pathwarp_random_bench: converged,
// dense check within tolerance, zero penetration) and by OMPL with a time
// limit:
//   - the car (car-parallel, car-perpendicular, the even wall problems): a
//     geometric planner (RRTConnect by default) on ompl::base::
//     ReedsSheppStateSpace with the turning radius of the steering limit
//     (wheelbase / tan(limit)); a state (x, y, heading of the rear axle) is
//     valid when pathwarp::CheckState finds no overlap of the exact body
//     rectangle with an obstacle, checked every 2 cm along each motion; the
//     goal is the exact goal pose (Reeds-Shepp connects to it exactly). The
//     Reeds-Shepp path steers in jumps, which pathwarp's model (steering is a
//     state, its rate the input) does not allow: OMPL solves an easier problem.
//   - the trailers (tt-dock, stt-dock, tt2-open, the odd wall problems): a
//     control-based planner (SST by default, or KPIECE1, RRT) with the
//     kinematics x' = f(x) u of pathwarp::TractorTrailerModel (RK4), the same
//     limits and collision check (ompl_vehicle.h); inputs bounded by
//     kSpeedBound (in per unit time) and kSteeringRateBound (rad per unit time),
//     control durations 1..20 steps of 0.01. Success: the loose goal region
//     (rear axle within 5 in, every angle within 10 deg; OMPL stops there);
//     reaching the exact one (max |x - goal| <= 0.01) is counted too.
// OMPL's time limit is wall time. For the car, the solution's length (the
// Reeds-Shepp distances between its states, scenario units; with RRTstar
// the best found within the time limit) goes to stderr and the JSON
// (ompl_length), a reference for the optimization's path lengths
// (docs/performance.md, issue 14).
//
// Usage: pathwarp_random_ompl [--seed S] [--per-family N] [--family NAME]...
//          [--time-limit S] [--geometric-planner RRTConnect|RRTstar]
//          [--control-planner SST|KPIECE1|RRT] [--output FILE.md] [--json FILE]
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/config.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench_stats.h"
#include "ompl_vehicle.h"
#include "pathwarp/tools/allocator.h"
#include "pathwarp/tools/atomic_file.h"
#include "problem_generator.h"
#include "problem_solve.h"

namespace pathwarp::bench {
namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

constexpr double kSpeedBound = 250;        // in per unit time (the shipped guesses: 150..250)
constexpr double kSteeringRateBound = 10;  // rad per unit time
constexpr double kMotionCheckStep = 0.02;  // m along Reeds-Shepp motions

struct Options {
  double time_limit = 2;
  std::string geometric = "RRTConnect";
  std::string control = "SST";
};

struct Record {
  std::string family, name, ompl_planner, pathwarp_verdict;
  int index = 0;
  bool pathwarp_solved = false;
  double pathwarp_cpu_ms = 0;
  bool ompl_solved = false;  // car: exact; trailers: loose region
  bool ompl_exact = false;
  double ompl_time_s = NAN;  // to the success above
  // car: the solution's length (Reeds-Shepp distances between its states,
  // scenario units; RRTstar: the best within the time limit)
  double ompl_length = NAN;
};

bool IsCar(const Scenario& s) { return s.vehicle.trailers.empty(); }

// the box around start, goal and obstacles, `margin` wider on every side
void Box(const Scenario& s, double margin, Eigen::Vector2d* lo, Eigen::Vector2d* hi) {
  *lo = s.start.head<2>().cwiseMin(s.goal.head<2>());
  *hi = s.start.head<2>().cwiseMax(s.goal.head<2>());
  for (const Polygon& p : s.obstacles) {
    for (const Eigen::Vector2d& v : p) {
      *lo = lo->cwiseMin(v);
      *hi = hi->cwiseMax(v);
    }
  }
  *lo -= Eigen::Vector2d::Constant(margin);
  *hi += Eigen::Vector2d::Constant(margin);
}

// the car on the Reeds-Shepp space
void RunGeometric(const Scenario& s, const Options& o, Record* r) {
  const TractorTrailerModel model(s.vehicle);
  const double radius = s.vehicle.tractor.wheelbase / std::tan(*s.limits.steering);
  auto space = std::make_shared<ob::ReedsSheppStateSpace>(radius);
  Eigen::Vector2d lo, hi;
  Box(s, 2 * s.vehicle.tractor.length, &lo, &hi);
  ob::RealVectorBounds bounds(2);
  for (int i = 0; i < 2; ++i) {
    bounds.setLow(i, lo[i]);
    bounds.setHigh(i, hi[i]);
  }
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  ss.setStateValidityChecker([&](const ob::State* st) {
    if (!si->satisfiesBounds(st)) return false;
    const auto* se2 = st->as<ob::SE2StateSpace::StateType>();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(model.num_states());
    x[0] = se2->getX();
    x[1] = se2->getY();
    x[model.heading_index(0)] = se2->getYaw();
    return CheckState(s, model, x).max_violation <= 0;
  });
  si->setStateValidityCheckingResolution(kMotionCheckStep / space->getMaximumExtent());
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(s.start[0], s.start[1]);
  start->setYaw(ompl_vehicle::WrapAngle(s.start[model.heading_index(0)]));
  goal->setXY(s.goal[0], s.goal[1]);
  goal->setYaw(ompl_vehicle::WrapAngle(s.goal[model.heading_index(0)]));
  ss.setStartAndGoalStates(start, goal, s.planner.tolerance);
  if (o.geometric == "RRTstar") {
    ss.setPlanner(std::make_shared<og::RRTstar>(si));
  } else {
    ss.setPlanner(std::make_shared<og::RRTConnect>(si));
  }
  r->ompl_planner = o.geometric + " (Reeds-Shepp)";
  const ob::PlannerStatus status = ss.solve(o.time_limit);
  r->ompl_exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  r->ompl_solved = r->ompl_exact;
  if (r->ompl_solved) {
    r->ompl_time_s = ss.getLastPlanComputationTime();
    r->ompl_length = ss.getSolutionPath().length();
  }
}

// the trailers with the control-based planners
void RunControl(const Scenario& s, const Options& o, Record* r) {
  const TractorTrailerModel model(s.vehicle);
  ompl_vehicle::VehicleSpace vs(s, model);
  vs.space()->registerDefaultProjection(std::make_shared<ompl_vehicle::AxleProjection>(vs.space()));
  const int m = model.num_inputs();
  auto cspace = std::make_shared<oc::RealVectorControlSpace>(vs.space(), m);
  ob::RealVectorBounds cb(m);
  for (int i = 0; i < m; ++i) {
    const double bound = i == 0 ? kSpeedBound : kSteeringRateBound;
    cb.setLow(i, -bound);
    cb.setHigh(i, bound);
  }
  cspace->setBounds(cb);
  oc::SimpleSetup ss(cspace);
  const oc::SpaceInformationPtr& si = ss.getSpaceInformation();
  si->setPropagationStepSize(0.01);
  si->setMinMaxControlDuration(1, 20);
  ss.setStateValidityChecker(ompl_vehicle::ValidityChecker(si.get(), vs, s, model));
  ss.setStatePropagator(std::make_shared<ompl_vehicle::Propagator>(si, vs, model));
  ob::ScopedState<> start(vs.space());
  vs.FromVector(s.start, start.get());
  ss.setStartState(start);
  auto goal = std::make_shared<ompl_vehicle::DockGoal>(si, vs, model, s.goal, s.planner.tolerance);
  ss.setGoal(goal);
  if (o.control == "KPIECE1") {
    ss.setPlanner(std::make_shared<oc::KPIECE1>(si));
  } else if (o.control == "RRT") {
    ss.setPlanner(std::make_shared<oc::RRT>(si));
  } else {
    ss.setPlanner(std::make_shared<oc::SST>(si));
  }
  r->ompl_planner = "control " + o.control;
  ss.setup();
  goal->Start();
  // stop at the time limit or once the loose region is reached
  const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(o.time_limit),
      ob::PlannerTerminationCondition([&] { return goal->record().time_to_loose >= 0; }));
  ss.solve(ptc);
  const ompl_vehicle::DockGoal::Record& rec = goal->record();
  r->ompl_solved = rec.time_to_loose >= 0;
  r->ompl_exact = rec.time_to_exact >= 0;
  if (r->ompl_solved) r->ompl_time_s = rec.time_to_loose;
}

std::string Percent(int k, size_t n) {
  return std::to_string(k) + "/" + std::to_string(n) + " (" +
         Fmt(n ? 100.0 * k / static_cast<double>(n) : NAN, "%.0f") + " %)";
}

std::string Row(const std::string& label, const std::vector<const Record*>& rs) {
  int pw = 0, om = 0, exact = 0;
  std::vector<double> pw_ms, om_s;
  std::vector<std::string> planners;
  for (const Record* r : rs) {
    pw_ms.push_back(r->pathwarp_cpu_ms);
    if (r->pathwarp_solved) ++pw;
    if (r->ompl_solved) {
      ++om;
      om_s.push_back(r->ompl_time_s);
    }
    if (r->ompl_exact) ++exact;
    if (std::find(planners.begin(), planners.end(), r->ompl_planner) == planners.end()) {
      planners.push_back(r->ompl_planner);
    }
  }
  std::string planner;
  for (const std::string& p : planners) planner += (planner.empty() ? "" : ", ") + p;
  std::ostringstream out;
  out << "| " << label << " | " << rs.size() << " | " << Percent(pw, rs.size()) << " | "
      << Fmt(Median(pw_ms), "%.0f") << " | " << planner << " | " << Percent(om, rs.size()) << " | "
      << Percent(exact, rs.size()) << " | " << Fmt(Median(om_s), "%.2f") << " |\n";
  return out.str();
}

std::string Table(const std::vector<Record>& records, const std::vector<std::string>& families,
                  const Options& o, const std::string& command) {
  std::ostringstream out;
  out << "| family | problems | pathwarp solved | pathwarp median CPU ms | OMPL planner | OMPL "
         "success | OMPL exact | OMPL median s to success |\n";
  out << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  std::vector<const Record*> all;
  for (const std::string& f : families) {
    std::vector<const Record*> rs;
    for (const Record& r : records) {
      if (r.family == f) rs.push_back(&r);
    }
    if (rs.empty()) continue;
    out << Row(f, rs);
    all.insert(all.end(), rs.begin(), rs.end());
  }
  out << Row("**total**", all);
  out << "\nOMPL " << OMPL_MAJOR_VERSION << "." << OMPL_MINOR_VERSION << "." << OMPL_PATCH_VERSION
      << ", " << Fmt(o.time_limit, "%g")
      << " s (wall) per problem. Car: geometric planner on the Reeds-Shepp space (turning "
         "radius of the steering limit, exact body rectangle checked every 2 cm), success = "
         "exact goal pose; its paths steer in jumps, which pathwarp's model does not allow. "
         "Trailers: control-based planner with the same kinematics, limits and collision "
         "check, success = rear axle within 5 in and every angle within 10 deg of the goal "
         "(exact: max |x - goal| <= 0.01). pathwarp: solved as in the randomized benchmark "
         "(converged, dense check within tolerance, zero penetration), with the planner's "
         "default initial guess. Command: `"
      << command << "`\n";
  return out.str();
}

int Usage(int code) {
  (code ? std::cerr : std::cout)
      << "usage: pathwarp_random_ompl [--seed S] [--per-family N] [--family NAME]... "
         "[--time-limit S] [--geometric-planner RRTConnect|RRTstar] [--control-planner "
         "SST|KPIECE1|RRT] [--output FILE.md] [--json FILE]\n";
  return code;
}

}  // namespace
}  // namespace pathwarp::bench

int main(int argc, char** argv) {
  using namespace pathwarp::bench;
  pathwarp::TuneAllocator();  // as the pathwarp executables (pathwarp/tools/allocator.h)
  uint64_t seed = 1;
  int per_family = 34;
  std::vector<std::string> families;
  Options options;
  std::string output, json_path;
  std::string command = "pathwarp_random_ompl";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return Usage(0);
    if (i + 1 >= argc) {
      std::cerr << "pathwarp_random_ompl: " << a << ": expected a value after it\n";
      return Usage(1);
    }
    const std::string v = argv[++i];
    char* end = nullptr;
    auto bad = [&](const std::string& expected) {
      std::cerr << "pathwarp_random_ompl: " << a << ": expected " << expected << ", got \"" << v
                << "\"\n";
      return 1;
    };
    if (a == "--seed") {
      seed = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || v[0] == '-') return bad("a non-negative integer");
    } else if (a == "--per-family") {
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < 1 || n > 100000) return bad("a positive integer");
      per_family = static_cast<int>(n);
    } else if (a == "--family") {
      const auto& known = ProblemFamilies();
      if (std::find(known.begin(), known.end(), v) == known.end()) {
        std::string list;
        for (const std::string& f : known) list += (list.empty() ? "" : ", ") + f;
        return bad("one of " + list);
      }
      families.push_back(v);
    } else if (a == "--time-limit") {
      options.time_limit = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(options.time_limit > 0) ||
          !std::isfinite(options.time_limit)) {
        return bad("a positive number of seconds");
      }
    } else if (a == "--geometric-planner") {
      if (v != "RRTConnect" && v != "RRTstar") return bad("RRTConnect or RRTstar");
      options.geometric = v;
    } else if (a == "--control-planner") {
      if (v != "SST" && v != "KPIECE1" && v != "RRT") return bad("SST, KPIECE1 or RRT");
      options.control = v;
    } else if (a == "--output") {
      output = v;
      continue;
    } else if (a == "--json") {
      json_path = v;
      continue;
    } else {
      std::cerr << "pathwarp_random_ompl: unknown option " << a << "\n";
      return Usage(1);
    }
    command += " " + a + " " + v;
  }
  if (families.empty()) families = ProblemFamilies();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed + 1));

  std::vector<Record> records;
  for (const std::string& family : families) {
    for (int i = 0; i < per_family; ++i) {
      GeneratedProblem p;
      try {
        p = GenerateProblem(seed, family, i);
      } catch (const std::exception& e) {
        std::cerr << "pathwarp_random_ompl: " << e.what() << "\n";
        return 3;
      }
      const pathwarp::Scenario& s = p.scenario;
      Record r;
      r.family = family;
      r.index = i;
      r.name = s.name;
      const SolveOutcome pw = SolveProblem(s);
      if (!pw.invalid.empty()) {
        std::cerr << "pathwarp_random_ompl: " << s.name
                  << ": invalid scenario (generator bug): " << pw.invalid << "\n";
        return 3;
      }
      r.pathwarp_solved = pw.solved;
      r.pathwarp_verdict = pw.verdict;
      r.pathwarp_cpu_ms = pw.cpu_ms;
      if (IsCar(s)) {
        RunGeometric(s, options, &r);
      } else {
        RunControl(s, options, &r);
      }
      std::cerr << s.name << ": pathwarp " << pw.verdict << "; OMPL " << r.ompl_planner << " "
                << (r.ompl_solved ? "solved in " + Fmt(r.ompl_time_s, "%.2f") + " s" : "failed")
                << (r.ompl_exact ? " (exact)" : "")
                << (std::isfinite(r.ompl_length) ? ", length " + Fmt(r.ompl_length, "%.4g") : "")
                << "\n";
      records.push_back(std::move(r));
    }
  }

  const std::string table = Table(records, families, options, command);
  std::cout << table;
  try {
    if (!output.empty()) pathwarp::WriteFileAtomically(output, table);
    if (!json_path.empty()) {
      nlohmann::json problems = nlohmann::json::array();
      for (const Record& r : records) {
        problems.push_back(
            {{"family", r.family},
             {"index", r.index},
             {"name", r.name},
             {"pathwarp_solved", r.pathwarp_solved},
             {"pathwarp_verdict", r.pathwarp_verdict},
             {"pathwarp_cpu_ms", r.pathwarp_cpu_ms},
             {"ompl_planner", r.ompl_planner},
             {"ompl_solved", r.ompl_solved},
             {"ompl_exact", r.ompl_exact},
             {"ompl_time_s", std::isfinite(r.ompl_time_s) ? nlohmann::json(r.ompl_time_s)
                                                          : nlohmann::json(nullptr)},
             {"ompl_length", std::isfinite(r.ompl_length) ? nlohmann::json(r.ompl_length)
                                                          : nlohmann::json(nullptr)}});
      }
      const nlohmann::json doc = {{"seed", seed},
                                  {"per_family", per_family},
                                  {"time_limit_s", options.time_limit},
                                  {"problems", problems}};
      pathwarp::WriteFileAtomically(json_path, doc.dump(2) + "\n");
    }
  } catch (const std::exception& e) {
    std::cerr << "pathwarp_random_ompl: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
