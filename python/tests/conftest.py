"""Shared helpers: the repository's root, the `fpiac` command line (to
compare with) and its CSV read back as exact floats."""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
FIG13 = ROOT / "graphs" / "fig13_springs_affine.ron"
CONTROLLER = ROOT / "graphs" / "controllers" / "fpiac_springs_affine.ron"


def find_cli() -> str:
    """The `fpiac` binary: $FPIAC_BIN, else the repository's release or debug
    build (of $CARGO_TARGET_DIR or target/), else `fpiac` on the PATH."""
    if os.environ.get("FPIAC_BIN"):
        return os.environ["FPIAC_BIN"]
    targets = [Path(os.environ["CARGO_TARGET_DIR"])] if os.environ.get("CARGO_TARGET_DIR") else []
    targets.append(ROOT / "target")
    for t in targets:
        for profile in ("release", "debug"):
            exe = t / profile / "fpiac"
            if exe.is_file():
                return str(exe)
    exe = shutil.which("fpiac")
    if exe:
        return exe
    raise RuntimeError("no fpiac binary: build it (`cargo build`) or set FPIAC_BIN")


@pytest.fixture(scope="session")
def cli() -> str:
    return find_cli()


def run_cli(cli: str, args: list[str], cwd: Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run([cli, *args], cwd=cwd, capture_output=True, text=True)


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """A CSV of fpiac: header and values (shortest round-trip text: exact)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def manifest_key(path: Path) -> str:
    for line in path.read_text().splitlines():
        line = line.strip()
        if line.startswith("key:"):
            return line.split('"')[1]
    raise AssertionError(f"no key in {path}")
