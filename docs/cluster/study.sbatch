#!/bin/bash
# A study as a Slurm job array: each array task runs one shard (`--shard auto` reads
# SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT).
#
#   mkdir -p logs && sbatch --array=1-16 docs/cluster/study.sbatch
#   # once every task is done (or: sbatch --dependency=afterok:<jobid> with the merge line):
#   npm run experiment -- merge results/big/shard-* --out results/big
#
# Every node needs the same checkout (the same physics version; merge checks study.json).
# A task that failed is simply submitted again (sbatch --array=7 …): same files, same merge.
#SBATCH --job-name=evomotion-study
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=logs/study-%A_%a.out
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
npm run --silent experiment -- --workers "${SLURM_CPUS_PER_TASK:-1}" --shard auto \
  --out "results/big/shard-${SLURM_ARRAY_TASK_ID}" --quiet
