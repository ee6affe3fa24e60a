//! Any byte string as a graph file: parse, check, draw, run 100 cycles and
//! write the log as CSV text; every error is formatted too (the reports
//! slice source lines).

use fpiac::engine::Graph;

/// Runs one input; whether a graph was built and ran.
pub fn run(data: &[u8]) -> bool {
    let Ok(text) = std::str::from_utf8(data) else {
        return false;
    };
    match Graph::from_ron(text, "fuzz.ron") {
        Ok(graph) => build_and_run(graph, 100),
        Err(e) => {
            let _ = e.to_string();
            false
        }
    }
}

/// Draws `graph`, builds it and runs `cycles` cycles of its period (a graph
/// without one, a subsystem file, gets 1 ms), formatting every error;
/// whether it was built and ran (to the end or to a fault).
pub fn build_and_run(mut graph: Graph, cycles: u32) -> bool {
    let _ = graph.to_dot();
    let dt = match graph.dt {
        Some(dt) if dt.is_finite() && dt > 0.0 => dt,
        _ => 1e-3,
    };
    graph.dt = Some(dt);
    graph.duration = Some(f64::from(cycles) * dt);
    match graph.build() {
        Ok(mut sim) => {
            let _ = sim.stability_warnings();
            if let Err(f) = sim.run() {
                let _ = f.to_string();
            }
            let _ = sim.log().to_csv();
            true
        }
        Err(e) => {
            let _ = e.to_string();
            false
        }
    }
}
