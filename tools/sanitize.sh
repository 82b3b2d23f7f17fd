#!/usr/bin/env bash
# The sanitizer and fuzzing build: everything compiled by clang with
# AddressSanitizer, UndefinedBehaviorSanitizer (any report fails) and
# libFuzzer's instrumentation into build-sanitize/ (RelWithDebInfo), then the
# tests run there: by default every label but regression, install and
# open-problem (a test of a known, documented problem: none at present),
# which includes `fuzz` (each fuzz target for a fixed number of inputs from
# a fixed seed, about 25 s each; tests/fuzz/CMakeLists.txt).
# Extra arguments go to ctest instead of the default label selection
# (e.g. -L fuzz, or -L planner). The Python module is not built here: a
# sanitized extension cannot load into Debian's unsanitized interpreter
# (undefined __ubsan_* symbols); its tests run in the normal build.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# clang and its runtime libraries (sanitizers, libFuzzer) only for this build
PATHWARP_EXTRA_PACKAGES="clang libclang-rt-14-dev ${PATHWARP_EXTRA_PACKAGES:-}" "$top/tools/setup.sh"

dir="$top/build-sanitize"
jobs="$(nproc 2>/dev/null || echo 2)"
if [ ! -f "$dir/CMakeCache.txt" ]; then
  cmake -S "$top" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ \
    -DPATHWARP_BUILD_FUZZERS=ON -DPATHWARP_BUILD_BENCHMARKS=OFF \
    -DPATHWARP_BUILD_PYTHON=OFF ${PATHWARP_CMAKE_ARGS:-}
fi
cmake --build "$dir" -j "$jobs"

# leaks in third-party libraries are not ours (tools/sanitizers/lsan.supp)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$top/tools/sanitizers/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
cd "$dir"
if [ $# -eq 0 ]; then set -- -LE 'regression|install|open-problem'; fi
ctest --output-on-failure -j "$jobs" --timeout 900 "$@"
