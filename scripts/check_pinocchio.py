#!/usr/bin/env python3
"""Compares `fpiac dynamics` with Pinocchio on the robots under robots/.

For every robot and random state (q, qd), M(q) from pinocchio.crba (which
fills the upper triangle only: mirrored here) and h(q, qd) from
pinocchio.nonLinearEffects are compared with what `fpiac dynamics` prints.
The coordinates are matched by joint name (Pinocchio orders joints depth
first, fpiac in file order); a continuous joint of angle t has the two
coordinates (cos t, sin t) in Pinocchio. Each robot is also checked with its
masses scaled (fpiac's `mass_scale`, Pinocchio's inertias scaled likewise).

The error of a state is max|fpiac - pinocchio| / max|pinocchio|, for M and h
separately (a norm-wise relative error: entries that are zero in exact
arithmetic have no meaningful entry-wise one). The check passes when every
state's error is below the tolerance.

Usage: check_pinocchio.py FPIAC_BINARY [--states N] [--seed S] [--tol T]
Exit code 0 when all pass, 1 otherwise; the last line is the summary.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import pinocchio as pin

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROBOTS = ["ur5.urdf", "panda.urdf", "kinova.urdf", "xarm7.urdf", "z1.urdf"]
MASS_SCALE = 1.3


def fpiac_dynamics(binary, model_file, q, qd):
    fmt = lambda v: "[" + ", ".join(repr(float(x)) for x in v) + "]"
    out = subprocess.run(
        [binary, "dynamics", model_file, "--q", fmt(q), "--qd", fmt(qd)],
        capture_output=True,
        text=True,
    )
    if out.returncode != 0:
        raise RuntimeError(f"fpiac dynamics failed ({out.returncode}): {out.stderr}")
    return json.loads(out.stdout)


def pinocchio_state(model, joints, q, qd):
    """Pinocchio's configuration and velocity for fpiac's (q, qd)."""
    pq = pin.neutral(model)
    pv = np.zeros(model.nv)
    for name, angle, rate in zip(joints, q, qd):
        j = model.joints[model.getJointId(name)]
        if j.nq == 2:  # continuous: (cos, sin)
            pq[j.idx_q], pq[j.idx_q + 1] = math.cos(angle), math.sin(angle)
        else:
            pq[j.idx_q] = angle
        pv[j.idx_v] = rate
    return pq, pv


def pinocchio_dynamics(model, data, joints, q, qd):
    pq, pv = pinocchio_state(model, joints, q, qd)
    m = pin.crba(model, data, pq).copy()
    m = np.triu(m) + np.triu(m, 1).T
    h = pin.nonLinearEffects(model, data, pq, pv).copy()
    order = [model.joints[model.getJointId(n)].idx_v for n in joints]
    return m[np.ix_(order, order)], h[order]


def random_state(rng, model, joints):
    q, qd = [], []
    for name in joints:
        j = model.joints[model.getJointId(name)]
        lo = model.lowerPositionLimit[j.idx_q]
        hi = model.upperPositionLimit[j.idx_q]
        if j.nq == 2 or not (np.isfinite(lo) and np.isfinite(hi)) or hi - lo > 2 * math.pi:
            lo, hi = -math.pi, math.pi
        q.append(rng.uniform(lo, hi))
        qd.append(rng.uniform(-2.0, 2.0))
    return q, qd


def relative(a, b):
    scale = np.max(np.abs(b))
    return float(np.max(np.abs(np.asarray(a) - b)) / scale) if scale > 0 else float(np.max(np.abs(a)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("fpiac")
    ap.add_argument("--states", type=int, default=100)
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("--tol", type=float, default=1e-9)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    worst = {"M": 0.0, "h": 0.0}
    total, failures = 0, []
    with tempfile.TemporaryDirectory() as tmp:
        for robot in ROBOTS:
            path = os.path.join(ROOT, "robots", robot)
            exact = pin.buildModelFromUrdf(path)
            scaled = pin.buildModelFromUrdf(path)
            for i in range(1, scaled.njoints):
                y = scaled.inertias[i]
                scaled.inertias[i] = pin.Inertia(
                    y.mass * MASS_SCALE, y.lever.copy(), y.inertia * MASS_SCALE
                )
            for label, model, extra in [
                ("exact", exact, ""),
                (f"mass_scale {MASS_SCALE}", scaled, f", mass_scale: {MASS_SCALE}"),
            ]:
                model_file = os.path.join(tmp, f"{robot}.{len(extra)}.ron")
                with open(model_file, "w") as f:
                    f.write('{"Urdf": (file: %s%s)}\n' % (json.dumps(path), extra))
                data = model.createData()
                joints = None
                robot_worst = {"M": 0.0, "h": 0.0}
                for _ in range(args.states):
                    if joints is None:
                        joints = fpiac_dynamics(args.fpiac, model_file, [0.0] * model.nv, [0.0] * model.nv)["joints"]
                    q, qd = random_state(rng, model, joints)
                    got = fpiac_dynamics(args.fpiac, model_file, q, qd)
                    m, h = pinocchio_dynamics(model, data, joints, q, qd)
                    for key, want in [("M", m), ("h", h)]:
                        e = relative(np.array(got[key]), want)
                        robot_worst[key] = max(robot_worst[key], e)
                        if not e <= args.tol:
                            failures.append(f"{robot} ({label}) {key} at q={q} qd={qd}: {e:.3e}")
                    total += 1
                print(
                    f"{robot:12} {label:15} {len(joints)} joints, {args.states} states: "
                    f"max rel. error M {robot_worst['M']:.2e}, h {robot_worst['h']:.2e}"
                )
                for k in worst:
                    worst[k] = max(worst[k], robot_worst[k])
    for f in failures[:10]:
        print("FAIL", f)
    status = "ok" if not failures else f"FAILED ({len(failures)} comparisons)"
    print(
        f"pinocchio {pin.__version__} check: {len(ROBOTS)} robots, {total} states, "
        f"max relative error M {worst['M']:.2e}, h {worst['h']:.2e} (tolerance {args.tol:g}): {status}"
    )
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
