#!/usr/bin/env python3
"""Compares `fpiac dynamics` with Pinocchio on the robots under robots/.

For every robot and random state (q, qd) with a random reference velocity v
and acceleration a, `fpiac dynamics --regressor` is compared with Pinocchio:
M(q) with pinocchio.crba (which fills the upper triangle only: mirrored
here), h(q, qd) with nonLinearEffects, g(q) with computeGeneralizedGravity,
C(q, qd) with computeCoriolisMatrix, the regressor Y(q, qd, qd, a) with
computeJointTorqueRegressor(q, qd, a), theta with the models' inertias'
toDynamicParameters(), and Y(q, qd, v, a) theta with M a + C v + g from
Pinocchio. The coordinates are matched by joint name (Pinocchio orders
joints depth first, fpiac in file order); a continuous joint of angle t has
the two coordinates (cos t, sin t) in Pinocchio. The regressor's columns
are matched by body: fpiac names theta's components after the body's link
(LINK.m, ...), whose Pinocchio frame's parentJoint is the body's joint (the
links fixed to it merged into its inertia, as fpiac's loader merges them).
Each robot is also checked with its masses scaled (fpiac's `mass_scale`,
Pinocchio's inertias scaled likewise).

The error of a state is max|fpiac - pinocchio| / max|pinocchio|, for each
quantity separately (a norm-wise relative error: entries that are zero in
exact arithmetic have no meaningful entry-wise one). The check passes when
every state's error is below the tolerance.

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


KEYS = ["M", "h", "g", "C", "Y", "theta", "Y theta"]


def fpiac_dynamics(binary, model_file, q, qd, v=None, a=None):
    """`fpiac dynamics` at (q, qd); with --regressor when a is given (and
    --v when v is)."""
    fmt = lambda v: "[" + ", ".join(repr(float(x)) for x in v) + "]"
    args = [binary, "dynamics", model_file, "--q", fmt(q), "--qd", fmt(qd)]
    if a is not None:
        args += ["--regressor", "--a", fmt(a)]
        if v is not None:
            args += ["--v", fmt(v)]
    out = subprocess.run(args, capture_output=True, text=True)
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


def pinocchio_dynamics(model, data, joints, links, q, qd, v, a):
    """Pinocchio's M, h, g, C, Y(q, qd, qd, a), theta and M a + C v + g,
    in fpiac's order of coordinates (rows) and of bodies (links: theta's)."""
    pq, pv = pinocchio_state(model, joints, q, qd)
    order = [model.joints[model.getJointId(n)].idx_v for n in joints]
    inverse = np.argsort(order)  # Pinocchio's index -> fpiac's
    pvr, pa = np.asarray(v)[inverse], np.asarray(a)[inverse]
    m = pin.crba(model, data, pq).copy()
    m = np.triu(m) + np.triu(m, 1).T
    h = pin.nonLinearEffects(model, data, pq, pv).copy()
    g = pin.computeGeneralizedGravity(model, data, pq).copy()
    c = pin.computeCoriolisMatrix(model, data, pq, pv).copy()
    y = pin.computeJointTorqueRegressor(model, data, pq, pv, pa).copy()
    ids = [model.frames[model.getFrameId(link)].parentJoint for link in links]
    cols = [10 * (j - 1) + k for j in ids for k in range(10)]
    theta = np.concatenate([model.inertias[j].toDynamicParameters() for j in ids])
    tau = m @ pa + c @ pvr + g
    return {
        "M": m[np.ix_(order, order)],
        "h": h[order],
        "g": g[order],
        "C": c[np.ix_(order, order)],
        "Y": y[np.ix_(order, cols)],
        "theta": theta,
        "Y theta": tau[order],
    }


def random_state(rng, model, joints):
    """(q, qd, v, a): q within the joint limits, the rest uniform."""
    q, qd = [], []
    for name in joints:
        j = model.joints[model.getJointId(name)]
        lo = model.lowerPositionLimit[j.idx_q]
        hi = model.upperPositionLimit[j.idx_q]
        if j.nq == 2 or not (np.isfinite(lo) and np.isfinite(hi)) or hi - lo > 2 * math.pi:
            lo, hi = -math.pi, math.pi
        q.append(rng.uniform(lo, hi))
        qd.append(rng.uniform(-2.0, 2.0))
    v = list(rng.uniform(-2.0, 2.0, len(joints)))
    a = list(rng.uniform(-3.0, 3.0, len(joints)))
    return q, qd, v, a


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
    worst = {k: 0.0 for k in KEYS}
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
                zero = [0.0] * model.nv
                first = fpiac_dynamics(args.fpiac, model_file, zero, zero, a=zero)
                joints = first["joints"]
                links = [n.rsplit(".", 1)[0] for n in first["theta_names"][::10]]
                robot_worst = {k: 0.0 for k in KEYS}
                for _ in range(args.states):
                    q, qd, v, a = random_state(rng, model, joints)
                    got = fpiac_dynamics(args.fpiac, model_file, q, qd, a=a)
                    with_v = fpiac_dynamics(args.fpiac, model_file, q, qd, v=v, a=a)
                    got["Y theta"] = np.array(with_v["Y"]) @ np.array(with_v["theta"])
                    want = pinocchio_dynamics(model, data, joints, links, q, qd, v, a)
                    for key in KEYS:
                        e = relative(np.array(got[key]), want[key])
                        robot_worst[key] = max(robot_worst[key], e)
                        if not e <= args.tol:
                            failures.append(f"{robot} ({label}) {key} at q={q} qd={qd} v={v} a={a}: {e:.3e}")
                    total += 1
                errors = ", ".join(f"{k} {robot_worst[k]:.2e}" for k in KEYS)
                print(f"{robot:12} {label:15} {len(joints)} joints, {args.states} states: max rel. error {errors}")
                for k in worst:
                    worst[k] = max(worst[k], robot_worst[k])
    for f in failures[:10]:
        print("FAIL", f)
    status = "ok" if not failures else f"FAILED ({len(failures)} comparisons)"
    errors = ", ".join(f"{k} {worst[k]:.2e}" for k in KEYS)
    print(
        f"pinocchio {pin.__version__} check: {len(ROBOTS)} robots, {total} states, "
        f"max relative error {errors} (tolerance {args.tol:g}): {status}"
    )
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
