#!/usr/bin/env bash
# The merge of a validation's shards (after every array task succeeded).
# Arguments: PATHWARP SHARDS OUT
#SBATCH --job-name=pathwarp-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
pathwarp="$1" shards="$2" out="$3"
dirs=()
for i in $(seq 1 "$shards"); do dirs+=("$out/shard-$i"); done
# exit 2 (below validation.min_success) is a result, not a job failure
"$pathwarp" merge "${dirs[@]}" -o "$out/merged" || [ $? -eq 2 ]
