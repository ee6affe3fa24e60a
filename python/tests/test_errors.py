"""Every fpiac error is a Python exception: GraphError (message, file, line,
column), RunFault (the signals so far on it), OSError for output."""

from __future__ import annotations

import numpy as np
import pytest

import fpiac
from conftest import FIG13, read_csv, run_cli

BAD = """(
    name: "bad",
    dt: 0.001,
    duration: 1.0,
    blocks: {
        "gain": {"Gain": (kk: 2.0)},
    },
    wires: [],
)
"""


def test_graph_error_has_the_cli_message_and_its_position(cli, tmp_path):
    path = tmp_path / "bad.ron"
    path.write_text(BAD)
    with pytest.raises(fpiac.GraphError) as info:
        fpiac.load(path)
    e = info.value
    assert isinstance(e, fpiac.FpiacError)
    p = run_cli(cli, ["run", str(path), "--out", str(tmp_path / "out")])
    assert p.returncode == 2
    assert e.message == str(e) == p.stderr.strip()
    assert e.file == str(path)
    assert (e.line, e.column) == (6, 27)  # where `kk` is
    assert e.problems[0]["line"] == 6 and "kk" in e.problems[0]["message"]


def test_a_bad_override_is_a_graph_error_and_changes_nothing():
    g = fpiac.load(FIG13)
    with pytest.raises(fpiac.GraphError, match="did you mean `a`"):
        g.set("desired.aa", 5.0)
    with pytest.raises(fpiac.GraphError, match="unknown block `nothing`"):
        g.set("nothing.a", 5.0)
    with pytest.raises(TypeError):
        g.set("desired.a", object())
    assert g.overrides == []


def test_bad_run_options_are_graph_errors():
    g = fpiac.load(FIG13)
    with pytest.raises(fpiac.GraphError, match="--dt: must be > 0"):
        g.run(dt=-1.0)
    with pytest.raises(fpiac.GraphError, match="log-every 0"):
        g.run(log_every=0)
    with pytest.raises(fpiac.GraphError, match="log="):
        g.run(log="some")


def test_run_fault_carries_the_signals_so_far(cli, tmp_path):
    g = fpiac.load(FIG13).set("desired.a", -1.0)
    with pytest.raises(fpiac.RunFault) as info:
        g.run()
    e = info.value
    p = run_cli(cli, ["run", str(FIG13), "--set", "desired.a=-1.0", "--out", str(tmp_path)])
    assert p.returncode == 3
    assert e.message in p.stderr
    header, values = read_csv(tmp_path / "signals.csv")
    assert e.result.columns == header
    # the fault is in the plant's update of cycle 71: its outputs were recorded
    assert e.cycle == 71 and e.result.rows == len(values) == 72
    assert np.array_equal(e.result.values, values)
    assert e.block and e.block_type and e.time == pytest.approx(e.cycle * 0.001)
    assert e.result.manifest["status"].startswith("fault:") and e.result.manifest["exit_code"] == 3


def test_output_problems_are_os_errors(tmp_path):
    r = fpiac.load(FIG13).run(duration=0.01)
    with pytest.raises(OSError):
        r.write_csv(tmp_path / "no" / "such" / "folder" / "signals.csv")
    (tmp_path / "dir.csv").mkdir()
    with pytest.raises(OSError):
        r.write_csv(tmp_path / "dir.csv")


def test_a_missing_file_is_a_graph_error(tmp_path):
    with pytest.raises(fpiac.GraphError) as info:
        fpiac.load(tmp_path / "none.ron")
    assert info.value.file == str(tmp_path / "none.ron")
