#!/usr/bin/env bash
# Sets up and builds (tools/setup.sh), then runs the whole test suite through
# CTest. Extra arguments go to ctest (e.g. -L planner, -LE regression).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$top/tools/setup.sh"
cd "$top/build"
ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" --timeout 900 "$@"
