#!/usr/bin/env bash
# The measurements of docs/SWEEPS.md "Durable runs and sweeps": peak RSS of
# `fpiac run` against the simulated duration, of `fpiac sweep` against the grid
# size (first 10 s), the time from SIGTERM to exit, and the time to the first
# finished sweep row. Release build; a few minutes; writes docs/perf/durable_*.csv.
#   docs/perf/durable.sh [all|runs|sweeps|sigterm] [BINARY]
set -euo pipefail
cd "$(dirname "$0")/../.."
WHAT=${1:-all}
B=${2:-target/release/fpiac}
W=$(mktemp -d /tmp/fpiac-durable-measure.XXXXXX)
echo "load: $(uptime)"

ms_since() { echo $(( ($(date +%s%N) - $1) / 1000000 )); }

if [ "$WHAT" = all ] || [ "$WHAT" = runs ]; then
echo "graph,duration_s,log_every,rows,file_bytes,wall_s,peak_rss_kb" >docs/perf/durable_run.csv
run() { # graph duration every
    local t0 kb ms rows bytes
    t0=$(date +%s%N)
    kb=$(/usr/bin/time -f %M "$B" run "$1" --duration "$2" --log-every "$3" --out "$W/run" 2>&1 >/dev/null | tail -n 1)
    ms=$(ms_since "$t0")
    rows=$(($(wc -l <"$W/run/signals.csv") - 1))
    bytes=$(stat -c %s "$W/run/signals.csv")
    echo "$(basename "$1" .ron),$2,$3,$rows,$bytes,$(awk "BEGIN {print $ms / 1000}"),$kb" | tee -a docs/perf/durable_run.csv
    rm -rf "$W/run"
}
for d in 100 1000 10000 100000; do run tests/bad_inputs/long_run.ron $d 1; done
for d in 100 1000 10000; do run graphs/fig13_springs_affine.ron $d 1; done
run graphs/fig13_springs_affine.ron 100000 100
fi

if [ "$WHAT" = all ] || [ "$WHAT" = sweeps ]; then
# a sweep of N points of 10 s runs on 2 threads: after 10 s (or at its end),
# its peak RSS (VmHWM), the rows done, when the first row was journaled;
# then SIGTERM and the time to exit
echo "points,first_row_s,seconds,rows_done,peak_rss_kb,sigterm_to_exit_ms" >docs/perf/durable_sweep.csv
sweep() {
    local out=$W/sweep$1 start first="" kb rows to_exit sent secs
    rm -rf "$out"
    start=$(date +%s%N)
    "$B" sweep graphs/fig13_springs_affine.ron --grid "desired.a=1:7:$1" --duration 10 \
        --threads 2 --out "$out" >/dev/null 2>"$W/err" &
    local pid=$! j=$out/sweep.csv.journal
    kb=0
    while [ "$(ms_since "$start")" -lt 10000 ] && kill -0 "$pid" 2>/dev/null; do
        if [ -z "$first" ] && [ -f "$j" ] && [ "$(wc -l <"$j" 2>/dev/null || echo 0)" -ge 3 ]; then
            first=$(ms_since "$start")
        fi
        kb=$(awk -v k="$kb" '/VmHWM/ {print ($2 > k ? $2 : k)}' "/proc/$pid/status" 2>/dev/null || echo "$kb")
        sleep 0.02
    done
    secs=$(awk "BEGIN {print $(ms_since "$start") / 1000}")
    if kill -0 "$pid" 2>/dev/null; then
        rows=$(($(wc -l <"$j") - 2))
        sent=$(date +%s%N)
        kill -TERM "$pid"
        wait "$pid" || true
        to_exit=$(ms_since "$sent")
    else # finished within 10 s
        wait "$pid"
        rows=$(($(wc -l <"$out/sweep.csv") - 1))
        to_exit="(finished)"
    fi
    echo "$1,$(awk "BEGIN {print ${first:-0} / 1000}"),$secs,$rows,$kb,$to_exit" | tee -a docs/perf/durable_sweep.csv
}
for n in 1000 1000000 1000000000; do sweep $n; done
fi
if [ "$WHAT" = all ] || [ "$WHAT" = sigterm ]; then
# `fpiac run` of Fig. 13 for 1e9 s, SIGTERM after 3 s and 10 s: time to exit
# (the last flush, fsync and rename of the streamed log)
echo "after_s,exit_code,sigterm_to_exit_ms,peak_rss_kb,file_bytes" >docs/perf/durable_sigterm.csv
for wait in 3 10; do
    "$B" run graphs/fig13_springs_affine.ron --duration 1e9 --out "$W/rt" >/dev/null 2>&1 &
    pid=$!
    sleep "$wait"
    kb=$(awk '/VmHWM/ {print $2}' "/proc/$pid/status")
    sent=$(date +%s%N)
    kill -TERM "$pid"
    code=0
    wait "$pid" || code=$?
    echo "$wait,$code,$(ms_since "$sent"),$kb,$(stat -c %s "$W/rt/signals.csv")" | tee -a docs/perf/durable_sigterm.csv
    rm -rf "$W/rt"
done
fi
rm -rf "$W"
echo "load: $(uptime)"
