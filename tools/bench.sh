#!/usr/bin/env bash
# Runs the benchmarks (build/bin/pathwarp_bench, Google Benchmark, with
# repetitions) and the OMPL peer comparison (build/bin/pathwarp_ompl_comparison),
# and rewrites the measured tables in docs/performance.md between
# <!-- bench:begin --> / <!-- bench:end --> and <!-- ompl:begin --> / <!-- ompl:end -->.
# The randomized benchmark (build/bin/pathwarp_random_bench: generated problems, see
# tests/benchmarks/problem_generator.h) goes between <!-- random:begin --> / <!-- random:end -->.
#
#   tools/bench.sh            full run: 5 repetitions; OMPL 3 seeds x 30 s per planner (~10 min)
#                             and the randomized benchmark (34 problems per family)
#   tools/bench.sh --quick    1 repetition; OMPL 1 seed x 2 s; 2 random problems per family
#                             (checks the script, not for the doc)
#   tools/bench.sh --random   only the randomized benchmark (its block alone is rewritten)
#
# Environment: PATHWARP_BENCH_REPETITIONS, PATHWARP_OMPL_SEEDS, PATHWARP_OMPL_TIME_LIMIT
# override the above; PATHWARP_RANDOM_PER_FAMILY and PATHWARP_RANDOM_SEED those of the random
# benchmark; PATHWARP_BUILD_DIR=DIR uses an already configured build folder instead
# of running tools/setup.sh (which builds build/).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$top"

repetitions=5 seeds=3 time_limit=30 quick=0
random_per_family=34 random_only=0
if [ "${1:-}" = "--quick" ]; then
  repetitions=1 seeds=1 time_limit=2 quick=1
  random_per_family=2
elif [ "${1:-}" = "--random" ]; then
  random_only=1
elif [ $# -gt 0 ]; then
  echo "usage: tools/bench.sh [--quick | --random]" >&2
  exit 1
fi
random_per_family="${PATHWARP_RANDOM_PER_FAMILY:-$random_per_family}"
random_seed="${PATHWARP_RANDOM_SEED:-1}"
repetitions="${PATHWARP_BENCH_REPETITIONS:-$repetitions}"
seeds="${PATHWARP_OMPL_SEEDS:-$seeds}"
time_limit="${PATHWARP_OMPL_TIME_LIMIT:-$time_limit}"

# the packages only the comparison needs (the main build does not use OMPL),
# installed by tools/setup.sh
export PATHWARP_EXTRA_PACKAGES="libompl-dev python3"

# build with the comparison on (setup.sh configures only a new build/, so the
# option is also set on an existing one)
build="${PATHWARP_BUILD_DIR:-}"
if [ -z "$build" ]; then
  build=build
  PATHWARP_CMAKE_ARGS="${PATHWARP_CMAKE_ARGS:-} -DPATHWARP_BUILD_OMPL_COMPARISON=ON" tools/setup.sh
fi
cmake -S . -B "$build" -DPATHWARP_BUILD_OMPL_COMPARISON=ON >/dev/null
if [ "$random_only" = 1 ]; then
  cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target pathwarp_random_bench
else
  cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target pathwarp_bench \
    pathwarp_ompl_comparison pathwarp_random_bench
fi

out=out/bench
mkdir -p "$out"
bench_cmd=("$build/bin/pathwarp_bench" --benchmark_repetitions="$repetitions"
  --benchmark_report_aggregates_only=true)
ompl_cmd=("$build/bin/pathwarp_ompl_comparison" --seeds "$seeds" --time-limit "$time_limit")

random_cmd=("$build/bin/pathwarp_random_bench" --seed "$random_seed" --per-family "$random_per_family")

if [ "$random_only" = 0 ]; then
  echo "bench: ${bench_cmd[*]}" >&2
  "${bench_cmd[@]}" --benchmark_out="$out/bench.json" --benchmark_out_format=json
  echo "bench: ${ompl_cmd[*]}" >&2
  "${ompl_cmd[@]}" --output "$out/ompl.md"
fi
echo "bench: ${random_cmd[*]}" >&2
"${random_cmd[@]}" --output "$out/random.md" --json "$out/random.json"

# the tables, between the markers of docs/performance.md
cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//' || true)"
BENCH_JSON="$out/bench.json" OMPL_MD="$out/ompl.md" CPU="${cpu:-unknown}" \
CORES="$(nproc 2>/dev/null || echo '?')" DATE="$(date -u '+%Y-%m-%d %H:%M UTC')" \
BENCH_CMD="${bench_cmd[*]}" QUICK="$quick" RANDOM_MD="$out/random.md" RANDOM_ONLY="$random_only" \
COMMIT="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet HEAD -- planner 2>/dev/null || echo ' (planner/ modified)')" \
python3 - <<'EOF'
import json, os, re

env = os.environ
doc = "docs/performance.md"
random_only = env["RANDOM_ONLY"] == "1"
stamp = (f"Machine: {env['CPU']}, {env['CORES']} cores; {env['DATE']}; commit {env['COMMIT']}."
         + (" Quick run (not for the record)." if env["QUICK"] == "1" else ""))
with open(env["RANDOM_MD"]) as f:
    random_block = [stamp, "", f.read().rstrip()]
if random_only:
    data = {"benchmarks": []}
else:
    with open(env["BENCH_JSON"]) as f:
        data = json.load(f)

standard = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
            "iterations", "real_time", "cpu_time", "time_unit", "aggregate_name",
            "aggregate_unit", "family_index", "per_family_instance_index", "error_occurred",
            "error_message", "label"}
rows = []
for b in data["benchmarks"]:
    if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
        continue
    name = b.get("run_name", b["name"])
    counters = ", ".join(f"{k} {v:.4g}" for k, v in b.items()
                         if k not in standard and isinstance(v, (int, float)))
    rows.append(f"| `{name}` | {b['real_time']:.4g} {b['time_unit']} | "
                f"{b['cpu_time']:.4g} {b['time_unit']} | {counters} |")

reps = max([b.get("repetitions", 1) for b in data["benchmarks"]] + [1])
bench = [f"Machine: {env['CPU']}, {env['CORES']} cores; {env['DATE']}."
         + (" Quick run (not for the record)." if env["QUICK"] == "1" else ""),
         f"Medians of {reps} repetitions (wall and CPU time per iteration). "
         f"Command: `{env['BENCH_CMD']}` (via `tools/bench.sh`).", "",
         "| benchmark | median wall | median CPU | counters |",
         "| --- | --- | --- | --- |"] + rows
with open(env["OMPL_MD"]) if not random_only else open(os.devnull) as f:
    ompl = [f"Machine: {env['CPU']}, {env['CORES']} cores; {env['DATE']}."
            + (" Quick run (not for the record)." if env["QUICK"] == "1" else ""), "",
            f.read().rstrip()]

def splice(text, tag, lines):
    begin, end = f"<!-- {tag}:begin -->", f"<!-- {tag}:end -->"
    block = begin + "\n" + "\n".join(lines) + "\n" + end
    if begin in text and end in text:
        pattern = re.escape(begin) + r".*?" + re.escape(end)
        return re.sub(pattern, lambda m: block, text, count=1, flags=re.S)
    return text.rstrip("\n") + "\n\n" + block + "\n"

text = open(doc).read() if os.path.exists(doc) else "# Performance\n"
if not random_only:
    text = splice(text, "bench", bench)
    text = splice(text, "ompl", ompl)
text = splice(text, "random", random_block)
tmp = doc + ".tmp"
with open(tmp, "w") as f:
    f.write(text)
os.replace(tmp, doc)
print(f"bench: wrote {doc}")
EOF
