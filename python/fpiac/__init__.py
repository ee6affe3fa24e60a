"""fpiac from Python: load, set, run, sweep and step fpiac graphs.

>>> import fpiac
>>> g = fpiac.load("graphs/fig13_springs_affine.ron")
>>> g.set("desired.a", 5.0)
>>> r = g.run(duration=2.0)
>>> r["t"], r["plant.q"]          # numpy arrays: (2000,), (2000, 2)

Every run goes through the library's own orchestration (the same
loading, build, key, manifest and cycle loop as ``fpiac run``), with the
signals kept in memory: the values are the CSV's, bit for bit. The GIL is
released while a graph runs, and Ctrl-C raises ``KeyboardInterrupt``.
"""

from __future__ import annotations

import os
from typing import Any, Iterator, Mapping

import numpy as np

from . import _fpiac
from ._fpiac import FpiacError, GraphError, RunFault, Sim, __version__

__all__ = [
    "FpiacError",
    "Graph",
    "GraphError",
    "Result",
    "RunFault",
    "Simulation",
    "SweepTable",
    "load",
    "sweep",
    "__version__",
]


def _component(name: str) -> tuple[str, int] | None:
    """``"plant.q[1]"`` -> ``("plant.q", 1)``; None for a name without ``[i]``."""
    if not name.endswith("]") or "[" not in name:
        return None
    base, _, index = name[:-1].rpartition("[")
    return (base, int(index)) if index.isdigit() else None


class Result(Mapping[str, np.ndarray]):
    """The signals a run recorded: the CSV's columns as numpy arrays.

    ``result["t"]`` and ``result["plant.q[0]"]`` are 1-D arrays (one value per
    recorded cycle); ``result["plant.q"]`` is the 2-D array of every component
    of that output (rows: cycles, columns: components). ``columns`` lists the
    CSV's header, ``manifest`` the facts ``fpiac run`` writes beside it
    (graph, key, overrides, dt, cycles, status, ...), ``to_pandas()`` gives a
    DataFrame and ``write_csv(path)`` the very file ``fpiac run`` writes.
    """

    def __init__(self, log: _fpiac.Log):
        self._log = log
        self._values = log.values()
        self._index = {c: i for i, c in enumerate(log.columns)}
        groups: dict[str, list[tuple[int, int]]] = {}
        for c, i in self._index.items():
            parts = _component(c)
            if parts is not None:
                groups.setdefault(parts[0], []).append((parts[1], i))
        self._groups = {b: [i for _, i in sorted(v)] for b, v in groups.items()}

    @property
    def columns(self) -> list[str]:
        """The column names, ``t`` first, as the CSV's header."""
        return list(self._index)

    @property
    def values(self) -> np.ndarray:
        """Every value: one row per recorded cycle, one column per name of ``columns``."""
        return self._values

    @property
    def manifest(self) -> dict[str, Any] | None:
        """What ``fpiac run`` writes in ``signals.manifest.ron`` (None for a stepped simulation)."""
        return self._log.manifest

    @property
    def summary(self) -> str:
        """The summary line of the run."""
        return self._log.summary

    @property
    def warnings(self) -> list[str]:
        """The warnings given before the run."""
        return self._log.warnings

    def __getitem__(self, name: str) -> np.ndarray:
        i = self._index.get(name)
        if i is not None:
            return self._values[:, i]
        group = self._groups.get(name)
        if group is not None:
            return self._values[:, group]
        raise KeyError(f"no signal {name!r} in the log; the columns are: {', '.join(self._index)}")

    def __iter__(self) -> Iterator[str]:
        return iter(self._index)

    def __len__(self) -> int:
        return len(self._index)

    @property
    def rows(self) -> int:
        """Number of recorded cycles."""
        return self._values.shape[0]

    def to_pandas(self):
        """The signals as a pandas DataFrame, one column per CSV column (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self._values, columns=self.columns, copy=True)

    def write_csv(self, path: str | os.PathLike[str]) -> None:
        """Writes the CSV ``fpiac run`` writes; raises OSError when it cannot."""
        self._log.write_csv(os.fspath(path))

    def __repr__(self) -> str:
        return f"<fpiac.Result: {self.rows} rows, {len(self)} columns>"


def _fault(e: RunFault) -> RunFault:
    """``e`` with ``result``: its log as a Result."""
    log = getattr(e, "log", None)
    if log is not None:
        e.result = Result(log)
    return e


class Graph:
    """A graph loaded from its RON file, with the overrides set on it so far."""

    def __init__(self, inner: _fpiac.Graph):
        self._g = inner

    name = property(lambda self: self._g.name, doc="The graph's name.")
    file = property(lambda self: self._g.file, doc="The file it was loaded from.")
    dt = property(lambda self: self._g.dt, doc="Its cycle time (s), None in a subsystem file that gives none.")
    duration = property(lambda self: self._g.duration, doc="Its simulated duration (s).")
    overrides = property(lambda self: self._g.overrides, doc="The overrides set so far, as ``--set`` takes them.")
    blocks = property(lambda self: self._g.blocks, doc="Names of its blocks and subsystems.")
    inputs = property(lambda self: self._g.inputs, doc="Its interface inputs.")
    outputs = property(lambda self: self._g.outputs, doc="Its interface outputs.")

    def set(self, path: str, value: Any) -> "Graph":
        """Sets parameter ``path`` (``block.param``, dotted into subsystems) to ``value``.

        ``value`` is a number, bool, list, numpy array or dict, or RON text as
        a ``str`` (``"Integral"``, ``'"robots/ur5.urdf"'``): exactly what
        ``--set PATH=VALUE`` does. Raises GraphError (nothing changed then).
        Returns the graph, so that sets chain.
        """
        self._g.set(path, value)
        return self

    def copy(self) -> "Graph":
        """An independent copy."""
        return Graph(self._g.copy())

    def run(
        self,
        duration: float | None = None,
        dt: float | None = None,
        log_every: int = 1,
        log: str | None = None,
    ) -> Result:
        """Runs the graph as ``fpiac run`` does, keeping the signals in memory.

        ``duration`` and ``dt`` override the graph's (s); ``log_every`` keeps one
        cycle in N; ``log`` is None (the graph's ``log``), ``"all"`` or ``"none"``.
        The GIL is released while it runs. Raises GraphError before the first
        cycle, RunFault (``.result``: the signals so far) on a run-time fault,
        KeyboardInterrupt on Ctrl-C.
        """
        try:
            return Result(self._g.run(duration, dt, log_every, log))
        except RunFault as e:
            raise _fault(e) from None

    def build(self, dt: float | None = None, inputs: Mapping[str, Any] | None = None) -> "Simulation":
        """A simulation to step from Python, one cycle per ``step(inputs)``.

        Each interface input (``inputs:`` of the file) is fed by ``step``; the
        interface outputs are returned by it. ``dt`` is needed when the file
        gives none; ``inputs`` gives ``{"name": dim}`` or ``{"name": (dim, "kind")}``
        for an input whose inner ports do not fix its dimension or kind.
        """
        return Simulation(self._g.build(dt, dict(inputs) if inputs is not None else None))

    def __repr__(self) -> str:
        return repr(self._g)


class Simulation:
    """A graph built to be stepped from Python (``Graph.build``)."""

    def __init__(self, inner: Sim):
        self._s = inner

    def step(self, inputs: Mapping[str, Any] | None = None) -> dict[str, np.ndarray]:
        """Runs one cycle with ``inputs`` (every interface input's values for
        this cycle) and returns the interface outputs of this cycle."""
        try:
            return self._s.step(dict(inputs) if inputs is not None else None)
        except RunFault as e:
            raise _fault(e) from None

    def signal(self, name: str) -> np.ndarray:
        """The current value of any block output ``block.port`` (last cycle computed)."""
        return self._s.signal(name)

    def reset(self) -> None:
        """Back to cycle 0: every block's initial state, an empty log."""
        self._s.reset()

    time = property(lambda self: self._s.time, doc="Time of the next cycle (s): cycle * dt.")
    cycle = property(lambda self: self._s.cycle, doc="Cycles run since the start.")
    dt = property(lambda self: self._s.dt, doc="The cycle time (s).")
    inputs = property(lambda self: dict(self._s.inputs), doc="Interface inputs and their dimensions.")
    outputs = property(lambda self: self._s.outputs, doc="Interface outputs.")

    @property
    def log(self) -> Result:
        """What was recorded so far (inputs given are columns ``NAME.value[i]``)."""
        return Result(self._s.log)


def load(path: str | os.PathLike[str]) -> Graph:
    """Loads the graph file ``path`` as ``fpiac run`` does; raises GraphError."""
    return Graph(_fpiac.load(os.fspath(path)))


class SweepTable(Mapping[str, np.ndarray]):
    """The table ``fpiac sweep`` writes in ``sweep.csv``, as numpy arrays.

    Numeric columns (index, the axes, cycle, time, the metrics) are float64
    arrays parsed from the CSV's text (an empty field is NaN); ``status`` and
    ``reason`` are arrays of str. ``text`` keeps the rows as written.
    """

    _TEXT = ("status", "reason")

    def __init__(self, header: list[str], rows: list[list[str]]):
        self.header = header
        self.text = rows
        self._cols: dict[str, np.ndarray] = {}
        for j, name in enumerate(header):
            field = [r[j] for r in rows]
            if name in self._TEXT:
                self._cols[name] = np.array(field, dtype=object)
            else:
                try:
                    self._cols[name] = np.array([float(x) if x != "" else np.nan for x in field])
                except ValueError:  # an axis of RON values that are not numbers
                    self._cols[name] = np.array(field, dtype=object)

    def __getitem__(self, name: str) -> np.ndarray:
        return self._cols[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._cols)

    def __len__(self) -> int:
        return len(self._cols)

    @property
    def rows(self) -> int:
        """Number of runs."""
        return len(self.text)

    def to_pandas(self):
        """The table as a pandas DataFrame (needs pandas)."""
        import pandas as pd

        return pd.DataFrame({k: v for k, v in self._cols.items()})

    def to_csv(self) -> str:
        """The text of ``sweep.csv``."""
        from csv import writer
        from io import StringIO

        s = StringIO()
        w = writer(s, lineterminator="\n")
        w.writerow(self.header)
        w.writerows(self.text)
        return s.getvalue()

    def __repr__(self) -> str:
        return f"<fpiac.SweepTable: {self.rows} runs, columns {', '.join(self.header)}>"


def sweep(
    path: str | os.PathLike[str],
    grid: Mapping[str, Any],
    set: Mapping[str, Any] | None = None,
    duration: float | None = None,
    dt: float | None = None,
    threads: int | None = None,
    settle: float = 3.0,
    allow_invalid: bool = False,
) -> SweepTable:
    """Runs ``fpiac sweep`` on all cores and returns its table.

    ``grid`` maps each axis (``"desired.a"``, or a variable used as ``{NAME}``
    in ``set``) to its values: an array or list (a RON list of them), or a
    str as ``--grid`` takes it (``"1:2:11"``). ``set`` maps paths to values
    for every run (a str may hold ``{NAME}``). ``threads`` defaults to one
    per core, ``settle`` (s) is where the tracking-error metrics start.
    Invalid grid points refuse the sweep (GraphError) unless
    ``allow_invalid``. The GIL is released; Ctrl-C raises KeyboardInterrupt.
    """
    header, rows = _fpiac.sweep(
        os.fspath(path), dict(grid), dict(set) if set else None, duration, dt, threads, settle, allow_invalid
    )
    return SweepTable(header, rows)
