"""Step API: the Fig. 13 controller (a subsystem file) stepped from Python,
driving the coupled-springs plant written in plain Python
(python/examples/fig13_python_plant.py), gives Fig. 13's signals (the CLI's
run of graphs/fig13_springs_affine.ron) to 1e-12."""

from __future__ import annotations

import sys

import numpy as np
import pytest

import fpiac
from conftest import CONTROLLER, FIG13, ROOT, read_csv, run_cli

sys.path.insert(0, str(ROOT / "python" / "examples"))
from fig13_python_plant import closed_loop, nominal  # noqa: E402


@pytest.fixture(scope="module")
def fig13(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("fig13")
    p = run_cli(cli, ["run", str(FIG13), "--out", str(out)])
    assert p.returncode == 0, p.stderr
    header, values = read_csv(out / "signals.csv")
    return {n: values[:, j] for j, n in enumerate(header)}


def test_python_plant_in_the_loop_gives_fig13(fig13):
    log, q = closed_loop(duration=10.0)
    assert log.rows == len(q) == 10000
    # the plant, integrated in Python
    assert np.abs(q[:, 0] - fig13["plant.q[0]"]).max() <= 1e-12
    assert np.abs(q[:, 1] - fig13["plant.q[1]"]).max() <= 1e-12
    # every signal of the controller, by the same name in the flat graph
    shared = [c for c in log.columns if c in fig13]
    assert len(shared) == 16  # t, filter (8), kinematic, desired, response (2), deformation (2), delay
    for c in shared:
        assert np.abs(log[c] - fig13[c]).max() <= 1e-12, c
    # what Python fed: the nominal motion, the measured q, the realised qdd1
    for given, ref in [("nominal_q.value[0]", "nominal.q[0]"), ("nominal_qddd.value[0]", "nominal.qddd[0]"),
                       ("q.value[1]", "noise.y[1]"), ("qdd.value[0]", "plant.qdd[0]")]:
        assert np.abs(log[given] - fig13[ref]).max() <= 1e-12, given


def test_step_reset_time_cycle_and_outputs():
    g = fpiac.load(CONTROLLER)
    assert g.dt is None and set(g.inputs) == {"nominal_q", "nominal_qd", "nominal_qdd", "nominal_qddd", "q", "qdd"}
    sim = g.build(dt=0.001, inputs={"q": (2, "position")})
    assert sim.cycle == 0 and sim.time == 0.0 and sim.outputs == ["u"]
    n = nominal(0.0)
    given = {"nominal_q": n[0], "nominal_qd": n[1], "nominal_qdd": n[2], "nominal_qddd": n[3],
             "q": np.array([1.0, 2.5]), "qdd": [0.0]}
    first = sim.step(given)["u"]
    assert first.shape == (1,)
    assert np.array_equal(sim.signal("deformation.deformed"), first)
    sim.step(given)
    assert sim.cycle == 2 and sim.time == 0.002 and sim.log.rows == 2
    sim.reset()
    assert sim.cycle == 0 and sim.log.rows == 0
    assert np.array_equal(sim.step(given)["u"], first)


def test_step_errors_name_the_input():
    sim = fpiac.load(CONTROLLER).build(dt=0.001, inputs={"q": (2, "position")})
    n = nominal(0.0)
    given = {"nominal_q": n[0], "nominal_qd": n[1], "nominal_qdd": n[2], "nominal_qddd": n[3], "q": [1.0, 2.5]}
    with pytest.raises(fpiac.GraphError, match="no value for input `qdd`"):
        sim.step(given)
    with pytest.raises(fpiac.GraphError, match="no input `nope`"):
        sim.step({**given, "qdd": 0.0, "nope": 1.0})
    with pytest.raises(fpiac.GraphError, match="input `q` has 2 components, got 3"):
        sim.step({**given, "qdd": 0.0, "q": [1.0, 2.0, 3.0]})
    with pytest.raises(fpiac.GraphError, match="no `dt`"):
        fpiac.load(CONTROLLER).build()
    with pytest.raises(fpiac.GraphError, match="no input `x`"):
        fpiac.load(CONTROLLER).build(dt=0.001, inputs={"x": 1})
    # a kind the controller's filter cannot take on to the kinematic block:
    # the graph is built at the first step (the nominal inputs' dimensions
    # are not declared), and the engine's check names the wire
    wrong = fpiac.load(CONTROLLER).build(dt=0.001, inputs={"q": (2, "force")})
    with pytest.raises(fpiac.GraphError, match="kind mismatch: `filter.q\\[1\\]` is a force signal") as info:
        wrong.step({**given, "qdd": 0.0})
    assert info.value.line == 29 and info.value.file.endswith("fpiac_springs_affine.ron")
