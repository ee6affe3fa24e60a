//! The package's exceptions and how fpiac's errors become them:
//! [`GraphError`] for invalid input (a graph file, an override, a grid,
//! options), with the message and the first problem's file, line and
//! column; [`RunFault`] for a block's run-time fault, with the signals
//! recorded up to it; `OSError` for output problems (writing a CSV).

use crate::log::PyLog;
use fpiac::engine::{LoadError, RunFault as Fault, SignalLog};
use fpiac::run::RunError;
use pyo3::exceptions::{PyException, PyOSError};
use pyo3::prelude::*;
use pyo3::types::PyList;

pyo3::create_exception!(
    fpiac,
    FpiacError,
    PyException,
    "The base of every error fpiac raises (besides OSError)."
);
pyo3::create_exception!(
    fpiac,
    GraphError,
    FpiacError,
    "Invalid input: a graph file, an override, a grid or options. Attributes: message, file, line, column (of the first problem; line and column None when not known), problems (every problem as a dict)."
);
pyo3::create_exception!(
    fpiac,
    RunFault,
    FpiacError,
    "A run-time fault of a block. Attributes: message, block, block_type, cycle, time, and result (the signals recorded before the faulty cycle)."
);

/// A [`GraphError`] of `message` with its file, line and column (None
/// when not known) and no problem list.
pub fn graph_error(py: Python<'_>, message: &str, file: Option<&str>) -> PyErr {
    let err = GraphError::new_err(message.to_string());
    let v = err.value(py);
    let set = || -> PyResult<()> {
        v.setattr("message", message)?;
        v.setattr("file", file)?;
        v.setattr("line", py.None())?;
        v.setattr("column", py.None())?;
        v.setattr("problems", PyList::empty(py))?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// The [`GraphError`] of a [`LoadError`]: its text as the command line
/// prints it, the first problem's file, line and column, and every problem.
pub fn load_error(py: Python<'_>, e: &LoadError) -> PyErr {
    let message = e.to_string().trim_end().to_string();
    let err = GraphError::new_err(message.clone());
    let v = err.value(py);
    let set = || -> PyResult<()> {
        let first = e.problems.first();
        v.setattr("message", &message)?;
        v.setattr("file", first.map(|p| p.file.clone()))?;
        v.setattr("line", first.and_then(|p| p.line))?;
        v.setattr("column", first.and_then(|p| p.column))?;
        let problems = PyList::empty(py);
        for p in &e.problems {
            let d = pyo3::types::PyDict::new(py);
            d.set_item("kind", format!("{:?}", p.kind))?;
            d.set_item("file", &p.file)?;
            d.set_item("line", p.line)?;
            d.set_item("column", p.column)?;
            d.set_item("message", &p.message)?;
            d.set_item("help", p.help.as_deref())?;
            problems.append(d)?;
        }
        v.setattr("problems", problems)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// The [`RunFault`] of `fault`, with `log` (the signals before it) as its
/// `result`'s log; `text` is the message.
pub fn run_fault(py: Python<'_>, fault: &Fault, text: String, log: PyLog) -> PyErr {
    let err = RunFault::new_err(text.clone());
    let v = err.value(py);
    let set = || -> PyResult<()> {
        v.setattr("message", text)?;
        v.setattr("block", &fault.block)?;
        v.setattr("block_type", fault.block_type)?;
        v.setattr("cycle", fault.cycle)?;
        v.setattr("time", fault.time)?;
        v.setattr("log", Py::new(py, log)?)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// The exception of a [`RunError`] found before a run's first cycle (a
/// fault or a stop is reported by the caller, which has the signals).
pub fn run_error(py: Python<'_>, e: &RunError) -> PyErr {
    match e {
        RunError::Load(l) => load_error(py, l),
        RunError::Io { .. } | RunError::Finish { .. } => PyOSError::new_err(e.to_string()),
        RunError::Fault { fault, note } => run_fault(
            py,
            fault,
            format!("{fault}{note}"),
            PyLog::new(SignalLog::default(), None),
        ),
        other => graph_error(py, other.to_string().trim_start_matches("error: "), None),
    }
}
