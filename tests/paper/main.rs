//! The paper's simulations: golden files of every figure configuration
//! (`golden.rs`) and the paper's claims as assertions on measured signals
//! (`claims.rs`).

mod claims;
mod configs;
mod golden;
#[path = "../common/golden.rs"]
mod golden_table;

pub use configs::{CONFIGS, Config};
use fpiac::engine::{Graph, RunFault, SignalLog};

/// Loads `graphs/<graph>.ron` with the overrides `set`.
pub fn graph(graph: &str, set: &[&str]) -> Graph {
    let mut g = Graph::load(format!("graphs/{graph}.ron")).unwrap();
    for s in set {
        let (path, value) = s.split_once('=').unwrap();
        g.set(path, value).unwrap();
    }
    g
}

/// Runs a configuration to its end (or its fault) and returns the log.
pub fn run(graph_name: &str, set: &[&str]) -> (SignalLog, Option<RunFault>) {
    let mut sim = graph(graph_name, set).build().unwrap();
    let fault = sim.run().err();
    (sim.log().clone(), fault)
}

/// Column `name` restricted to `t0 <= t < t1`.
pub fn window(log: &SignalLog, name: &str, t0: f64, t1: f64) -> Vec<f64> {
    let t = log.time();
    let v = log
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}"));
    t.iter()
        .zip(v)
        .filter(|(t, _)| **t >= t0 - 1e-9 && **t < t1 - 1e-9)
        .map(|(_, v)| v)
        .collect()
}

/// `(min, max)` of a slice.
pub fn range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        })
}
