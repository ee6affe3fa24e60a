"""A python-control system in the loop: the PID controller of
graphs/demo_pid.ron stepped from Python around the plant discretised by
python-control (python/examples/python_control_plant.py) gives the signals
of the loop written in fpiac (the CLI's run of graphs/demo_pid.ron)."""

from __future__ import annotations

import sys

import numpy as np

from conftest import ROOT, read_csv, run_cli

sys.path.insert(0, str(ROOT / "python" / "examples"))
from python_control_plant import closed_loop  # noqa: E402


def test_python_control_plant_matches_the_fpiac_loop(cli, tmp_path):
    p = run_cli(cli, ["run", str(ROOT / "graphs" / "demo_pid.ron"), "--out", str(tmp_path)])
    assert p.returncode == 0, p.stderr
    header, values = read_csv(tmp_path / "signals.csv")
    ref = {n: values[:, j] for j, n in enumerate(header)}
    t, r, u, y = closed_loop(duration=12.0)
    assert len(t) == len(ref["t"]) == 1200
    assert np.array_equal(r, ref["reference.y[0]"])
    # two realisations of the same zero-order-hold plant: equal to rounding
    assert np.abs(y - ref["plant.y[0]"]).max() <= 1e-12
    assert np.abs(u - ref["pid.u[0]"]).max() <= 1e-12
    assert np.abs(u).max() == 2.0  # the saturation is reached: the loop is not trivial
