#!/usr/bin/env bash
# One task of a Slurm job array: shard $SLURM_ARRAY_TASK_ID of N of a sweep.
#
#   sbatch --array=0-3 cluster/sweep-array.sh OUT 4 GRAPH [fpiac sweep options]
#
# writes OUT/sweep-shard-I-of-4.csv. A task stopped by its time limit, by
# `scancel` or by pre-emption (SIGTERM) keeps its finished runs in
# OUT/sweep-shard-I-of-4.csv.journal; submit the same task again with
# RESUME=1 (`sbatch --array=I --export=ALL,RESUME=1 ...`) to continue it.
# `--requeue` (below) makes Slurm do so by itself after a pre-emption or a
# node failure: then SLURM_RESTART_COUNT > 0 and the task resumes.
# FPIAC names the binary (default: `fpiac` on PATH).
#SBATCH --job-name=fpiac-sweep
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
OUT=$1
N=$2
GRAPH=$3
shift 3
FPIAC=${FPIAC:-fpiac}
RESUME_FLAG=()
if [ "${RESUME:-0}" = 1 ] || [ "${SLURM_RESTART_COUNT:-0}" -gt 0 ]; then
    RESUME_FLAG=(--resume)
fi
exec "$FPIAC" sweep "$GRAPH" "$@" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$OUT" \
    --shard "$SLURM_ARRAY_TASK_ID/$N" "${RESUME_FLAG[@]}"
