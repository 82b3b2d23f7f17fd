#!/usr/bin/env bash
# The main job on the default scenario (the paper's tractor-trailer docking
# with steering, jackknife and collision constraints): plan, figures, replay
# in MuJoCo with the tracking controller, video. Everything goes to out/demo/.
# Usage: tools/demo.sh [SCENARIO.yaml]
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$top/tools/setup.sh"
cd "$top"
scenario="${1:-scenarios/tt-dock-collision.yaml}"
out="out/demo"
pw="build/bin/pathwarp"

echo "== plan: $scenario"
"$pw" plan "$scenario" -o "$out" --figures
echo "== replay in MuJoCo (tracking controller) and render the video"
status=0
"$pw" replay "$out/plan.json" -o "$out" --video "$out/replay.mp4" || status=$?
echo
echo "demo outputs in $top/$out:"
echo "  plan.json, plan.csv        the plan (coefficients, states, inputs, solver history)"
echo "  path.png/svg, angles.png/svg  top view and angle plots"
echo "  report.json                the replay's measurements and checks"
echo "  replay.mp4, replay_final.png  the video of the replay and its last frame"
exit "$status"
