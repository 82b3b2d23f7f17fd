#!/usr/bin/env bash
# Submits a pathwarp validation to Slurm: a job array with one shard per task
# and the merge as a job that depends on all of them (afterok).
#   tools/slurm/submit_validation.sh PLAN SAMPLES SHARDS OUT [SEED] [-- SBATCH_ARGS...]
# Prints the array and merge job ids; the merged result is OUT/merged/validation.json
# (the same file a single `pathwarp validate PLAN --samples SAMPLES --seed SEED` writes).
# PATHWARP (default: build/bin/pathwarp of this checkout) names the binary; it and
# every path must be visible on the compute nodes.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ $# -lt 4 ]; then
  echo "usage: $0 PLAN SAMPLES SHARDS OUT [SEED] [-- SBATCH_ARGS...]" >&2
  exit 1
fi
plan="$(realpath "$1")" samples="$2" shards="$3" out="$4"
shift 4
seed=1
if [ $# -gt 0 ] && [ "$1" != "--" ]; then seed="$1"; shift; fi
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
pathwarp="$(realpath "${PATHWARP:-$here/../../build/bin/pathwarp}")"
mkdir -p "$out"
out="$(realpath "$out")"
array=$(sbatch --parsable "$@" --array="1-$shards" --output="$out/shard-%a.log" \
  "$here/validate_shard.sbatch" "$pathwarp" "$plan" "$samples" "$seed" "$shards" "$out")
array="${array%%;*}"
merge=$(sbatch --parsable "$@" --dependency="afterok:$array" --output="$out/merge.log" \
  "$here/merge.sbatch" "$pathwarp" "$shards" "$out")
merge="${merge%%;*}"
echo "array $array merge $merge"
