#!/bin/bash
# One shard of a skyaero dispersion study per Slurm array task. Submit the study and its merge:
#   jid=$(sbatch --parsable scripts/cluster/slurm-dispersion.sbatch)
#   sbatch --dependency=afterok:$jid scripts/cluster/slurm-merge.sbatch
# The shard count is the array size (--array=0-7 is 8 shards); keep RUNS, SEED, INPUT and
# UNCERTAINTIES the same for every task and for the merge. Results go to $OUT_DIR (shared disk).
#SBATCH --job-name=skyaero-dispersion
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --mem=256M
#SBATCH --time=00:30:00
#SBATCH --output=skyaero-dispersion-%A_%a.log
set -euo pipefail

SKYAERO=${SKYAERO:-skyaero}
INPUT=${INPUT:-samples/manual-single-stage.xlsx}
UNCERTAINTIES=${UNCERTAINTIES:-samples/manual-uncertainties.toml}
RUNS=${RUNS:-1000000}
SEED=${SEED:-1}
OUT_DIR=${OUT_DIR:-dispersion-results}
SHARDS=${SLURM_ARRAY_TASK_COUNT:?run as a Slurm job array (sbatch --array=0-N)}
K=${SLURM_ARRAY_TASK_ID:?run as a Slurm job array}

mkdir -p "$OUT_DIR"
"$SKYAERO" dispersion "$INPUT" --uncertainties "$UNCERTAINTIES" \
  --runs "$RUNS" --seed "$SEED" -j "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$K/$SHARDS" -o "$OUT_DIR/shard-$K.xlsx"
