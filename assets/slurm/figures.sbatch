#!/bin/bash
# The paper's figures as a Slurm job array: each array task runs one shard of
# the ensemble; `granular-gas figures --merge` afterwards makes the figures.
# Submit from the folder that will hold the results:
#   sbatch assets/slurm/figures.sbatch
# Resubmit only missing shards (the merge names them), e.g. shards 3 and 7:
#   sbatch --array=3,7 assets/slurm/figures.sbatch
#
# Sizing, from measured runs (docs/cluster.md): one run needs < 10 MB of
# memory (N = 11025); the default budget is 422 runs, about 8 CPU-minutes in
# all, the longest single run (N = 11025, 50 s simulated) about 40 s. With 16
# shards each task does ~30 s of work; 15 minutes is a wide margin. For
# --full (about 56 000 runs, ~20 CPU-hours) use --array=0-199 and --time=02:00:00.
#SBATCH --job-name=granular-gas-figures
#SBATCH --array=0-15
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=100M
#SBATCH --time=00:15:00
#SBATCH --output=slurm-%A_%a.out

set -euo pipefail
# The number of shards: the size of the whole array, also when only some
# indices are resubmitted (so SLURM_ARRAY_TASK_COUNT cannot be used).
SHARDS=16
OUT=${GG_OUT:-results}
FLAGS=${GG_FLAGS:-}

srun granular-gas figures --out "$OUT" $FLAGS --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}"
