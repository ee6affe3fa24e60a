"""fpiac.sweep: the table of `fpiac sweep`, the same text and values."""

from __future__ import annotations

import csv

import numpy as np
import pytest

import fpiac
from conftest import FIG13, run_cli


def cli_table(cli, tmp_path, args):
    out = tmp_path / "cli"
    p = run_cli(cli, ["sweep", str(FIG13), "--out", str(out), *args])
    assert p.returncode == 0, p.stderr
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_sweep_equals_the_cli_table(cli, tmp_path):
    header, rows = cli_table(
        cli, tmp_path, ["--grid", "desired.a=[5.0, 7.0, -1.0]", "--grid", "deformation.adaptive=[true, false]",
                        "--duration", "4", "--settle", "2", "--threads", "2"]
    )
    t = fpiac.sweep(FIG13, grid={"desired.a": np.array([5.0, 7.0, -1.0]), "deformation.adaptive": [True, False]},
                    duration=4.0, settle=2.0, threads=2)
    assert t.header == header
    assert t.text == rows  # every field as written, the metrics included
    assert t.rows == 6
    assert t["status"].tolist() == [r[header.index("status")] for r in rows]
    assert "stopped" in t["status"].tolist() and "ok" in t["status"].tolist()
    j = header.index("rms_error")
    expected = np.array([float(r[j]) if r[j] else np.nan for r in rows])
    assert np.array_equal(t["rms_error"], expected, equal_nan=True)
    assert np.array_equal(t["desired.a"], [5.0, 5.0, 7.0, 7.0, -1.0, -1.0])


def test_ranges_variables_and_pandas(cli, tmp_path):
    header, rows = cli_table(cli, tmp_path, ["--grid", "A=4:6:3", "--set", "desired.a={A}", "--duration", "2"])
    t = fpiac.sweep(FIG13, grid={"A": "4:6:3"}, set={"desired.a": "{A}"}, duration=2.0)
    assert t.text == rows and t.header == header
    df = t.to_pandas()
    assert list(df.columns) == header and len(df) == 3
    assert t.to_csv() == (tmp_path / "cli" / "sweep.csv").read_text()


def test_invalid_points_refuse_the_sweep_unless_allowed():
    with pytest.raises(fpiac.GraphError, match="1 of 2 grid points are invalid; nothing was run") as info:
        fpiac.sweep(FIG13, grid={"filter.lambda": [1000.0, -1.0]}, duration=0.5)
    assert "allow_invalid=True" in str(info.value)
    t = fpiac.sweep(FIG13, grid={"filter.lambda": [1000.0, -1.0]}, duration=0.5, allow_invalid=True)
    assert t["status"].tolist() == ["ok", "invalid"]


def test_bad_grids_are_graph_errors():
    with pytest.raises(fpiac.GraphError, match="did you mean `a`"):
        fpiac.sweep(FIG13, grid={"desired.aa": [1.0, 2.0]})
    with pytest.raises(fpiac.GraphError):
        fpiac.sweep(FIG13, grid={"desired.a": "1:2"})
