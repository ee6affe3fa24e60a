"""load, set, run: the columns equal the CSV of `fpiac run`, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

import fpiac
from conftest import FIG13, manifest_key, read_csv, run_cli


def cli_signals(cli, tmp_path, args):
    out = tmp_path / "cli"
    p = run_cli(cli, ["run", str(FIG13), "--out", str(out), *args])
    assert p.returncode == 0, p.stderr
    header, values = read_csv(out / "signals.csv")
    return header, values, manifest_key(out / "signals.manifest.ron")


def test_columns_equal_the_cli_csv_bit_for_bit(cli, tmp_path):
    header, values, key = cli_signals(cli, tmp_path, ["--set", "desired.a=5.0", "--duration", "3"])
    g = fpiac.load(FIG13)
    g.set("desired.a", 5.0)
    r = g.run(duration=3.0)
    assert r.columns == header
    assert r.values.shape == values.shape == (3000, len(header))
    # exact equality, NaN-free: the same f64 in every cell
    assert np.array_equal(r.values, values)
    for j, name in enumerate(header):
        assert np.array_equal(r[name], values[:, j]), name
    assert r.manifest["key"] == key
    assert r.manifest["overrides"] == ["--set desired.a=5.0", "--duration 3"]
    assert r.manifest["status"] == "ok" and r.manifest["exit_code"] == 0
    assert r.manifest["cycles"] == r.manifest["done"] == 3000


def test_log_every_and_dt_equal_the_cli(cli, tmp_path):
    header, values, key = cli_signals(
        cli, tmp_path, ["--set", "deformation.adaptive=false", "--dt", "0.0005", "--duration", "2", "--log-every", "7"]
    )
    g = fpiac.load(FIG13).set("deformation.adaptive", False)
    r = g.run(duration=2.0, dt=0.0005, log_every=7)
    assert r.rows == len(values) == 572
    assert np.array_equal(r.values, values)
    assert r.manifest["key"] == key


def test_a_2d_signal_and_lists(tmp_path):
    g = fpiac.load(FIG13)
    g.set("plant.q0", np.array([1.1, 2.6]))
    g.set("filter.initial", [1.1, 2.6])
    r = g.run(duration=0.5)
    q = r["plant.q"]
    assert q.shape == (500, 2)
    assert np.array_equal(q[:, 0], r["plant.q[0]"]) and np.array_equal(q[:, 1], r["plant.q[1]"])
    assert q[0].tolist() == [1.1, 2.6]
    assert r["t"][1] == 0.001
    with pytest.raises(KeyError):
        r["plant.nothing"]


def test_log_none_records_nothing_and_all_records_everything():
    g = fpiac.load(FIG13)
    assert fpiac.load(FIG13).run(duration=0.1, log="none").rows == 0
    everything = g.run(duration=0.1, log="all")
    assert "tracking_error.y[0]" in everything.columns and everything.rows == 100


def test_write_csv_is_the_cli_file(cli, tmp_path):
    cli_signals(cli, tmp_path, ["--duration", "1"])
    r = fpiac.load(FIG13).run(duration=1.0)
    r.write_csv(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli" / "signals.csv").read_bytes()


def test_to_pandas():
    import pandas as pd
    r = fpiac.load(FIG13).run(duration=0.2)
    df = r.to_pandas()
    assert list(df.columns) == r.columns
    assert isinstance(df, pd.DataFrame)
    assert np.array_equal(df["plant.q[1]"].to_numpy(), r["plant.q[1]"])


def test_runs_are_repeatable_and_copies_independent():
    g = fpiac.load(FIG13)
    h = g.copy().set("desired.a", 5.0)
    a, b = g.run(duration=0.5), g.run(duration=0.5)
    assert np.array_equal(a.values, b.values)
    assert not np.array_equal(a["desired.u[0]"], h.run(duration=0.5)["desired.u[0]"])
    assert g.overrides == [] and h.overrides == ["desired.a=5.0"]
