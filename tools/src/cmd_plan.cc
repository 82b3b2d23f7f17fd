// pathwarp plan SCENARIO.yaml [-o DIR] [--figures] [--optimize]
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/plan.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/solver.h"
#ifndef PATHWARP_FRONT_END
#include "pathwarp/tools/figures.h"
#endif
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/plan_io.h"

namespace pathwarp::cli {
namespace {

struct PlanOptions {
  std::string scenario;
  std::string output_dir;  // empty: out/<scenario name>/
  bool figures = false;
  bool optimize = false;  // planner.objective on (DefaultObjectiveWeights without weights)
};

int RunPlan(const PlanOptions& options) {
  Scenario scenario;
  std::function<void(Scenario*)> adjust;
  if (options.optimize) adjust = OptimizeAdjustment();
  const Plan plan = PlanScenarioFile(options.scenario, &scenario, adjust);

  // write the files
  const std::filesystem::path dir = options.output_dir.empty()
                                        ? std::filesystem::path("out") / scenario.name
                                        : std::filesystem::path(options.output_dir);
  const std::string json_path = (dir / "plan.json").string();
  const std::string csv_path = (dir / "plan.csv").string();
  WritePlanJson(plan, json_path);
  WritePlanCsv(plan, csv_path);

  // summary
  const SolverSummary& s = plan.summary;
  std::cout << scenario.name << ": " << SolverStatusName(s.status);
  if (!s.message.empty()) std::cout << " (" << s.message << ")";
  std::cout << "\n  " << s.iterations << (s.iterations == 1 ? " iteration, " : " iterations, ")
            << FormatNumber(s.solve_time_ms, "%.3g") << " ms; end-point error "
            << FormatNumber(s.end_point_error, "%.3g") << ", max violation "
            << FormatNumber(s.max_violation, "%.3g") << " (tolerance "
            << FormatNumber(scenario.planner.tolerance, "%.3g") << ", "
            << LengthUnitName(scenario.units) << " and rad)\n";
  if (!plan.seed.empty()) {
    std::cout << "  seed " << plan.seed;
    if (plan.search.ran) {
      std::cout << "; search " << (plan.search.found ? "found a path" : "found nothing") << " ("
                << plan.search.expansions << " nodes expanded, "
                << FormatNumber(plan.search.time_ms, "%.3g") << " ms)";
    }
    std::cout << "\n";
  }
  if (plan.optimization.ran) {
    const OptimizeSummary& o = plan.optimization;
    std::cout << "  optimized: cost " << FormatNumber(o.before.cost, "%.3g") << " -> "
              << FormatNumber(o.after.cost, "%.3g") << ", length "
              << FormatNumber(o.before.length, "%.3g") << " -> "
              << FormatNumber(o.after.length, "%.3g") << ", " << o.accepted << " of "
              << o.iterations << " steps in " << FormatNumber(o.time_ms, "%.3g") << " ms ("
              << o.message << ")";
    if (o.starts.size() > 1) {
      int descended = 0;
      for (const OptimizeStart& st : o.starts) descended += st.descended;
      std::cout << "; from " << (o.start == "feasible" ? "the feasibility-only plan" : o.start)
                << ", the cheapest of " << descended << " starts descended (of " << o.starts.size()
                << ")";
    }
    std::cout << "\n";
  }
  std::cout << "  wrote " << json_path << " and " << csv_path << "\n";

  if (options.figures) {
#ifdef PATHWARP_FRONT_END
    // the front end hands a plan with --figures to pathwarp-full (main.cc)
    throw std::logic_error("plan --figures reached the light front end");
#else
    WritePlanFigures(scenario, plan, dir.string());
#endif
    std::cout << "  wrote " << (dir / "path.png").string() << ", " << (dir / "angles.png").string()
              << " (and .svg)\n";
  }
  return s.status == SolverStatus::kConverged ? kExitSuccess : kExitInfeasible;
}

}  // namespace

Command AddPlanCommand(CLI::App& app) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* sub =
      app.add_subcommand("plan", "Plan a scenario; write DIR/plan.json and DIR/plan.csv");
  sub->add_option("scenario", options->scenario, "Scenario file (YAML)")->required();
  sub->add_option("-o,--output", options->output_dir,
                  "Output folder (default: out/<scenario name>/)");
  sub->add_flag("--figures", options->figures,
                "Also draw DIR/path.svg, path.png, angles.svg, angles.png");
  sub->add_flag("--optimize", options->optimize,
                "Once feasible, shorten and smooth the plan (planner.objective: the scenario's "
                "weights, or length 1, trailer_length 0.5, cusps 0.2, steering_effort 0.05 "
                "when it gives none; its time_budget and restarts)");
  return {sub, [options] { return RunPlan(*options); }};
}

}  // namespace pathwarp::cli
