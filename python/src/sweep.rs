//! `fpiac.sweep(...)`: `fpiac sweep` in memory. The grid and the overrides
//! are given as the command line takes them (`--grid NAME=VALUES`,
//! `--set PATH=VALUE`), loaded, checked and run by the library's sweep
//! ([`fpiac::sweep::run_table`]) on all cores, and the table comes back as
//! its header and rows of text, exactly the fields of `sweep.csv`.

use crate::errors::{graph_error, load_error};
use crate::interrupt::watch;
use crate::value::ron_text;
use fpiac::engine::{Graph, LoadError};
use fpiac::run::StopFlag;
use fpiac::sweep::{Axis, Ended, Grid, SweepOptions, check_points, run_table};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::path::PathBuf;

/// `NAME=TEXT` for each item of `d`: a str is passed as written (a range
/// `START:STOP:COUNT`, a RON list, a `{NAME}` template), anything else as
/// its RON text (an array of values becomes a RON list).
fn specs(d: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<String>> {
    let mut out = Vec::new();
    for (k, v) in d.into_iter().flat_map(|d| d.iter()) {
        let k: String = k.extract()?;
        let text = match v.downcast::<PyString>() {
            Ok(s) => s.to_str()?.to_string(),
            Err(_) => ron_text(&v)?,
        };
        out.push(format!("{k}={text}"));
    }
    Ok(out)
}

/// Why a sweep did not give its table.
enum Failed {
    Load(LoadError),
    Refused(String),
}

/// Runs the sweep (see the Python docstring of `fpiac.sweep`); returns
/// the header and the rows of `sweep.csv`, sorted by grid index.
#[pyfunction]
#[pyo3(signature = (path, grid, set=None, duration=None, dt=None, threads=None, settle=3.0, allow_invalid=false))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    path: PathBuf,
    grid: &Bound<'_, PyDict>,
    set: Option<&Bound<'_, PyDict>>,
    duration: Option<f64>,
    dt: Option<f64>,
    threads: Option<usize>,
    settle: f64,
    allow_invalid: bool,
) -> PyResult<(Vec<String>, Vec<Vec<String>>)> {
    let axes: Vec<Axis> = specs(Some(grid))?
        .iter()
        .map(|g| Axis::parse(g))
        .collect::<Result<_, _>>()
        .map_err(|e| graph_error(py, &e.to_string(), None))?;
    let sets = specs(set)?;
    let (grid, plain) =
        Grid::new(axes, &sets).map_err(|e| graph_error(py, &e.to_string(), None))?;
    let graph = py
        .detach(|| Graph::load_with(&path, &plain, duration, dt))
        .map_err(|e| load_error(py, &e))?;
    let threads = threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let opts = SweepOptions {
        settle,
        shard: None,
    };
    let stop = StopFlag::new();
    let (done, interrupt) = watch(py, &stop, || {
        grid.check(&graph).map_err(Failed::Load)?;
        if !allow_invalid {
            let checked = check_points(&graph, &grid, None);
            if !checked.invalid.is_empty() {
                return Err(Failed::Refused(
                    checked.refusal(grid.len(), "`allow_invalid=True`"),
                ));
            }
        }
        run_table(
            &graph,
            &grid,
            &opts,
            threads,
            &|| stop.requested().is_some(),
            || {},
        )
        .map_err(Failed::Load)
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    match done {
        Some(Ok((table, Ended::Complete))) => Ok((table.header, table.rows)),
        Some(Ok((_, Ended::Stopped))) => Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(
            "the sweep was interrupted",
        )),
        Some(Err(Failed::Load(e))) => Err(load_error(py, &e)),
        Some(Err(Failed::Refused(m))) => Err(graph_error(py, &m, Some(&graph.source.file))),
        None => Err(pyo3::exceptions::PyRuntimeError::new_err(
            "the sweep's thread panicked",
        )),
    }
}
