//! [`PyLog`]: the signals a run recorded, as the engine keeps them (a
//! [`SignalLog`]), with the manifest `fpiac run` would have written. The
//! Python class `fpiac.Result` wraps it (columns by name, 2-D signals,
//! pandas).

use fpiac::engine::SignalLog;
use fpiac::run::manifest::Manifest;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// The recorded signals of a run: a time column `t` and one column per
/// component of each recorded output (`block.port[i]`), the CSV's columns.
#[pyclass(module = "fpiac._fpiac", name = "Log", frozen)]
pub struct PyLog {
    log: Arc<SignalLog>,
    manifest: Option<Manifest>,
    summary: String,
    warnings: Vec<String>,
}

impl PyLog {
    /// The log `log` of a run described by `manifest` (None: a stepped
    /// simulation's, which writes none).
    pub fn new(log: SignalLog, manifest: Option<Manifest>) -> PyLog {
        PyLog {
            log: Arc::new(log),
            manifest,
            summary: String::new(),
            warnings: Vec::new(),
        }
    }

    /// With the summary line and the warnings of the run's start.
    pub fn with_report(mut self, summary: String, warnings: Vec<String>) -> PyLog {
        self.summary = summary;
        self.warnings = warnings;
        self
    }
}

#[pymethods]
impl PyLog {
    /// The column names, `t` first, as the CSV's header.
    #[getter]
    fn columns(&self) -> Vec<String> {
        let mut c = Vec::with_capacity(self.log.columns().len() + 1);
        c.push("t".to_string());
        c.extend(self.log.columns().iter().cloned());
        c
    }

    /// Number of rows (recorded cycles).
    #[getter]
    fn rows(&self) -> usize {
        self.log.rows()
    }

    /// Every value as a 2-D float64 array, one row per recorded cycle, one
    /// column per name of `columns` (a copy).
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let width = self.log.columns().len() + 1;
        PyArray1::from_slice(py, self.log.values()).reshape([self.log.rows(), width])
    }

    /// Writes the CSV `fpiac run` writes (the same header and numbers) to
    /// `path`, atomically. Raises OSError when it cannot.
    fn write_csv(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let log = Arc::clone(&self.log);
        py.detach(move || log.write_csv(&path).map_err(|e| (e, path)))
            .map_err(|(e, path)| {
                pyo3::exceptions::PyOSError::new_err((
                    e.raw_os_error().unwrap_or(0),
                    format!("cannot write `{}`: {e}", path.display()),
                    path.display().to_string(),
                ))
            })
    }

    /// The manifest `fpiac run` writes beside its CSV, as a dict (graph,
    /// graph_hash, key, overrides, dt, cycles, done, wall_s, status,
    /// exit_code, fpiac, ...), or None for a stepped simulation.
    #[getter]
    fn manifest<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(m) = &self.manifest else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("fpiac", &m.fpiac)?;
        d.set_item("command", &m.command)?;
        d.set_item("graph", &m.graph)?;
        d.set_item("graph_hash", &m.graph_hash)?;
        d.set_item("key", &m.key)?;
        d.set_item("overrides", m.overrides.clone())?;
        d.set_item("dt", m.dt)?;
        d.set_item("cycles", m.cycles)?;
        d.set_item("done", m.done)?;
        d.set_item("started_unix_s", m.started_unix_s)?;
        d.set_item("wall_s", m.wall_s)?;
        d.set_item("status", &m.status)?;
        d.set_item("exit_code", m.exit_code)?;
        Ok(Some(d))
    }

    /// The summary line of the run (`NAME: N cycles, T s simulated, ...`).
    #[getter]
    fn summary(&self) -> &str {
        &self.summary
    }

    /// The warnings given before the run (a block unstable at its period).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
}
