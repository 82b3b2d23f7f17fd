#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then configures, builds and
# runs tests/install/consumer against it with find_package(pathwarp
# COMPONENTS planner sim) and (COMPONENTS tools): a planner-only program, one
# that replays a plan through pathwarp::sim and one that plans a scenario file
# through pathwarp::tools. Then runs the installed pathwarp program and imports
# the installed Python module (when built).
# Usage: install_test.sh BUILD_DIR SOURCE_DIR [PYTHON PYTHON_INSTALL_DIR]
set -euo pipefail
build="$1"
src="$2"
python="${3:-}"
python_dir="${4:-}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in include/pathwarp/planner/plan_scenario.h include/pathwarp/sim/replay.h \
         include/pathwarp/tools/plan_io.h bin/pathwarp; do
  [ -e "$work/prefix/$f" ] || fail "not installed: $f"
done

cmake -S "$src/tests/install/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer/consumer"
"$work/consumer/consumer_sim"
"$work/consumer/consumer_tools" "$src/scenarios/car-parallel-park.yaml" "$work/tools/plan.json"
[ -s "$work/tools/plan.json" ] || fail "consumer_tools wrote no plan.json"

# the installed program
"$work/prefix/bin/pathwarp" plan "$src/scenarios/car-parallel-park.yaml" -o "$work/cli" > /dev/null
[ -s "$work/cli/plan.json" ] || fail "the installed pathwarp wrote no plan.json"

# the installed Python module, from its site-packages alone
if [ -n "$python" ]; then
  site="$work/prefix/$python_dir"
  [ -f "$site/pathwarp/__init__.py" ] || fail "Python module not installed in $site"
  (cd "$work" && PYTHONPATH="$site" "$python" -c "
import sys, pathwarp
assert pathwarp.__file__.startswith('$site'), pathwarp.__file__
p = pathwarp.plan(pathwarp.Scenario.load(sys.argv[1]))
print('python:', p.status, p.iterations)
sys.exit(0 if p.converged else 1)
" "$src/scenarios/car-parallel-park.yaml")
fi
echo "install_test: ok"
