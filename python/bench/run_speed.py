"""The Python package's run against `fpiac run` of the release binary, on a
1e5-cycle Fig. 13 run (graphs/fig13_springs_affine.ron, --duration 100),
timed hyperfine-like: a warm-up, then N repetitions of each, alternating,
median and minimum of the wall time. Three comparisons:

- whole: `fpiac run` as a process (start, load, run, write the CSV) against
  `fpiac.load(...).run(...)` in the interpreter (load, run, the signals as a
  numpy array);
- `--log none`: the same without recording;
- loop: the cycle loop alone (the summary line's wall time, to the
  millisecond, against the manifest's `wall_s`), recording (the CLI streams
  its CSV as it goes, Python keeps the rows in memory) and with `--log none`.

Usage (from the repository's root, after `cargo build --release` and
`pip install ./python`): python3 python/bench/run_speed.py [N]
(the binary: $FPIAC_BIN, else $CARGO_TARGET_DIR/release/fpiac, else
target/release/fpiac)
"""

from __future__ import annotations

import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import fpiac

ROOT = Path(__file__).resolve().parents[2]
GRAPH = ROOT / "graphs" / "fig13_springs_affine.ron"
CLI = Path(os.environ.get("FPIAC_BIN") or Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "fpiac")
DURATION = 100.0  # s: 1e5 cycles of 1 ms


def cli_once(out: Path, extra: list[str]) -> tuple[float, float]:
    """The process's wall time and the cycle loop's (the summary line's `W s wall`)."""
    t0 = time.perf_counter()
    p = subprocess.run([str(CLI), "run", str(GRAPH), "--duration", str(DURATION), "--out", str(out), "--overwrite",
                        *extra], check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    return wall, float(re.search(r"([0-9.]+) s wall", p.stdout).group(1))


def py_once(log: str | None) -> tuple[float, float]:
    t0 = time.perf_counter()
    r = fpiac.load(GRAPH).run(duration=DURATION, log=log)
    wall = time.perf_counter() - t0
    assert r.manifest["done"] == 100_000
    return wall, r.manifest["wall_s"]


def summary(name: str, a: list[float], b: list[float]) -> None:
    ma, mb = statistics.median(a), statistics.median(b)
    print(f"{name:>10}: fpiac run median {ma * 1e3:8.2f} ms (min {min(a) * 1e3:8.2f}), "
          f"Python median {mb * 1e3:8.2f} ms (min {min(b) * 1e3:8.2f}); ratio Python / fpiac run = {mb / ma:.3f}")


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 15
    if not CLI.is_file():
        sys.exit(f"no {CLI}: run `cargo build --release` first")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        cli_once(out / "a", [])
        py_once(None)  # warm-up
        runs: dict[str, list[float]] = {k: [] for k in ("cli", "py", "cli0", "py0", "clic", "pyc", "clic0", "pyc0")}
        for _ in range(n):
            for log, (w, c) in (("", cli_once(out / "a", [])), ("0", cli_once(out / "b", ["--log", "none"]))):
                runs["cli" + log].append(w)
                runs["clic" + log].append(c)
            for log, (w, c) in (("", py_once(None)), ("0", py_once("none"))):
                runs["py" + log].append(w)
                runs["pyc" + log].append(c)
    print(f"Fig. 13, 1e5 cycles, {n} runs each (alternating), {CLI} against fpiac {fpiac.__version__} (Python)")
    summary("whole", runs["cli"], runs["py"])
    summary("--log none", runs["cli0"], runs["py0"])
    summary("loop", runs["clic"], runs["pyc"])
    summary("loop, none", runs["clic0"], runs["pyc0"])


if __name__ == "__main__":
    main()
