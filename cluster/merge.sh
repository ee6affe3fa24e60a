#!/usr/bin/env bash
# The merge job after a sweep array (submit it with
# `sbatch --dependency=afterok:<array job id> cluster/merge.sh OUT N`):
# joins OUT/sweep-shard-*-of-N.csv into OUT/sweep.csv; extra arguments go to
# `fpiac sweep merge` (e.g. `--map desired.a,deformation.lambda_a`).
#SBATCH --job-name=fpiac-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
OUT=$1
N=$2
shift 2
FPIAC=${FPIAC:-fpiac}
SHARDS=()
for i in $(seq 0 $((N - 1))); do
    f=$OUT/sweep-shard-$i-of-$N.csv
    if [ ! -f "$f" ]; then
        echo "error: shard $i of $N is missing: $f (resume it with RESUME=1)" >&2
        exit 1
    fi
    SHARDS+=("$f")
done
exec "$FPIAC" sweep merge "${SHARDS[@]}" --out "$OUT/sweep.csv" "$@"
