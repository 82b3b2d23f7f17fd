#!/usr/bin/env bash
# The longer fuzz runs of docs/reliability.md: each named target (default:
# all six) for SECONDS, one at a time, niced, in the sanitizer build of
# tools/sanitize.sh (build-sanitize/, which must be built). New inputs go to
# build-sanitize/fuzz/<target>/corpus, crashes to build-sanitize/fuzz/<target>/,
# the log to build-sanitize/fuzz/<target>/long.log; the figures are printed.
# FUZZ_RUNS=N also stops each target after N executions (libFuzzer -runs);
# FUZZ_CHUNK=N runs each target as runs of at most N executions, one after
# the other on the same corpus, until SECONDS or FUZZ_RUNS in all (logs
# long.log, long-2.log, ...; the executions are summed): a run's memory grows
# with its executions (fuzz_scenario's by about 1 MB per thousand inputs,
# docs/reliability.md), and libFuzzer's RSS limit would end a long one with an
# out-of-memory report that is no finding;
# FUZZ_TAG=T names the logs long-T.log, long-T-2.log, ... (for two runs of one
# target side by side on its corpus); FUZZ_ASAN_OPTIONS adds AddressSanitizer
# options, e.g. malloc_context_size=5 (shorter allocation stacks in reports:
# the stack depot that keeps them grew fuzz_scenario's memory, and the
# unwinding took a fifth of its time; docs/reliability.md);
# FUZZ_FLAGS adds libFuzzer flags, e.g. FUZZ_FLAGS=-purge_allocator_interval=10 (on
# virtual machines libFuzzer's once-a-second release of freed memory to the OS, with its
# TLB flushes and the page faults after it, took a third of fuzz_mesh_stl's time;
# docs/reliability.md).
#   tools/fuzz_long.sh 420 [scenario plan_json baseline_json summary_json mesh_ply mesh_stl mesh_obj]
#   FUZZ_RUNS=10200000 FUZZ_CHUNK=1000000 tools/fuzz_long.sh 9000 scenario
set -u
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
secs="${1:?usage: tools/fuzz_long.sh SECONDS [TARGET...]}"
shift
[ $# -gt 0 ] || set -- scenario plan_json baseline_json summary_json mesh_ply mesh_stl mesh_obj
# the options of tools/sanitize.sh
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1${FUZZ_ASAN_OPTIONS:+:$FUZZ_ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$top/tools/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for t in "$@"; do
  work="$top/build-sanitize/fuzz/fuzz_$t"
  mkdir -p "$work/corpus"
  extra=()
  # shellcheck disable=SC2206
  [ -n "${FUZZ_FLAGS:-}" ] && extra+=(${FUZZ_FLAGS})
  start=$(date +%s)
  total=0
  run=0
  while :; do
    left=$((secs - ($(date +%s) - start)))
    [ "$left" -gt 0 ] || break
    runs=()
    if [ -n "${FUZZ_RUNS:-}" ]; then
      rest=$((FUZZ_RUNS - total))
      [ "$rest" -gt 0 ] || break
      runs=(-runs="$rest")
      [ -n "${FUZZ_CHUNK:-}" ] && [ "$FUZZ_CHUNK" -lt "$rest" ] && runs=(-runs="$FUZZ_CHUNK")
    elif [ -n "${FUZZ_CHUNK:-}" ]; then
      runs=(-runs="$FUZZ_CHUNK")
    fi
    run=$((run + 1))
    log="$work/long${FUZZ_TAG:+-$FUZZ_TAG}"
    [ "$run" -gt 1 ] && log="$log-$run"
    log="$log.log"
    echo "== fuzz_$t run $run from $(date -u +%H:%M:%S) UTC"
    nice -n 10 "$top/build-sanitize/bin/fuzz_$t" -max_total_time="$left" -timeout=20 \
      -rss_limit_mb=2560 -max_len=4096 -print_final_stats=1 -artifact_prefix="$work/" \
      -dict="$top/tests/fuzz/$t.dict" "${runs[@]}" "${extra[@]}" "$work/corpus" \
      "$top/tests/fuzz/corpus/$t" > "$log" 2>&1
    rc=$?
    executed=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$')
    total=$((total + ${executed:-0}))
    echo "== fuzz_$t run $run exit $rc at $(date -u +%H:%M:%S) UTC: ${executed:-?} executions, $total in all"
    grep -E "stat::average_exec_per_sec|stat::peak_rss_mb|ERROR|SUMMARY|Test unit written" "$log"
    [ "$rc" -eq 0 ] && [ -n "${FUZZ_CHUNK:-}" ] || break
  done
done
