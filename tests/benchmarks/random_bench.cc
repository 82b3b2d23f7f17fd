// The randomized benchmark (issue 10, item 7): problems from the generator
// (problem_generator.h) solved by pathwarp::PlanScenario, one at a time on
// one thread. A problem is solved when the planner converged and the exact
// dense check of its plan, run again here, finds no violation above the
// tolerance and no penetration at all (problem_solve.h).
//
// Usage: pathwarp_random_bench [--seed S] [--per-family N] [--family NAME]...
//                              [--output FILE.md] [--json FILE]
// Prints a Markdown table per family (problems, solved %, median and 95th
// percentile solve time, median iterations, the failures by kind) and the
// total; progress on stderr. Exit 0 after a complete run, 1 for bad
// arguments or an unwritable output, 3 when a generated problem was invalid
// (a generator bug).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench_stats.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/tools/allocator.h"
#include "pathwarp/tools/atomic_file.h"
#include "problem_generator.h"
#include "problem_solve.h"

namespace pathwarp::bench {
namespace {

struct Record {
  std::string family, name, verdict, message, seed, attempts;
  int index = 0, iterations = 0, search_expansions = 0;
  double search_ms = 0;
  double time_ms = 0, cpu_ms = 0, end_point_error = 0, max_violation = 0, max_penetration = 0,
         min_clearance_bound = 0;
  bool solved = false;
};

std::string Row(const std::string& label, const std::vector<const Record*>& rs) {
  std::vector<double> times, cpu, iterations;
  int solved = 0;
  std::map<std::string, int> failures;
  for (const Record* r : rs) {
    times.push_back(r->time_ms);
    cpu.push_back(r->cpu_ms);
    iterations.push_back(r->iterations);
    if (r->solved) {
      ++solved;
    } else {
      ++failures[r->verdict];
    }
  }
  std::string fail;
  for (const auto& [verdict, count] : failures) {
    fail += (fail.empty() ? "" : ", ") + verdict + " " + std::to_string(count);
  }
  const double share = rs.empty() ? NAN : 100.0 * solved / static_cast<double>(rs.size());
  std::ostringstream out;
  out << "| " << label << " | " << rs.size() << " | " << solved << " | " << Fmt(share, "%.1f")
      << " | " << Fmt(Median(times), "%.1f") << " | " << Fmt(Percentile(times, 0.95), "%.1f")
      << " | " << Fmt(Median(cpu), "%.1f") << " | " << Fmt(Percentile(cpu, 0.95), "%.1f") << " | "
      << Fmt(Median(iterations), "%.0f") << " | " << (fail.empty() ? "-" : fail) << " |\n";
  return out.str();
}

std::string Table(const std::vector<Record>& records, const std::vector<std::string>& families,
                  const std::string& command) {
  std::ostringstream out;
  out << "| family | problems | solved | solved % | median ms | 95th pct ms | median CPU ms | "
         "95th pct CPU ms | median iterations | not solved |\n";
  out << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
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
  out << "\nSolved: status converged, and the exact dense check (10 times the path points) "
         "finds max violation <= tolerance, zero penetration at its samples and a positive "
         "clearance bound between them (`DenseCheckResult::CollisionFree`). Times: wall and CPU "
         "time "
         "of `PlanScenario` (set-up, Newton, dense check, sampling) over all problems, solved or "
         "not, one problem at a time (95th percentile: nearest rank); CPU time is the measure on "
         "a shared machine. "
         "Not solved: `max_iterations`, `stalled`, `singular` (solver status; a dense-check "
         "violation after convergence ends as `stalled`), `penetration` (converged with "
         "overlap), `invalid` (rejected scenario: a generator bug). Command: `"
      << command << "`\n";
  return out.str();
}

nlohmann::json Json(const std::vector<Record>& records, uint64_t seed, int per_family) {
  nlohmann::json problems = nlohmann::json::array();
  for (const Record& r : records) {
    problems.push_back({{"family", r.family},
                        {"index", r.index},
                        {"name", r.name},
                        {"solved", r.solved},
                        {"verdict", r.verdict},
                        {"iterations", r.iterations},
                        {"time_ms", r.time_ms},
                        {"cpu_ms", r.cpu_ms},
                        {"end_point_error", r.end_point_error},
                        {"max_violation", r.max_violation},
                        {"max_penetration", r.max_penetration},
                        {"min_clearance_bound", r.min_clearance_bound},
                        {"seed", r.seed},
                        {"attempts", r.attempts},
                        {"search_ms", r.search_ms},
                        {"search_expansions", r.search_expansions},
                        {"message", r.message}});
  }
  return {{"seed", seed}, {"per_family", per_family}, {"problems", problems}};
}

int Usage(int code) {
  (code ? std::cerr : std::cout)
      << "usage: pathwarp_random_bench [--seed S] [--per-family N] [--family NAME]... "
         "[--output FILE.md] [--json FILE]\n";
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
  std::string output, json_path;
  std::string command = "pathwarp_random_bench";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return Usage(0);
    if (i + 1 >= argc) {
      std::cerr << "pathwarp_random_bench: " << a << ": expected a value after it\n";
      return Usage(1);
    }
    const std::string v = argv[++i];
    char* end = nullptr;
    if (a == "--seed") {
      seed = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || v[0] == '-') {
        std::cerr << "pathwarp_random_bench: --seed: expected a non-negative integer, got \"" << v
                  << "\"\n";
        return 1;
      }
      command += " --seed " + v;
    } else if (a == "--per-family") {
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < 1 || n > 100000) {
        std::cerr << "pathwarp_random_bench: --per-family: expected a positive integer, got \"" << v
                  << "\"\n";
        return 1;
      }
      per_family = static_cast<int>(n);
      command += " --per-family " + v;
    } else if (a == "--family") {
      const auto& known = ProblemFamilies();
      if (std::find(known.begin(), known.end(), v) == known.end()) {
        std::string list;
        for (const std::string& f : known) list += (list.empty() ? "" : ", ") + f;
        std::cerr << "pathwarp_random_bench: --family: expected one of " << list << ", got \"" << v
                  << "\"\n";
        return 1;
      }
      families.push_back(v);
      command += " --family " + v;
    } else if (a == "--output") {
      output = v;
    } else if (a == "--json") {
      json_path = v;
    } else {
      std::cerr << "pathwarp_random_bench: unknown option " << a << "\n";
      return Usage(1);
    }
  }
  if (families.empty()) families = ProblemFamilies();

  std::vector<Record> records;
  int invalid = 0;
  for (const std::string& family : families) {
    for (int i = 0; i < per_family; ++i) {
      GeneratedProblem p;
      try {
        p = GenerateProblem(seed, family, i);
      } catch (const std::exception& e) {
        std::cerr << "pathwarp_random_bench: " << e.what() << "\n";
        return 3;
      }
      const SolveOutcome o = SolveProblem(p.scenario);
      Record r;
      r.family = family;
      r.index = i;
      r.name = p.scenario.name;
      r.verdict = o.verdict;
      r.solved = o.solved;
      r.time_ms = o.time_ms;
      r.cpu_ms = o.cpu_ms;
      if (!o.invalid.empty()) {
        ++invalid;
        r.message = o.invalid;
        std::cerr << "pathwarp_random_bench: " << r.name
                  << ": invalid scenario (generator bug): " << o.invalid << "\n";
      } else {
        r.iterations = o.plan.summary.iterations;
        r.end_point_error = o.plan.summary.end_point_error;
        r.max_violation = o.dense.max_violation;
        r.max_penetration = o.dense.max_penetration;
        r.min_clearance_bound =
            std::isfinite(o.dense.min_clearance_bound) ? o.dense.min_clearance_bound : 0.0;
        r.message = o.plan.summary.message;
        r.seed = o.plan.seed;
        r.search_ms = o.plan.search.time_ms;
        r.search_expansions = o.plan.search.expansions;
        for (const pathwarp::SeedAttempt& a : o.plan.attempts) {
          r.attempts += (r.attempts.empty() ? "" : "; ") + a.seed + " " +
                        pathwarp::SolverStatusName(a.status) + " " + Fmt(a.time_ms, "%.0f") + " ms";
        }
      }
      std::cerr << r.name << ": " << r.verdict << ", " << r.iterations << " iterations, "
                << Fmt(r.time_ms, "%.1f") << " ms (CPU " << Fmt(r.cpu_ms, "%.1f") << "), end error "
                << Fmt(r.end_point_error, "%.3g") << ", dense violation "
                << Fmt(r.max_violation, "%.3g")
                << (o.dense.worst.empty() ? "" : " (" + o.dense.worst + ")") << ", seed " << r.seed
                << ", search " << Fmt(r.search_ms, "%.0f") << " ms / " << r.search_expansions
                << " expansions [" << r.attempts << "]\n";
      records.push_back(std::move(r));
    }
  }

  const std::string table = Table(records, families, command);
  std::cout << table;
  try {
    if (!output.empty()) pathwarp::WriteFileAtomically(output, table);
    if (!json_path.empty()) {
      pathwarp::WriteFileAtomically(json_path, Json(records, seed, per_family).dump(2) + "\n");
    }
  } catch (const std::exception& e) {
    std::cerr << "pathwarp_random_bench: " << e.what() << "\n";
    return 1;
  }
  if (invalid > 0) {
    std::cerr << "pathwarp_random_bench: " << invalid << " generated problems were invalid\n";
    return 3;
  }
  return 0;
}
