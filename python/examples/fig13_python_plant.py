"""Fig. 13 with the plant written in Python: the FPIAC controller of
``graphs/controllers/fpiac_springs_affine.ron`` (a subsystem file: inputs
``nominal_q .. nominal_qddd``, ``q``, ``qdd``; output ``u``) stepped by fpiac,
driving the coupled non-linear springs (Eqs. 11-14, Table 3's exact
parameters) integrated here in plain Python with the explicit Euler step of
fpiac's ``Plant`` block.

Run from the repository's root: ``python3 python/examples/fig13_python_plant.py``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import fpiac

ROOT = Path(__file__).resolve().parents[2]
CONTROLLER = ROOT / "graphs" / "controllers" / "fpiac_springs_affine.ron"


def spring_force(k: float, b: float, rest: float, x: float, xd: float) -> float:
    """Eq. 11: linear when stretched, logarithmic when compressed, with damping."""
    elastic = -k * (x - rest) if x >= rest else -k * rest * math.log(x / rest)
    return elastic - b * xd


class CoupledSprings:
    """The plant of Fig. 13: diag(m1, m2) qdd + h(q, qd) = [Q1, 0], one explicit
    Euler step per cycle (q+ = q + dt qd, qd+ = qd + dt qdd), as fpiac's
    ``Plant`` does. Its outputs in a cycle are its state before the step:
    ``q``, ``qd`` and ``qdd`` (the acceleration of the previous step, 0 at first)."""

    def __init__(self, dt: float, l1=1.0, l2=1.5, m1=1.5, m2=2.0, k1=100.0, k2=200.0, b1=2.5, b2=3.0, g=9.81,
                 q0=(1.0, 2.5), qd0=(0.0, 0.0)):
        self.dt = dt
        self.p = dict(l1=l1, l2=l2, m1=m1, m2=m2, k1=k1, k2=k2, b1=b1, b2=b2, g=g)
        self.q = list(q0)
        self.qd = list(qd0)
        self.qdd = [0.0, 0.0]

    def step(self, u1: float) -> None:
        """Advances one cycle with the control force Q1 = ``u1``."""
        p, q, qd = self.p, self.q, self.qd
        x1, x2 = q[0], q[1] - q[0]
        if not (x1 > 0.0 and x2 > 0.0):
            raise ValueError(f"spring lengths {x1}, {x2} are not positive")
        f1 = spring_force(p["k1"], p["b1"], p["l1"], x1, qd[0])
        f2 = spring_force(p["k2"], p["b2"], p["l2"], x2, qd[1] - qd[0])
        h = [-p["m1"] * p["g"] - f1 + f2, -p["m2"] * p["g"] - f2]
        a = [(-h[0] + u1) / p["m1"], -h[1] / p["m2"]]
        self.q = [q[0] + self.dt * qd[0], q[1] + self.dt * qd[1]]
        self.qd = [qd[0] + self.dt * a[0], qd[1] + self.dt * a[1]]
        self.qdd = a


def _tanh_jet(u):
    th = math.tanh(u[0])
    s = 1.0 - th * th
    u1, u2, u3 = u[1], u[2], u[3]
    return [th, s * u1, s * u2 - 2.0 * th * s * u1 * u1,
            s * u3 - 6.0 * th * s * u1 * u2 + (4.0 * th * th * s - 2.0 * s * s) * u1 * u1 * u1]


def nominal(t: float, t_rise=3.0, a_o=0.5, a_i=2.0, omega=2.0, shift=2.5):
    """Eq. 18 (Table 4) and its first three derivatives: the nominal motion of q2."""
    inv = 1.0 / t_rise
    rise = _tanh_jet([t * inv, inv, 0.0, 0.0])
    s, c = math.sin(omega * t), math.cos(omega * t)
    inner = _tanh_jet([a_i * s, a_i * omega * c, -a_i * omega * omega * s, -a_i * omega * omega * omega * c])
    f, g = rise, [a_o * v for v in inner]
    q = [f[0] * g[0], f[1] * g[0] + f[0] * g[1], f[2] * g[0] + 2.0 * f[1] * g[1] + f[0] * g[2],
         f[3] * g[0] + 3.0 * f[2] * g[1] + 3.0 * f[1] * g[2] + f[0] * g[3]]
    q[0] += shift
    return q


def closed_loop(duration: float = 10.0, dt: float = 0.001):
    """Runs the loop; returns the controller's log (every inner signal, and the
    inputs given as ``q.value[i]``, ...) and the plant's q per cycle."""
    controller = fpiac.load(CONTROLLER).build(dt=dt, inputs={"q": (2, "position")})
    plant = CoupledSprings(dt)
    cycles = round(duration / dt)
    q = np.empty((cycles, 2))
    for k in range(cycles):
        n = nominal(k * dt)
        q[k] = plant.q
        out = controller.step({
            "nominal_q": n[0], "nominal_qd": n[1], "nominal_qdd": n[2], "nominal_qddd": n[3],
            "q": plant.q, "qdd": plant.qdd[0],
        })
        plant.step(out["u"][0])
    return controller.log, q


if __name__ == "__main__":
    log, q = closed_loop()
    error = log["nominal_q.value[0]"] - q[:, 1]
    late = log["t"] >= 3.0
    print(f"{len(q)} cycles; tracking error of q2 for t >= 3 s: RMS {np.sqrt(np.mean(error[late] ** 2)):.3e} m, "
          f"max {np.abs(error[late]).max():.3e} m; max |Q1| {np.abs(log['deformation.deformed[0]']).max():.1f} N")
