//! Tests of the engine, mirroring `src/engine`; each test is paired with a
//! small graph file under `tests/engine/graphs/`.

mod dot;
mod errors;
mod external_block;
mod feedback;
mod graph;
mod log;
mod overrides;
mod probe;
mod rates;
mod subsystems;

use fpiac::engine::Graph;

/// The full report of loading and checking a graph file that must fail.
pub fn load_error(name: &str) -> String {
    let path = format!("tests/engine/graphs/{name}.ron");
    match Graph::load(&path).and_then(|g| g.build().map(|_| ())) {
        Ok(()) => panic!("{path} was accepted"),
        Err(e) => e.to_string(),
    }
}
