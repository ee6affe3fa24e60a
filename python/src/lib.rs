//! `fpiac._fpiac`: the extension module of the Python package `fpiac`.
//!
//! Every run goes through the library's own orchestration: a graph is
//! loaded and overridden as `fpiac run` loads it ([`fpiac::engine::Graph::load`],
//! [`fpiac::engine::Graph::set`]), run by [`fpiac::run::run_in_memory`]
//! (the same build, key, manifest and cycle loop as `fpiac run`, with the
//! signals kept in memory), swept by [`fpiac::sweep::run_table`], and
//! stepped one cycle at a time by [`fpiac::engine::Simulation::step`]. The
//! Python side (`fpiac/__init__.py`) wraps what this module returns.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod errors;
mod graph;
mod input;
mod interrupt;
mod log;
mod step;
mod sweep;
mod value;

use pyo3::prelude::*;

/// The module: the classes, the functions and the exceptions.
#[pymodule]
fn _fpiac(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<graph::PyGraph>()?;
    m.add_class::<log::PyLog>()?;
    m.add_class::<step::PySim>()?;
    m.add_function(wrap_pyfunction!(graph::load, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add("FpiacError", py.get_type::<errors::FpiacError>())?;
    m.add("GraphError", py.get_type::<errors::GraphError>())?;
    m.add("RunFault", py.get_type::<errors::RunFault>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
