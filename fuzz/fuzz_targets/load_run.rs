//! Any byte string as a graph file: parse, check, and run 100 cycles. Every
//! error is formatted too (the reports slice source lines). Nothing may
//! panic, hang or exhaust memory.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut graph = match fpiac::engine::Graph::from_ron(text, "fuzz.ron") {
        Ok(g) => g,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let _ = graph.to_dot();
    if graph.dt.is_finite() && graph.dt > 0.0 {
        graph.duration = 100.0 * graph.dt;
    }
    match graph.build() {
        Ok(mut sim) => {
            if let Err(f) = sim.run() {
                let _ = f.to_string();
            }
            let _ = sim.log().to_csv();
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
