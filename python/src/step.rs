//! [`PySim`]: a graph built to be stepped from Python, one cycle per
//! `step(inputs)`, with a plant (or anything) written in Python in the
//! loop. Each interface input of the graph (its `inputs`, as a subsystem
//! file declares them) becomes a [`PythonInput`] block of the same name
//! wired to the inner inputs it feeds; each interface output is read from
//! the inner output it shows after the cycle's outputs are computed. A
//! cycle is the engine's [`Simulation::step`]: all outputs in schedule
//! order (the inputs given for this cycle), the record, then the updates.

use crate::errors::{graph_error, load_error, run_fault};
use crate::input::{PythonInput, Slot};
use crate::log::PyLog;
use fpiac::engine::{Endpoint, Graph, Kind, Node, Simulation, Wire};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::sync::{Mutex, PoisonError};

/// One interface input: its name, its slot and its dimension.
struct Feed {
    name: String,
    slot: Slot,
    dim: usize,
}

/// One interface output: its name and the inner output (block, port,
/// component range) it shows.
struct Show {
    name: String,
    block: String,
    port: String,
    range: Option<(usize, usize)>,
}

/// A simulation stepped from Python.
#[pyclass(module = "fpiac._fpiac", name = "Sim")]
pub struct PySim {
    state: Mutex<State>,
}

/// The dimension and kind given for input `name` in `build(inputs=...)`:
/// `dim` or `(dim, "kind")`.
fn given(
    py: Python<'_>,
    name: &str,
    v: &Bound<'_, PyAny>,
) -> PyResult<(Option<usize>, Option<Kind>)> {
    if let Ok(d) = v.extract::<usize>() {
        return Ok((Some(d), None));
    }
    if let Ok(t) = v.downcast::<PyTuple>()
        && let Ok((d, k)) = t.extract::<(usize, String)>()
    {
        let kind = Kind::ALL.into_iter().find(|x| x.to_string() == k);
        return match kind {
            Some(kind) => Ok((Some(d), Some(kind))),
            None => Err(graph_error(
                py,
                &format!(
                    "build(inputs=...): input `{name}`: unknown kind {k:?}; the kinds are: {}",
                    Kind::ALL.map(|k| k.to_string()).join(", ")
                ),
                None,
            )),
        };
    }
    Err(graph_error(
        py,
        &format!("build(inputs=...): input `{name}`: give its dimension, or (dimension, \"kind\")"),
        None,
    ))
}

/// The dimension and kind the inner inputs `targets` declare (the first
/// that declares each), when they are blocks of `graph`.
fn declared(graph: &Graph, targets: &[String]) -> (Option<usize>, Option<Kind>) {
    let (mut dim, mut kind) = (None, None);
    for t in targets {
        let Ok(e) = Endpoint::parse(t) else { continue };
        let Some(Node::Block(b)) = graph.node(e.block) else {
            continue;
        };
        if let Some(p) = b.inputs().into_iter().find(|p| p.name == e.port) {
            dim = dim.or(p.dim);
            kind = kind.or(p.kind);
        }
    }
    (dim, kind)
}

/// What a [`PySim`] holds: the graph waiting for the dimensions of its
/// inputs (the first `step` gives them), or the built simulation.
enum State {
    /// Built at the first step: the graph (times set) and, per interface
    /// input, its dimension and kind when known.
    Pending(Graph, Vec<(String, Option<usize>, Kind)>),
    /// Built.
    Built(Built),
}

/// A built simulation with its inputs and outputs.
struct Built {
    sim: Simulation,
    feeds: Vec<Feed>,
    shows: Vec<Show>,
}

/// Replaces each interface input of `g` by a [`PythonInput`] of the given
/// dimension and kind wired to its inner inputs, builds it, and finds its
/// interface outputs.
fn assemble(py: Python<'_>, mut g: Graph, dims: &[(String, usize, Kind)]) -> PyResult<Built> {
    let mut feeds = Vec::new();
    for (name, targets) in std::mem::take(&mut g.inputs) {
        let Some(&(_, dim, kind)) = dims.iter().find(|d| d.0 == name) else {
            continue;
        };
        if g.node(&name).is_some() {
            return Err(graph_error(
                py,
                &format!("input `{name}`: the graph has a block of that name already"),
                Some(&g.source.file),
            ));
        }
        let block = PythonInput::new(dim, kind);
        feeds.push(Feed {
            name: name.clone(),
            slot: block.slot.clone(),
            dim,
        });
        g.add(name.clone(), block);
        for t in targets {
            g.wires.push(Wire {
                from: format!("{name}.value"),
                to: t,
            });
        }
    }
    let outputs = std::mem::take(&mut g.outputs);
    let sim = g.build().map_err(|e| load_error(py, &e))?;
    let mut shows = Vec::new();
    for (name, inner) in outputs {
        let e = Endpoint::parse(&inner).map_err(|e| graph_error(py, &e.to_string(), None))?;
        if sim.output(e.block, e.port).is_none() {
            return Err(graph_error(
                py,
                &format!("output `{name}` shows `{inner}`, which is no block's output"),
                Some(&g.source.file),
            ));
        }
        shows.push(Show {
            name,
            block: e.block.to_string(),
            port: e.port.to_string(),
            range: e.range,
        });
    }
    Ok(Built { sim, feeds, shows })
}

/// `v` (a number, a sequence, a numpy array) as values for input `name`.
fn given_values(v: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(a) = v.extract::<PyReadonlyArray1<'_, f64>>() {
        Ok(a.as_slice()?.to_vec())
    } else if let Ok(x) = v.extract::<f64>() {
        Ok(vec![x])
    } else {
        v.extract::<Vec<f64>>()
    }
}

impl PySim {
    /// Builds `graph` to be stepped (see the module's docs): `dt` overrides
    /// its cycle time (needed when the file gives none), `inputs` gives the
    /// dimension and kind of interface inputs whose inner inputs do not
    /// declare them. An input whose dimension is still unknown takes that
    /// of its first values: the graph is then built at the first `step`.
    pub fn build(
        py: Python<'_>,
        graph: &Graph,
        dt: Option<f64>,
        inputs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PySim> {
        let mut g = graph.clone();
        g.set_times(None, dt).map_err(|e| load_error(py, &e))?;
        let Some(dt) = g.dt else {
            return Err(graph_error(
                py,
                &format!(
                    "{}: the graph gives no `dt`: build(dt=...) with the cycle time (s)",
                    g.source.file
                ),
                Some(&g.source.file),
            ));
        };
        if g.duration.is_none() {
            // one cycle planned: a stepped simulation runs as many as asked
            g.duration = Some(dt);
        }
        if let Some(d) = inputs {
            for k in d.keys() {
                let k: String = k.extract()?;
                if !g.inputs.iter().any(|(n, _)| *n == k) {
                    return Err(graph_error(
                        py,
                        &format!("build(inputs=...): the graph has no input `{k}`"),
                        None,
                    ));
                }
            }
        }
        let mut hints = Vec::new();
        for (name, targets) in &g.inputs {
            let (mut dim, mut kind) = declared(&g, targets);
            if let Some(v) = inputs.map(|d| d.get_item(name)).transpose()?.flatten() {
                let (d, k) = given(py, name, &v)?;
                dim = d.or(dim);
                kind = k.or(kind);
            }
            hints.push((name.clone(), dim, kind.unwrap_or(Kind::Scalar)));
        }
        let known: Option<Vec<(String, usize, Kind)>> = hints
            .iter()
            .map(|h| Some((h.0.clone(), h.1?, h.2)))
            .collect();
        let state = match known {
            Some(dims) => State::Built(assemble(py, g, &dims)?),
            None => State::Pending(g, hints),
        };
        Ok(PySim {
            state: Mutex::new(state),
        })
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

#[pymethods]
impl PySim {
    /// Runs one cycle with `inputs` (a dict: every interface input's values
    /// for this cycle, a number or an array) and returns the interface
    /// outputs of this cycle (a dict of 1-D arrays). Raises RunFault on a
    /// block's fault (the simulation then stays at that cycle).
    #[pyo3(signature = (inputs=None))]
    fn step<'py>(
        &self,
        py: Python<'py>,
        inputs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut given = Vec::new();
        for (k, v) in inputs.into_iter().flat_map(|d| d.iter()) {
            given.push((k.extract::<String>()?, given_values(&v)?));
        }
        let mut state = self.lock();
        if let State::Pending(g, hints) = &*state {
            let mut dims = Vec::new();
            for (name, dim, kind) in hints {
                let d = dim.or_else(|| given.iter().find(|v| v.0 == *name).map(|v| v.1.len()));
                let Some(d) = d else {
                    return Err(graph_error(
                        py,
                        &format!("step: no value for input `{name}`"),
                        None,
                    ));
                };
                dims.push((name.clone(), d, *kind));
            }
            *state = State::Built(assemble(py, g.clone(), &dims)?);
        }
        let State::Built(b) = &mut *state else {
            return Err(pyo3::exceptions::PyRuntimeError::new_err(
                "the simulation is not built",
            ));
        };
        for (name, _) in &given {
            if !b.feeds.iter().any(|f| f.name == *name) {
                let known: Vec<&str> = b.feeds.iter().map(|f| f.name.as_str()).collect();
                return Err(graph_error(
                    py,
                    &format!(
                        "step: no input `{name}`; the inputs are: {}",
                        known.join(", ")
                    ),
                    None,
                ));
            }
        }
        for f in &b.feeds {
            let Some((_, vals)) = given.iter().find(|v| v.0 == f.name) else {
                return Err(graph_error(
                    py,
                    &format!("step: no value for input `{}`", f.name),
                    None,
                ));
            };
            if vals.len() != f.dim {
                return Err(graph_error(
                    py,
                    &format!(
                        "step: input `{}` has {} components, got {}",
                        f.name,
                        f.dim,
                        vals.len()
                    ),
                    None,
                ));
            }
            f.slot
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .copy_from_slice(vals);
        }
        if let Err(fault) = b.sim.step() {
            let log = PyLog::new(b.sim.log().clone(), None);
            return Err(run_fault(py, &fault, fault.to_string(), log));
        }
        let out = PyDict::new(py);
        for s in &b.shows {
            let all = b.sim.output(&s.block, &s.port).unwrap_or(&[]);
            let v = match s.range {
                Some((a, e)) => all.get(a..e).unwrap_or(&[]),
                None => all,
            };
            out.set_item(&s.name, PyArray1::from_slice(py, v))?;
        }
        Ok(out)
    }

    /// The current value of any block's output `block.port` (dotted into
    /// subsystems), as of the last cycle computed.
    fn signal<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let e = Endpoint::parse(name).map_err(|e| graph_error(py, &e.to_string(), None))?;
        let state = self.lock();
        let all = match &*state {
            State::Built(b) => b.sim.output(e.block, e.port),
            State::Pending(..) => None,
        };
        let Some(all) = all else {
            return Err(graph_error(
                py,
                &format!("`{name}` is no block's output (or no cycle ran yet)"),
                None,
            ));
        };
        let v = match e.range {
            Some((a, b)) => all.get(a..b).ok_or_else(|| {
                graph_error(
                    py,
                    &format!("`{name}`: the output has {} components", all.len()),
                    None,
                )
            })?,
            None => all,
        };
        Ok(PyArray1::from_slice(py, v))
    }

    /// Back to cycle 0: every block's initial state, an empty log.
    fn reset(&self) {
        if let State::Built(b) = &mut *self.lock() {
            b.sim.reset();
        }
    }

    /// The time of the next cycle (s): `cycle * dt`.
    #[getter]
    fn time(&self) -> f64 {
        match &*self.lock() {
            State::Built(b) => b.sim.cycle() as f64 * b.sim.dt(),
            State::Pending(..) => 0.0,
        }
    }

    /// The number of cycles run since the start (the next cycle's index).
    #[getter]
    fn cycle(&self) -> usize {
        match &*self.lock() {
            State::Built(b) => b.sim.cycle(),
            State::Pending(..) => 0,
        }
    }

    /// The cycle time (s).
    #[getter]
    fn dt(&self) -> f64 {
        match &*self.lock() {
            State::Built(b) => b.sim.dt(),
            State::Pending(g, _) => g.dt.unwrap_or(f64::NAN),
        }
    }

    /// The interface inputs and their dimensions (None while not known:
    /// the first step gives them).
    #[getter]
    fn inputs(&self) -> Vec<(String, Option<usize>)> {
        match &*self.lock() {
            State::Built(b) => b
                .feeds
                .iter()
                .map(|f| (f.name.clone(), Some(f.dim)))
                .collect(),
            State::Pending(_, hints) => hints.iter().map(|h| (h.0.clone(), h.1)).collect(),
        }
    }

    /// The interface outputs.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        match &*self.lock() {
            State::Built(b) => b.shows.iter().map(|s| s.name.clone()).collect(),
            State::Pending(g, _) => g.outputs.iter().map(|o| o.0.clone()).collect(),
        }
    }

    /// What was recorded so far (the graph's `log`, or every output; the
    /// inputs given are the columns `NAME.value[i]`), as a log.
    #[getter]
    fn log(&self) -> PyLog {
        match &*self.lock() {
            State::Built(b) => PyLog::new(b.sim.log().clone(), None),
            State::Pending(..) => PyLog::new(Default::default(), None),
        }
    }
}
