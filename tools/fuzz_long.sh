#!/usr/bin/env bash
# The longer fuzz runs of docs/reliability.md: each named target (default:
# all six) for SECONDS, one at a time, niced, in the sanitizer build of
# tools/sanitize.sh (build-sanitize/, which must be built). New inputs go to
# build-sanitize/fuzz/<target>/corpus, crashes to build-sanitize/fuzz/<target>/,
# the log to build-sanitize/fuzz/<target>/long.log; the figures are printed.
# FUZZ_RUNS=N also stops each target after N executions (libFuzzer -runs);
# FUZZ_FLAGS adds libFuzzer flags, e.g. FUZZ_FLAGS=-purge_allocator_interval=10 (on
# virtual machines libFuzzer's once-a-second release of freed memory to the OS, with its
# TLB flushes and the page faults after it, took a third of fuzz_mesh_stl's time;
# docs/reliability.md).
#   tools/fuzz_long.sh 420 [scenario plan_json baseline_json mesh_ply mesh_stl mesh_obj]
#   FUZZ_RUNS=10200000 tools/fuzz_long.sh 9000 scenario
set -u
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
secs="${1:?usage: tools/fuzz_long.sh SECONDS [TARGET...]}"
shift
[ $# -gt 0 ] || set -- scenario plan_json baseline_json mesh_ply mesh_stl mesh_obj
# the options of tools/sanitize.sh
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$top/tools/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for t in "$@"; do
  work="$top/build-sanitize/fuzz/fuzz_$t"
  mkdir -p "$work/corpus"
  extra=()
  # as tests/fuzz/CMakeLists.txt: assimp's STL reader leaks (suppressed)
  [ "$t" = mesh_stl ] && extra=(-detect_leaks=0)
  [ -n "${FUZZ_RUNS:-}" ] && extra+=(-runs="$FUZZ_RUNS")
  # shellcheck disable=SC2206
  [ -n "${FUZZ_FLAGS:-}" ] && extra+=(${FUZZ_FLAGS})
  echo "== fuzz_$t from $(date -u +%H:%M:%S) UTC"
  nice -n 10 "$top/build-sanitize/bin/fuzz_$t" -max_total_time="$secs" -timeout=20 \
    -rss_limit_mb=2560 -max_len=4096 -print_final_stats=1 -artifact_prefix="$work/" \
    -dict="$top/tests/fuzz/$t.dict" "${extra[@]}" "$work/corpus" "$top/tests/fuzz/corpus/$t" \
    > "$work/long.log" 2>&1
  echo "== fuzz_$t exit $? at $(date -u +%H:%M:%S) UTC"
  grep -E "stat::number_of_executed_units|stat::average_exec_per_sec|ERROR|SUMMARY|Test unit written" \
    "$work/long.log"
done
