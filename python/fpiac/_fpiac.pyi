"""Type stubs of fpiac's extension module (fpiac._fpiac)."""

from typing import Any, Mapping

import numpy as np
import numpy.typing as npt

__version__: str

class FpiacError(Exception):
    """The base of every error fpiac raises (besides OSError)."""

class GraphError(FpiacError):
    """Invalid input: a graph file, an override, a grid or options."""

    message: str
    file: str | None
    line: int | None
    column: int | None
    problems: list[dict[str, Any]]

class RunFault(FpiacError):
    """A block's run-time fault; ``result`` holds the signals recorded before it."""

    message: str
    block: str
    block_type: str
    cycle: int
    time: float
    log: Log
    result: Any  # fpiac.Result, set by the Python wrapper

class Log:
    """The signals a run recorded (wrapped by fpiac.Result)."""

    @property
    def columns(self) -> list[str]: ...
    @property
    def rows(self) -> int: ...
    def values(self) -> npt.NDArray[np.float64]: ...
    def write_csv(self, path: str) -> None: ...
    @property
    def manifest(self) -> dict[str, Any] | None: ...
    @property
    def summary(self) -> str: ...
    @property
    def warnings(self) -> list[str]: ...

class Graph:
    """A loaded graph with its overrides (wrapped by fpiac.Graph)."""

    @property
    def name(self) -> str: ...
    @property
    def file(self) -> str: ...
    @property
    def dt(self) -> float | None: ...
    @property
    def duration(self) -> float | None: ...
    @property
    def overrides(self) -> list[str]: ...
    @property
    def blocks(self) -> list[str]: ...
    @property
    def inputs(self) -> list[str]: ...
    @property
    def outputs(self) -> list[str]: ...
    def set(self, path: str, value: Any) -> None: ...
    def copy(self) -> Graph: ...
    def run(
        self,
        duration: float | None = None,
        dt: float | None = None,
        log_every: int = 1,
        log: str | None = None,
    ) -> Log: ...
    def build(self, dt: float | None = None, inputs: Mapping[str, Any] | None = None) -> Sim: ...

class Sim:
    """A graph built to be stepped from Python (wrapped by fpiac.Simulation)."""

    def step(self, inputs: Mapping[str, Any] | None = None) -> dict[str, npt.NDArray[np.float64]]: ...
    def signal(self, name: str) -> npt.NDArray[np.float64]: ...
    def reset(self) -> None: ...
    @property
    def time(self) -> float: ...
    @property
    def cycle(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def inputs(self) -> list[tuple[str, int | None]]: ...
    @property
    def outputs(self) -> list[str]: ...
    @property
    def log(self) -> Log: ...

def load(path: str) -> Graph: ...
def sweep(
    path: str,
    grid: Mapping[str, Any],
    set: Mapping[str, Any] | None,
    duration: float | None,
    dt: float | None,
    threads: int | None,
    settle: float,
    allow_invalid: bool,
) -> tuple[list[str], list[list[str]]]: ...
