#!/usr/bin/env bash
# The Slurm test (run by .ci/run): on a real single-node Slurm cluster
# (cluster/up.sh), a 4-shard job array of a 200-point Fig. 13 grid and its
# dependent merge job give the sweep.csv of a local single-process sweep, byte
# for byte; then one array task is cancelled while it runs (scancel), submitted
# again with --resume, and the merge is compared again.
#
#   cluster/test.sh [FPIAC_BINARY]     (default: target/debug/fpiac, built here)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
if [ $# -ge 1 ]; then
    FPIAC=$(realpath "$1")
else
    cargo build --locked --quiet
    FPIAC=$ROOT/target/debug/fpiac
fi
export FPIAC
eval "$(cluster/up.sh)"
export SLURM_CONF
W=$(mktemp -d /tmp/fpiac-slurm-test.XXXXXX)
GRAPH=graphs/fig13_springs_affine.ron
GRID=(--grid desired.a=1:10:20 --grid deformation.lambda_a=0.1:1.0:10)

wait_job() { # wait until job $1 (and its array tasks) left the queue
    while squeue -h -j "$1" 2>/dev/null | grep -q .; do sleep 0.5; done
}
state() { # the final state of job or task $1
    scontrol -o show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' '
}

echo "== local single-process reference (200 runs, 10 s each)"
"$FPIAC" sweep $GRAPH "${GRID[@]}" --duration 10 --threads 1 --out "$W/local" >/dev/null

echo "== 4-shard array + dependent merge"
A=$(sbatch --parsable --array=0-3 --output="$W/array/slurm-%A_%a.out" \
    cluster/sweep-array.sh "$W/array" 4 $GRAPH "${GRID[@]}" --duration 10)
mkdir -p "$W/array"
M=$(sbatch --parsable --dependency=afterok:"$A" --output="$W/array/merge-%j.out" \
    cluster/merge.sh "$W/array" 4)
start=$(date +%s%N)
wait_job "$A"
wait_job "$M"
echo "array $A and merge $M: $(state "$M")in $(( ($(date +%s%N) - start) / 1000000 )) ms"
cmp "$W/local/sweep.csv" "$W/array/sweep.csv"
echo "merged sweep.csv == local sweep.csv ($(($(wc -l <"$W/array/sweep.csv") - 1)) rows)"

echo "== cancel one running task, resume it"
# longer runs (100 s simulated) so that the task is caught while it runs
"$FPIAC" sweep $GRAPH "${GRID[@]}" --duration 100 --threads 2 --out "$W/local100" >/dev/null
mkdir -p "$W/cancel"
B=$(sbatch --parsable --array=0-3 --output="$W/cancel/slurm-%A_%a.out" \
    cluster/sweep-array.sh "$W/cancel" 4 $GRAPH "${GRID[@]}" --duration 100)
J=$W/cancel/sweep-shard-1-of-4.csv.journal
for _ in $(seq 1 600); do
    [ -f "$J" ] && [ "$(wc -l <"$J")" -ge 4 ] && break
    sleep 0.1
done
[ -f "$J" ] || { echo "error: task ${B}_1 wrote no journal" >&2; exit 1; }
scancel "${B}_1"
wait_job "$B"
echo "task ${B}_1: $(state "${B}_1")with $(($(wc -l <"$J") - 2)) of 50 runs in its journal"
if [ -f "$W/cancel/sweep-shard-1-of-4.csv" ]; then
    echo "error: the cancelled task finished before scancel reached it" >&2
    exit 1
fi
if cluster/merge.sh "$W/cancel" 4 2>/dev/null; then
    echo "error: the merge succeeded with a shard missing" >&2
    exit 1
fi
R=$(sbatch --parsable --array=1 --export=ALL,RESUME=1 --output="$W/cancel/slurm-%A_%a.out" \
    cluster/sweep-array.sh "$W/cancel" 4 $GRAPH "${GRID[@]}" --duration 100)
M2=$(sbatch --parsable --dependency=afterok:"$R" --output="$W/cancel/merge-%j.out" \
    cluster/merge.sh "$W/cancel" 4)
wait_job "$R"
wait_job "$M2"
grep -h "interrupted by" "$W"/cancel/slurm-"${B}"_1.out
grep -h "resuming:" "$W"/cancel/slurm-"${R}"_1.out
cmp "$W/local100/sweep.csv" "$W/cancel/sweep.csv"
echo "resumed and merged sweep.csv == local sweep.csv ($(($(wc -l <"$W/cancel/sweep.csv") - 1)) rows)"
rm -rf "$W"
echo "slurm test: ok"
