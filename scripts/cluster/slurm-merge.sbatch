#!/bin/bash
# Merge every shard of the study (after the array job: sbatch --dependency=afterok:<array job id>).
# The merged statistics are exactly those of one single-machine run with the same seed.
#SBATCH --job-name=skyaero-dispersion-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=256M
#SBATCH --time=00:10:00
#SBATCH --output=skyaero-dispersion-merge-%j.log
set -euo pipefail

SKYAERO=${SKYAERO:-skyaero}
OUT_DIR=${OUT_DIR:-dispersion-results}

"$SKYAERO" dispersion merge "$OUT_DIR"/shard-*.runs.csv \
  -o "$OUT_DIR/study.xlsx" --json "$OUT_DIR/study.json"
