#!/usr/bin/env bash
# One shard of a pathwarp validation, as one task of a Slurm job array
# (submit_validation.sh submits it with --array=1-SHARDS).
# Arguments: PATHWARP PLAN SAMPLES SEED SHARDS OUT
#SBATCH --job-name=pathwarp-validate
#SBATCH --cpus-per-task=1
set -euo pipefail
pathwarp="$1" plan="$2" samples="$3" seed="$4" shards="$5" out="$6"
i="${SLURM_ARRAY_TASK_ID:?not a Slurm array task}"
exec "$pathwarp" validate "$plan" --samples "$samples" --seed "$seed" \
  --shard "$i/$shards" -j "${SLURM_CPUS_PER_TASK:-1}" --no-figures -o "$out/shard-$i"
