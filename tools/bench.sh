#!/usr/bin/env bash
# Runs the benchmarks (build/bin/pathwarp_bench, Google Benchmark, with
# repetitions) and the OMPL peer comparison (build/bin/pathwarp_ompl_comparison),
# and rewrites the measured tables in docs/performance.md between
# <!-- bench:begin --> / <!-- bench:end --> and <!-- ompl:begin --> / <!-- ompl:end -->.
# The randomized benchmark (build/bin/pathwarp_random_bench: generated problems, see
# tests/benchmarks/problem_generator.h) goes between <!-- random:begin --> / <!-- random:end -->,
# OMPL on the same problems (build/bin/pathwarp_random_ompl) between <!-- random-ompl:begin --> /
# <!-- random-ompl:end -->.
#
#   tools/bench.sh            full run: 5 repetitions; OMPL 3 seeds x 30 s per planner (~10 min)
#                             and the randomized benchmark (34 problems per family), with
#                             OMPL on them (5 s per problem; ~15 min)
#   tools/bench.sh --quick    1 repetition; OMPL 1 seed x 2 s; 2 random problems per family,
#                             OMPL 1 s each (checks the script, not for the doc)
#   tools/bench.sh --random   only the randomized benchmark, pathwarp alone (its block alone
#                             is rewritten; ~2 min)
#   tools/bench.sh --random-ompl  only OMPL on the randomized benchmark (its block alone)
#
# Environment: PATHWARP_BENCH_REPETITIONS, PATHWARP_OMPL_SEEDS, PATHWARP_OMPL_TIME_LIMIT
# override the above; PATHWARP_RANDOM_PER_FAMILY, PATHWARP_RANDOM_SEED and
# PATHWARP_RANDOM_OMPL_TIME_LIMIT those of the random benchmark; PATHWARP_BUILD_DIR=DIR uses an already configured build folder instead
# of running tools/setup.sh (which builds build/).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$top"

repetitions=5 seeds=3 time_limit=30 quick=0
random_per_family=34 random_ompl_time_limit=5
# which parts run: the Google benchmarks and the OMPL comparison, the random
# benchmark, OMPL on the random problems
run_fixed=1 run_random=1 run_random_ompl=1
if [ "${1:-}" = "--quick" ]; then
  repetitions=1 seeds=1 time_limit=2 quick=1
  random_per_family=2 random_ompl_time_limit=1
elif [ "${1:-}" = "--random" ]; then
  run_fixed=0 run_random_ompl=0
elif [ "${1:-}" = "--random-ompl" ]; then
  run_fixed=0 run_random=0
elif [ $# -gt 0 ]; then
  echo "usage: tools/bench.sh [--quick | --random | --random-ompl]" >&2
  exit 1
fi
random_per_family="${PATHWARP_RANDOM_PER_FAMILY:-$random_per_family}"
random_seed="${PATHWARP_RANDOM_SEED:-1}"
random_ompl_time_limit="${PATHWARP_RANDOM_OMPL_TIME_LIMIT:-$random_ompl_time_limit}"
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
targets=()
[ "$run_fixed" = 1 ] && targets+=(pathwarp_bench pathwarp_ompl_comparison)
[ "$run_random" = 1 ] && targets+=(pathwarp_random_bench)
[ "$run_random_ompl" = 1 ] && targets+=(pathwarp_random_ompl)
cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" --target "${targets[@]}"

out=out/bench
mkdir -p "$out"
bench_cmd=("$build/bin/pathwarp_bench" --benchmark_repetitions="$repetitions"
  --benchmark_report_aggregates_only=true)
ompl_cmd=("$build/bin/pathwarp_ompl_comparison" --seeds "$seeds" --time-limit "$time_limit")

random_cmd=("$build/bin/pathwarp_random_bench" --seed "$random_seed" --per-family "$random_per_family")
random_ompl_cmd=("$build/bin/pathwarp_random_ompl" --seed "$random_seed"
  --per-family "$random_per_family" --time-limit "$random_ompl_time_limit")

if [ "$run_fixed" = 1 ]; then
  echo "bench: ${bench_cmd[*]}" >&2
  "${bench_cmd[@]}" --benchmark_out="$out/bench.json" --benchmark_out_format=json
  echo "bench: ${ompl_cmd[*]}" >&2
  "${ompl_cmd[@]}" --output "$out/ompl.md"
fi
if [ "$run_random" = 1 ]; then
  echo "bench: ${random_cmd[*]}" >&2
  "${random_cmd[@]}" --output "$out/random.md" --json "$out/random.json"
fi
if [ "$run_random_ompl" = 1 ]; then
  echo "bench: ${random_ompl_cmd[*]}" >&2
  "${random_ompl_cmd[@]}" --output "$out/random-ompl.md" --json "$out/random-ompl.json"
fi

# the tables, between the markers of docs/performance.md
cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//' || true)"
BENCH_JSON="$out/bench.json" OMPL_MD="$out/ompl.md" CPU="${cpu:-unknown}" \
CORES="$(nproc 2>/dev/null || echo '?')" DATE="$(date -u '+%Y-%m-%d %H:%M UTC')" \
BENCH_CMD="${bench_cmd[*]}" QUICK="$quick" RANDOM_MD="$out/random.md" RUN_FIXED="$run_fixed" \
RUN_RANDOM="$run_random" RUN_RANDOM_OMPL="$run_random_ompl" RANDOM_OMPL_MD="$out/random-ompl.md" \
COMMIT="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet HEAD -- planner 2>/dev/null || echo ' (planner/ modified)')" \
python3 - <<'EOF'
import json, os, re

env = os.environ
doc = "docs/performance.md"
run_fixed = env["RUN_FIXED"] == "1"
stamp = (f"Machine: {env['CPU']}, {env['CORES']} cores; {env['DATE']}; commit {env['COMMIT']}."
         + (" Quick run (not for the record)." if env["QUICK"] == "1" else ""))
blocks = {}
for tag, key, run in (("random", "RANDOM_MD", "RUN_RANDOM"),
                      ("random-ompl", "RANDOM_OMPL_MD", "RUN_RANDOM_OMPL")):
    if env[run] == "1":
        with open(env[key]) as f:
            blocks[tag] = [stamp, "", f.read().rstrip()]
if run_fixed:
    with open(env["BENCH_JSON"]) as f:
        data = json.load(f)
else:
    data = {"benchmarks": []}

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
with open(env["OMPL_MD"]) if run_fixed else open(os.devnull) as f:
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
if run_fixed:
    text = splice(text, "bench", bench)
    text = splice(text, "ompl", ompl)
for tag, lines in blocks.items():
    text = splice(text, tag, lines)
tmp = doc + ".tmp"
with open(tmp, "w") as f:
    f.write(text)
os.replace(tmp, doc)
print(f"bench: wrote {doc}")
EOF
