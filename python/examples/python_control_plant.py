"""An fpiac controller driving a python-control system: the PID controller of
``graphs/demo_pid.ron`` (``pid_controller.ron`` beside this file, stepped by
fpiac) around the plant 4 / (s^2 + 0.8 s + 4), discretised by python-control
(zero-order hold, 10 ms) and simulated here one sample at a time. The same
loop written entirely in fpiac is ``graphs/demo_pid.ron``.

Run from the repository's root: ``python3 python/examples/python_control_plant.py``.
"""

from __future__ import annotations

from pathlib import Path

import control
import numpy as np

import fpiac

HERE = Path(__file__).resolve().parent
DT = 0.01


def reference(t: float) -> float:
    """The Pulse of graphs/demo_pid.ron: 1 from 1 s for 4 s in every 8 s."""
    return 1.0 if t >= 1.0 and (t - 1.0) % 8.0 < 4.0 else 0.0


def closed_loop(duration: float = 12.0):
    """Returns the time, the reference, the control and the plant's output."""
    plant = control.ss(control.c2d(control.tf([4.0], [1.0, 0.8, 4.0]), DT, method="zoh"))
    a, b, c, d = (np.asarray(m) for m in (plant.A, plant.B, plant.C, plant.D))
    assert not d.any()  # strictly proper: y(k) does not read u(k)
    pid = fpiac.load(HERE / "pid_controller.ron").build()
    x = np.zeros(a.shape[0])
    n = round(duration / DT)
    t, r, u, y = (np.empty(n) for _ in range(4))
    for k in range(n):
        t[k] = k * DT
        r[k] = reference(t[k])
        y[k] = (c @ x).item()
        u[k] = pid.step({"reference": r[k], "measured": y[k]})["u"][0]
        x = a @ x + b[:, 0] * u[k]
    return t, r, u, y


if __name__ == "__main__":
    t, r, u, y = closed_loop()
    ref = fpiac.load(HERE.parents[1] / "graphs" / "demo_pid.ron").run()
    print(f"{len(t)} samples; max |y - y(demo_pid.ron)| = {np.abs(y - ref['plant.y[0]']).max():.2e}, "
          f"max |u - u(demo_pid.ron)| = {np.abs(u - ref['pid.u[0]']).max():.2e}")
