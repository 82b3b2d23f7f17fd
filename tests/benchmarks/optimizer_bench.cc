// The optimization stage and the time schedule measured (issue 14, item 3):
// the randomized problems (problem_generator.h) and the shipped scenarios,
// each planned once with planner.objective on; the plan then holds both the
// feasibility-only plan it started from and the optimized one.
//
// For every converged plan:
//   length     the tractor's rear-axle path length of both plans, measured
//              here on 1001 RK4 points (not the optimizer's own sum), and the
//              global search's path length when the search ran
//   start      the optimization's start the plan descended from: "feasible"
//              (the feasibility-only plan) or "length-search-N"
//              (planner.objective.restarts, --restarts N; default 2)
//   bound      a lower bound on the length of any plan the optimizer may
//              reach (length_bound.h): the largest of the tractor's
//              Reeds-Shepp distance at the turning radius L / tan(phi) and,
//              with trailers, each trailer's motion over the speed factors
//              of its hitches ("by" names the argument; "tractor bound" is
//              the tractor's alone); obstacles only add constraints. The
//              envelope: the optimizer's (path_envelope.h, EnvelopeCaps):
//              each angle's scenario limit, else the larger of the vehicle's
//              physical range and the feasibility-only plan's peak; each at
//              least both plans' measured peaks (the limits hold only to
//              within the tolerance), so that the bound holds for both plans
//              and for any the descent could reach within that envelope.
//              "room" is 1 - bound / length before: the most any such plan
//              could shorten the feasibility-only one
//   duration   the optimized plan at the scenario's simulation.max_speed,
//              with one constant scale (peak driven-wheel speed at
//              max_speed) and with the time-optimal schedule under the same
//              max_speed, max_acceleration = max_speed / 1 s and
//              max_steering_rate = 1 rad/s (unless the scenario sets them)
//   reference  with --reference N: a near-optimal reference for the length,
//              the global search (hybrid_astar.h) at heuristic weight 1,
//              length costs only (forward and reverse alike, a small charge
//              per cusp), a finer lattice than the planner's (cells 0.15
//              widths, 120 headings, 7 steering values, primitives 0.3
//              widths), no analytic expansion (the first Reeds-Shepp shot
//              to reach the goal would end it), stopped after N expansions
//              (not a clock: the rows repeat on any machine). It solves an
//              easier problem than the planner: its steering may jump
//              between primitives and it ends within 0.25 widths and
//              0.1 rad of the goal. "reference change" is its path's length
//              against the feasibility-only plan's
//   feasible   the exact dense check (factor 10) of both plans: no
//              penetration, limits within the tolerance; with --replay
//              (randomized and shipped problems) also the MuJoCo replay of
//              the optimized plan under the schedule (and, to compare, of
//              the optimized and the feasibility-only plan under the
//              constant scale)
// Usage: pathwarp_optimizer_bench [--seed S] [--per-family N] [--budget SECONDS]
//                                 [--objective NAME=W,...] [--restarts N] [--scenarios DIR]
//                                 [--replay] [--reference EXPANSIONS]
//                                 [--output FILE.md] [--only NAME,...] [--figures DIR]
// (default objective: length=1,trailer_length=0.5,cusps=0.2,steering_effort=0.05;
// --only: just the randomized problems of these names, e.g. wall-003;
// --figures: each converged plan's path and angle figures, both plans drawn,
// in DIR/NAME/, as pathwarp plan --figures writes them)
// Prints a Markdown table per problem set and the medians; progress on stderr
// (each problem's name, then each optimization start and how it ended).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_stats.h"
#include "length_bound.h"
#include "pathwarp/planner/dense_check.h"
#include "pathwarp/planner/hybrid_astar.h"
#include "pathwarp/planner/plan_scenario.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/reference_trajectory.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/sim/wheel_commands.h"
#include "pathwarp/tools/allocator.h"
#include "pathwarp/tools/atomic_file.h"
#include "pathwarp/tools/figures.h"
#include "pathwarp/tools/scenario_loader.h"
#include "problem_generator.h"

namespace pathwarp::bench {
namespace {

struct Row {
  std::string name;
  std::string verdict;  // "solved", the solver status, "dense" (a plan failed the dense check)
  double length_before = 0, length_after = 0, search_length = NAN;
  double bound = NAN;          // lower bound on the length (see the top)
  std::string bound_by;        // which argument gave it
  double tractor_bound = NAN;  // the tractor's own Reeds-Shepp bound
  double cusps_before = 0, cusps_after = 0;
  double constant_s = 0, schedule_s = 0, feasible_constant_s = 0;
  double optimize_ms = 0;
  int accepted = 0;
  std::string stop;    // why the optimization stopped
  std::string start;   // the start the optimized plan descended from
  std::string replay;  // the replay's verdict (--replay)
  // the reference search (--reference): its path's length, NaN when it
  // found none (its progress message on stderr says why)
  double reference_length = NAN;
};

// the reference search's settings (see the top), stopped after `expansions`
HybridAStarOptions ReferenceSearchOptions(int expansions) {
  HybridAStarOptions o;
  o.cell_per_width = 0.15;
  o.heading_bins = 120;
  o.steering_values = 7;
  o.step_per_width = 0.3;
  o.reverse_cost = 1.0;
  o.switch_per_width = 0.2;
  o.steering_change_per_width = 0.02;
  o.steering_cost = 0;
  o.heuristic_weight = 1.0;
  o.goal_position_per_width = 0.25;
  o.goal_angle_tolerance = 0.1;
  o.expansion_interval = 0;
  o.max_expansions = expansions;
  o.time_limit_s = 1e6;  // the expansions end it
  return o;
}

bool DenseFeasible(const Scenario& s, const Eigen::MatrixXd& coefficients) {
  const DenseCheckResult d =
      DenseCheck(s, TractorTrailerModel(s.vehicle), StackedCoefficients(coefficients));
  return d.CollisionFree() && d.max_limit_excursion <= s.planner.tolerance;
}

// the schedule's limits of the benchmark where the scenario has none
void SetScheduleLimits(Scenario* s) {
  SimulationSettings& sim = s->simulation;
  if (!(sim.max_acceleration > 0)) sim.max_acceleration = sim.max_speed / 1.0;
  if (!(sim.max_steering_rate > 0)) sim.max_steering_rate = 1.0;
}

Row Measure(Scenario s, const ObjectiveSettings& objective, bool replay, int reference,
            const std::string& figures_dir) {
  Row row;
  row.name = s.name;
  if (!s.planner.objective.enabled()) s.planner.objective = objective;
  s.planner.objective.time_budget = objective.time_budget;
  s.planner.objective.restarts = objective.restarts;
  SetScheduleLimits(&s);
  const Plan plan = PlanScenario(s);
  if (plan.summary.status != SolverStatus::kConverged || !plan.optimization.ran) {
    row.verdict = SolverStatusName(plan.summary.status);
    return row;
  }
  row.accepted = plan.optimization.accepted;
  row.stop = plan.optimization.message;
  row.start = plan.optimization.start;
  // progress: every start of the stage, and how it ended
  for (const OptimizeStart& st : plan.optimization.starts) {
    std::cerr << "  " << st.start << ": " << st.message;
    if (st.descended)
      std::cerr << ", cost " << Fmt(st.cost, "%.4g") << ", " << st.accepted << " accepted";
    std::cerr << ", " << Fmt(st.time_ms, "%.0f") << " ms\n";
  }
  row.optimize_ms = plan.optimization.time_ms;
  row.cusps_before = plan.optimization.before.cusps;
  row.cusps_after = plan.optimization.after.cusps;
  if (plan.search.ran && plan.search.found) row.search_length = plan.search.length;
  const PathTrace before = TracePath(s, plan.feasible_coefficients);
  const PathTrace after = TracePath(s, plan.coefficients);
  row.length_before = before.length;
  row.length_after = after.length;
  // the envelope of the optimizer (EnvelopeCaps in path_envelope.h): each
  // angle's scenario limit, else the larger of the vehicle's physical range
  // (where it gives one) and the feasibility-only plan's peak; and at least
  // both plans' measured peaks, which the limits bind only to within the
  // tolerance
  double trailer_range = 0;
  for (const TrailerGeometry& t : s.vehicle.trailers)
    trailer_range = std::max(trailer_range, t.max_steering);
  const auto envelope = [](const std::optional<double>& limit, double range, double before_peak,
                           double after_peak) {
    return std::max({limit ? *limit : std::max(range, before_peak), before_peak, after_peak});
  };
  AngleEnvelope e;
  e.steering = envelope(s.limits.steering, s.vehicle.tractor.max_steering, before.peaks.steering,
                        after.peaks.steering);
  e.jackknife = envelope(s.limits.jackknife, 0, before.peaks.jackknife, after.peaks.jackknife);
  e.trailer_steering = envelope(s.limits.trailer_steering, trailer_range,
                                before.peaks.trailer_steering, after.peaks.trailer_steering);
  const LengthBound bound = PathLengthBound(s.vehicle, s.start, s.goal, e);
  row.bound = bound.length;
  row.bound_by = bound.by;
  row.tractor_bound = bound.tractor;
  const bool feasible =
      DenseFeasible(s, plan.feasible_coefficients) && DenseFeasible(s, plan.coefficients);
  row.verdict = feasible ? "solved" : "dense";
  if (reference > 0) {
    const HybridAStarResult r =
        HybridAStar(s, TractorTrailerModel(s.vehicle), ReferenceSearchOptions(reference)).Search();
    if (r.found) row.reference_length = r.length;
    std::cerr << "  reference search: " << r.message << "\n";
  }
  if (!figures_dir.empty())
    WritePlanFigures(s, plan, (std::filesystem::path(figures_dir) / s.name).string());

  const VehicleLayout layout = MakeVehicleLayout(s);
  const WheelCommandMap map(layout);
  const double mpu = layout.meters_per_unit;
  const Eigen::VectorXd x0 = StateToSi(s.start, mpu);
  const SimulationSettings& sim = s.simulation;
  row.constant_s = MakeReferenceTrajectory(map, x0, CoefficientsToSi(plan.coefficients, mpu),
                                           sim.max_speed, sim.timestep)
                       .duration;
  row.feasible_constant_s =
      MakeReferenceTrajectory(map, x0, CoefficientsToSi(plan.feasible_coefficients, mpu),
                              sim.max_speed, sim.timestep)
          .duration;
  row.schedule_s =
      MakeScenarioReference(map, x0, CoefficientsToSi(plan.coefficients, mpu), sim, sim.timestep)
          .duration;
  if (replay) {
    // the optimized plan under the schedule; for comparison the optimized
    // plan and the feasibility-only plan under the constant scale
    Scenario constant = s;
    constant.simulation.max_acceleration = 0;
    Plan feasible_plan = plan;
    feasible_plan.coefficients = plan.feasible_coefficients;
    feasible_plan.states = plan.feasible_states;
    row.replay = "schedule: " + Replay(s, plan).Verdict() +
                 "; constant: " + Replay(constant, plan).Verdict() +
                 "; feasibility-only, constant: " + Replay(constant, feasible_plan).Verdict();
  }
  return row;
}

std::string Table(const std::string& title, const std::vector<Row>& rows, bool replay,
                  bool reference) {
  std::ostringstream o;
  o << "### " << title << "\n\n";
  o << "| problem | verdict | search length | length before | after | change | bound | by | "
       "tractor bound | room | "
       "cusps before | after | start | steps | optimize ms | stopped | constant s | schedule s | "
       "change |"
    << (reference ? " reference | reference change |" : "") << (replay ? " replay |" : "") << "\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    << (reference ? "---|---|" : "") << (replay ? "---|" : "") << "\n";
  // the reference search's rows (solved, reference found): its change and
  // the optimized plan's on the same problems
  std::vector<double> reference_change, optimized_change;
  int optimized_shorter = 0, reference_fifth = 0;
  std::vector<double> length_change, duration_change, before, after, constant, schedule, room, gap;
  int solved = 0, replay_feasible = 0, little_room = 0;
  for (const Row& r : rows) {
    const bool ok = r.verdict == "solved";
    if (ok && r.replay.rfind("schedule: feasible; constant: feasible;", 0) == 0 &&
        r.replay.find("feasibility-only, constant: feasible") != std::string::npos)
      ++replay_feasible;
    o << "| " << r.name << " | " << r.verdict;
    if (r.length_before > 0) {
      const double lc = r.length_after / r.length_before - 1;
      const double dc = r.schedule_s / r.constant_s - 1;
      o << " | " << Fmt(r.search_length, "%.4g") << " | " << Fmt(r.length_before, "%.4g") << " | "
        << Fmt(r.length_after, "%.4g") << " | " << Fmt(100 * lc, "%+.1f %%") << " | "
        << Fmt(r.bound, "%.4g") << " | " << r.bound_by << " | " << Fmt(r.tractor_bound, "%.4g")
        << " | " << Fmt(100 * (1 - r.bound / r.length_before), "%.1f %%") << " | "
        << Fmt(r.cusps_before, "%.2f") << " | " << Fmt(r.cusps_after, "%.2f") << " | " << r.start
        << " | " << r.accepted << " | " << Fmt(r.optimize_ms, "%.0f") << " | " << r.stop << " | "
        << Fmt(r.constant_s, "%.2f") << " | " << Fmt(r.schedule_s, "%.2f") << " | "
        << Fmt(100 * dc, "%+.1f %%");
      if (ok) {
        ++solved;
        length_change.push_back(lc);
        room.push_back(1 - r.bound / r.length_before);
        if (room.back() < 0.2) ++little_room;
        gap.push_back(r.length_after / r.bound - 1);
        duration_change.push_back(dc);
        before.push_back(r.length_before);
        after.push_back(r.length_after);
        constant.push_back(r.constant_s);
        schedule.push_back(r.schedule_s);
      }
    } else {
      o << " | | | | | | | | | | | | | | | | | |";
    }
    if (reference) {
      const double rc = r.reference_length / r.length_before - 1;
      o << " | " << (std::isfinite(r.reference_length) ? Fmt(r.reference_length, "%.4g") : "none")
        << " | " << (r.length_before > 0 ? Fmt(100 * rc, "%+.1f %%") : "-");
      if (r.verdict == "solved" && std::isfinite(rc)) {
        reference_change.push_back(rc);
        optimized_change.push_back(r.length_after / r.length_before - 1);
        if (r.length_after <= r.reference_length) ++optimized_shorter;
        if (rc <= -0.2) ++reference_fifth;
      }
    }
    if (replay) o << " | " << r.replay;
    o << " |\n";
  }
  o << "\n"
    << solved << " of " << rows.size()
    << " converged with both plans passing the dense check. Medians over them: path length "
    << Fmt(Median(before), "%.4g") << " -> " << Fmt(Median(after), "%.4g")
    << " (median change per problem " << Fmt(100 * Median(length_change), "%+.1f %%")
    << "); the lower bound leaves room for at most " << Fmt(100 * Median(room), "%.1f %%")
    << " shorter (median per problem; less than 20 % on " << little_room << " of " << solved
    << "; the optimized plans "
    << "are a median " << Fmt(100 * Median(gap), "%.1f %%")
    << " above it); duration constant scale " << Fmt(Median(constant), "%.2f") << " s -> schedule "
    << Fmt(Median(schedule), "%.2f") << " s (median change per problem "
    << Fmt(100 * Median(duration_change), "%+.1f %%") << ")";
  if (reference) {
    o << "; the reference search found a path on " << reference_change.size() << " of " << solved
      << ": a median " << Fmt(100 * Median(reference_change), "%+.1f %%")
      << " per problem against the feasibility-only plan (20 % or more shorter on "
      << reference_fifth << "), the optimized plans "
      << Fmt(100 * Median(optimized_change), "%+.1f %%")
      << " on the same problems, and no longer than the reference on " << optimized_shorter;
  }
  if (replay) {
    o << "; in MuJoCo, " << replay_feasible << " of " << solved
      << " replay feasible in all three (the optimized plan under the schedule and at the constant "
         "scale, the feasibility-only plan at the constant scale)";
  }
  o << "\n\n";
  return o.str();
}

int Usage(int code) {
  (code ? std::cerr : std::cout)
      << "Usage: pathwarp_optimizer_bench [--seed S] [--per-family N] [--budget SECONDS]\n"
         "         [--objective NAME=W,...] [--restarts N] [--scenarios DIR] [--replay]\n"
         "         [--reference EXPANSIONS] [--output FILE.md] [--only NAME,...] [--figures DIR]\n"
         "The optimization stage and the time schedule on the randomized problems\n"
         "(--per-family per family, default 4; 0: none) and on the scenarios of DIR:\n"
         "a Markdown table per set on stdout (and in FILE.md), progress on stderr.\n"
         "  --budget      planner.objective.time_budget (default 2 s)\n"
         "  --objective   the weights (default length=1,trailer_length=0.5,cusps=0.2,\n"
         "                steering_effort=0.05; a scenario's own objective is kept)\n"
         "  --restarts    planner.objective.restarts (default 2)\n"
         "  --replay      also replay in MuJoCo (the optimized plan under the schedule\n"
         "                and at the constant scale, the feasibility-only plan)\n"
         "  --reference   a near-optimal reference search of that many expansions\n"
         "                (e.g. 4000000: minutes per trailer problem)\n"
         "  --only        just the randomized problems of these names\n"
         "  --figures     each plan's path and angle figures in DIR/NAME/\n";
  return code;
}

int Main(int argc, char** argv) {
  TuneAllocator();  // as the pathwarp executables (pathwarp/tools/allocator.h)
  uint64_t seed = 1;
  int per_family = 4;
  std::string scenarios_dir, output, only, figures_dir;
  bool replay = false;
  int reference = 0;  // --reference: the reference search's expansions (0: none)
  ObjectiveSettings objective = DefaultObjectiveWeights();
  int restarts = objective.restarts;
  objective.time_budget = 2;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return Usage(0);
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << ": expected a value\n";
        std::exit(1);
      }
      return argv[++i];
    };
    // the value as a number in [lo, hi] (an integer when `integer`), else exit 1
    auto number = [&](double lo, double hi, bool integer) {
      const std::string v = value();
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(x >= lo && x <= hi) || (integer && x != std::floor(x))) {
        std::cerr << a << ": expected " << (integer ? "an integer" : "a number") << " from " << lo
                  << " to " << hi << ", got \"" << v << "\"\n";
        std::exit(1);
      }
      return x;
    };
    if (a == "--seed") {
      seed = static_cast<uint64_t>(number(0, 1e15, true));
    } else if (a == "--per-family") {
      per_family = static_cast<int>(number(0, 100000, true));
    } else if (a == "--budget") {
      objective.time_budget = number(1e-3, 1e6, false);
    } else if (a == "--restarts") {
      restarts = static_cast<int>(number(0, kMaxObjectiveRestarts, true));
    } else if (a == "--objective") {
      // NAME=WEIGHT,...: replaces the default weights
      std::istringstream list(value());
      objective = ObjectiveSettings{0, 0, 0, 0, 0, 0, objective.time_budget};
      for (std::string item; std::getline(list, item, ',');) {
        const size_t eq = item.find('=');
        const std::string name = item.substr(0, eq);
        char* end = nullptr;
        const std::string text = eq == std::string::npos ? "1" : item.substr(eq + 1);
        const double w = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !(w >= 0 && w <= kMaxObjectiveWeight)) {
          std::cerr << "--objective: " << name << ": expected a weight from 0 to "
                    << kMaxObjectiveWeight << ", got \"" << text << "\"\n";
          return 1;
        }
        if (name == "length")
          objective.length = w;
        else if (name == "trailer_length")
          objective.trailer_length = w;
        else if (name == "cusps")
          objective.cusps = w;
        else if (name == "cusp_sharpness")
          objective.cusp_sharpness = w;
        else if (name == "steering_effort")
          objective.steering_effort = w;
        else if (name == "peak_steering_rate")
          objective.peak_steering_rate = w;
        else {
          std::cerr << "--objective: unknown term " << name << "\n";
          return 1;
        }
      }
    } else if (a == "--scenarios") {
      scenarios_dir = value();
    } else if (a == "--replay") {
      replay = true;
    } else if (a == "--reference") {
      reference = static_cast<int>(number(1, 1e9, true));
    } else if (a == "--output") {
      output = value();
    } else if (a == "--figures") {
      figures_dir = value();
    } else if (a == "--only") {
      only = "," + value() + ",";
    } else {
      std::cerr << "unknown argument " << a << "\n";
      return Usage(1);
    }
  }
  objective.restarts = restarts;
  std::ostringstream out;
  const ObjectiveSettings& w = objective;
  out << "Objective: length " << w.length << ", trailer_length " << w.trailer_length << ", cusps "
      << w.cusps << ", cusp_sharpness " << w.cusp_sharpness << ", steering_effort "
      << w.steering_effort << ", peak_steering_rate " << w.peak_steering_rate << ", time_budget "
      << objective.time_budget << " s, restarts " << objective.restarts
      << "; schedule: max_acceleration = max_speed / 1 s, "
      << "max_steering_rate 1 rad/s where the scenario sets none.\n\n";
  if (per_family > 0) {
    std::vector<Row> rows;
    for (const GeneratedProblem& p : GenerateProblems(seed, per_family)) {
      if (!only.empty() && only.find("," + p.scenario.name + ",") == std::string::npos) continue;
      std::cerr << p.scenario.name << "\n";
      rows.push_back(Measure(p.scenario, objective, replay, reference, figures_dir));
    }
    out << Table("Randomized problems (seed " + std::to_string(seed) + ", " +
                     std::to_string(per_family) + " per family)",
                 rows, replay, reference > 0);
  }
  if (!scenarios_dir.empty()) {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(scenarios_dir))
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::vector<Row> rows;
    for (const auto& f : files) {
      std::cerr << f.filename().string() << "\n";
      rows.push_back(Measure(LoadScenario(f.string()), objective, replay, reference, figures_dir));
    }
    out << Table("Shipped scenarios", rows, replay, reference > 0);
  }
  std::cout << out.str();
  if (!output.empty()) WriteFileAtomically(output, out.str());
  return 0;
}

}  // namespace
}  // namespace pathwarp::bench

int main(int argc, char** argv) { return pathwarp::bench::Main(argc, argv); }
