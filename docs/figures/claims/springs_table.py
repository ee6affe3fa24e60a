#!/usr/bin/env python3
"""The numbers of the springs tables in docs/REPRODUCTION.md ("The open claims,
settled", "Figs. 26-30 with a measured jerk").

Run from the repository root after `cargo build --release`:

    python3 docs/figures/claims/springs_table.py

Each configuration is one `fpiac run` (signals written under /tmp); the script
prints, per configuration, the measures of the tables:
- jitter: mean |change per cycle| of a force for t >= 3 s (as `jitter` in
  tests/paper/claims.rs),
- ranges of the applied force after 3 s and in the first second,
- RMS tracking error (nominal.q[0] - plant.q[1]) for t >= 3 s,
- max |qd1| in the first second,
- end of the swinging of q1: the last t < 3 s at which plant.qdd[0] changes by
  more than 1 m/s^2 from one cycle to the next (as `swing_end`).
"""

import csv
import math
import subprocess
import sys
import tempfile

BINARY = "target/release/fpiac"
CONFIGS = [
    ("affine", "fig13_springs_affine"),
    ("complex exact jerk", "fig26_springs_complex"),
    ("complex measured jerk", "fig26_springs_complex_measured_jerk"),
    ("complex jerk difference", "fig26_springs_complex_measured_jerk_difference"),
]
LAMBDAS = ["0.05", "0.2", "0.9"]
SIGMAS = ["0.0", "1e-6"]


def run(graph, sigma, lambda_a, out):
    cmd = [BINARY, "run", f"graphs/{graph}.ron", "--set", f"noise.sigma={sigma}",
           "--set", f"deformation.lambda_a={lambda_a}", "--out", out]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        return None, done.stderr.strip().splitlines()[0]
    with open(f"{out}/signals.csv") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], [[float(v) for v in r] for r in rows[1:]]
    return {name: [r[i] for r in data] for i, name in enumerate(header)}, None


def window(c, name, t0, t1):
    return [v for t, v in zip(c["t"], c[name]) if t0 - 1e-9 <= t < t1 - 1e-9]


def jitter(c, name):
    v = window(c, name, 3.0, math.inf)
    return sum(abs(b - a) for a, b in zip(v, v[1:])) / (len(v) - 1)


def swing_end(c, name, threshold):
    v = window(c, name, 0.0, 3.0)
    t = c["t"]
    return max([t[k] for k in range(1, len(v)) if abs(v[k] - v[k - 1]) > threshold],
               default=0.0)


def main():
    tmp = tempfile.mkdtemp(prefix="springs_table_")
    for label, graph in CONFIGS:
        for sigma in SIGMAS:
            for lambda_a in LAMBDAS:
                c, fault = run(graph, sigma, lambda_a, f"{tmp}/{graph}_{sigma}_{lambda_a}")
                head = f"{label:24} sigma={sigma:5} lambda_a={lambda_a:4}"
                if c is None:
                    print(f"{head} stopped: {fault}")
                    continue
                f = "deformation.deformed[0]"
                rest = window(c, f, 3.0, math.inf)
                first = window(c, f, 0.0, 1.0)
                e = [a - b for a, b in zip(window(c, "nominal.q[0]", 3.0, math.inf),
                                           window(c, "plant.q[1]", 3.0, math.inf))]
                rms = math.sqrt(sum(x * x for x in e) / len(e))
                qd1 = max(abs(v) for v in window(c, "plant.qd[0]", 0.0, 1.0))
                print(f"{head} jitter applied {jitter(c, f):.3g} desired "
                      f"{jitter(c, 'desired.u[0]'):.3g} response {jitter(c, 'response.u[0]'):.3g}"
                      f" | applied after 3 s [{min(rest):.0f}, {max(rest):.0f}]"
                      f" | first second [{min(first):.0f}, {max(first):.0f}]"
                      f" | rms {rms:.3g} | max|qd1| first s {qd1:.3g}"
                      f" | swing ends {swing_end(c, 'plant.qdd[0]', 1.0):.3f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
