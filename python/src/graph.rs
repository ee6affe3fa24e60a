//! [`PyGraph`]: a loaded graph file with its overrides, and
//! `fpiac.load(path)`. `run` is [`fpiac::run::run_in_memory`] with the GIL
//! released; `build` makes a simulation to step from Python
//! ([`crate::step`]).

use crate::errors::{load_error, run_error, run_fault};
use crate::interrupt::Interruptible;
use crate::log::PyLog;
use crate::value::ron_text;
use fpiac::engine::Graph;
use fpiac::run::{LogChoice, RunOptions, Stop, StopFlag, run_in_memory};
use pyo3::prelude::*;
use std::path::PathBuf;

/// A graph loaded from its RON file, with the overrides set on it so far.
#[pyclass(module = "fpiac._fpiac", name = "Graph")]
#[derive(Clone)]
pub struct PyGraph {
    /// The loaded graph, every override applied.
    pub graph: Graph,
    /// The overrides, as `--set` takes them (`PATH=VALUE`).
    pub sets: Vec<String>,
}

/// Loads the graph file `path` (its subsystems, relative paths and checks
/// of the file's text, as `fpiac run` does). Raises GraphError.
#[pyfunction]
pub fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyGraph> {
    let graph = py
        .detach(|| Graph::load(&path))
        .map_err(|e| load_error(py, &e))?;
    Ok(PyGraph {
        graph,
        sets: Vec::new(),
    })
}

/// `log` as a [`LogChoice`]: None (the graph's own), `"all"` or `"none"`.
fn log_choice(py: Python<'_>, log: Option<&str>) -> PyResult<Option<LogChoice>> {
    match log {
        None => Ok(None),
        Some("all") => Ok(Some(LogChoice::All)),
        Some("none") => Ok(Some(LogChoice::None)),
        Some(other) => Err(crate::errors::graph_error(
            py,
            &format!("log={other:?}: give None (the graph's `log`), \"all\" or \"none\""),
            None,
        )),
    }
}

#[pymethods]
impl PyGraph {
    /// The graph's name (`name:` in its file).
    #[getter]
    fn name(&self) -> &str {
        &self.graph.name
    }

    /// The file it was loaded from.
    #[getter]
    fn file(&self) -> &str {
        &self.graph.source.file
    }

    /// Its cycle time (s), None in a subsystem file that gives none.
    #[getter]
    fn dt(&self) -> Option<f64> {
        self.graph.dt
    }

    /// Its simulated duration (s), None like `dt`.
    #[getter]
    fn duration(&self) -> Option<f64> {
        self.graph.duration
    }

    /// The overrides set so far, as `--set` takes them.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.sets.clone()
    }

    /// The names of the blocks and subsystems, in the file's order.
    #[getter]
    fn blocks(&self) -> Vec<String> {
        self.graph.blocks.iter().map(|b| b.name.clone()).collect()
    }

    /// The interface inputs (a graph used as a subsystem, or stepped).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.graph.inputs.iter().map(|(n, _)| n.clone()).collect()
    }

    /// The interface outputs.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.graph.outputs.iter().map(|(n, _)| n.clone()).collect()
    }

    /// Sets parameter `path` (`block.param`, dotted into subsystems and
    /// nested parameters, `rates.NAME`) to `value`: a number, bool, list,
    /// numpy array, dict, or RON text as a str, exactly as
    /// `--set PATH=VALUE`. Raises GraphError (nothing is changed then).
    fn set(&mut self, py: Python<'_>, path: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let text = ron_text(value)?;
        let mut g = self.graph.clone();
        g.set(path, &text).map_err(|e| load_error(py, &e))?;
        self.graph = g;
        self.sets.push(format!("{path}={text}"));
        Ok(())
    }

    /// A copy, to be set and run independently.
    fn copy(&self) -> PyGraph {
        self.clone()
    }

    /// Runs the graph as `fpiac run` does, keeping the signals in memory
    /// (the GIL is released; Ctrl-C raises KeyboardInterrupt: the run asks
    /// Python for pending signals every 25 ms). `duration` and `dt` override the graph's (s), `log_every`
    /// keeps one cycle in N, `log` is None (the graph's `log`), "all" or
    /// "none". Returns the log; raises GraphError before the first cycle
    /// and RunFault (with the signals so far) on a run-time fault.
    #[pyo3(signature = (duration=None, dt=None, log_every=1, log=None))]
    fn run(
        &self,
        py: Python<'_>,
        duration: Option<f64>,
        dt: Option<f64>,
        log_every: usize,
        log: Option<&str>,
    ) -> PyResult<PyLog> {
        let options = RunOptions {
            set: self.sets.clone(),
            duration,
            dt,
            log: log_choice(py, log)?,
            log_every,
            ..RunOptions::default()
        };
        let stop = StopFlag::new();
        let graph = &self.graph;
        let (done, interrupt) = py.detach(|| {
            let mut stepper = Interruptible::new(&stop);
            let done = run_in_memory(graph, &options, &mut stepper, &stop);
            (done, stepper.error)
        });
        let mut done = done.map_err(|e| run_error(py, &e))?;
        if let Err(Stop::Interrupted(_)) = done.outcome {
            return Err(interrupt.unwrap_or_else(|| {
                pyo3::exceptions::PyKeyboardInterrupt::new_err("the run was interrupted")
            }));
        }
        // the log moves out of the simulation: no copy
        let log = done.sim.take_log();
        let result = PyLog::new(log, Some(done.manifest)).with_report(done.summary, done.warnings);
        match done.outcome {
            Err(Stop::Fault(fault)) => {
                let text = format!("{fault}");
                Err(run_fault(py, &fault, text, result))
            }
            _ => Ok(result),
        }
    }

    /// A simulation of this graph to step from Python: see `fpiac.Sim`.
    #[pyo3(signature = (dt=None, inputs=None))]
    fn build(
        &self,
        py: Python<'_>,
        dt: Option<f64>,
        inputs: Option<&Bound<'_, pyo3::types::PyDict>>,
    ) -> PyResult<crate::step::PySim> {
        crate::step::PySim::build(py, &self.graph, dt, inputs)
    }

    fn __repr__(&self) -> String {
        format!(
            "<fpiac.Graph {:?} from {:?}, {} blocks, {} overrides>",
            self.graph.name,
            self.graph.source.file,
            self.graph.blocks.len(),
            self.sets.len()
        )
    }
}
