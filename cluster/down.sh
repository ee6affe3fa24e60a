#!/usr/bin/env bash
# Stops the daemons cluster/up.sh started, by their pid files.
set -euo pipefail
DIR=${FPIAC_SLURM_DIR:-/tmp/fpiac-slurm}
for d in slurmd slurmctld; do
    if [ -f "$DIR/$d.pid" ]; then
        kill "$(cat "$DIR/$d.pid")" 2>/dev/null || true
        rm -f "$DIR/$d.pid"
    fi
done
