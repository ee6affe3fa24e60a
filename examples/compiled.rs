//! A controller embedded in a crate of one's own: the compiled module of
//! Fig. 13 (`examples/compiled/fig13.rs`, written by
//! `fpiac::codegen::module_source` exactly as a `build.rs` would write it
//! into `OUT_DIR`; `tests/compiled_modules.rs` checks it is up to date),
//! run cycle by cycle with the engine's simulation around it.
//!
//! `cargo run --release --example compiled [-- desired.a=5.0]`

#[rustfmt::skip]
#[path = "compiled/fig13.rs"]
mod fig13;

use fpiac::engine::Graph;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // the parameters are run-time values: load them (and any override)
    let mut graph = Graph::load(fig13::GRAPH)?;
    for set in std::env::args().skip(1) {
        let (path, value) = set.split_once('=').ok_or("expected BLOCK.PARAM=VALUE")?;
        graph.set(path, value)?;
    }
    let mut sim = graph.build()?;
    // the structure is fixed: checked here, then the blocks are held by type
    let mut kernel = fig13::Compiled::new(&sim)?;
    // one control cycle at a time, as a controller on hardware would run
    while sim.cycle() < sim.cycles() {
        sim.step_kernel(&mut kernel)?;
    }
    let q = sim.output("plant", "q").ok_or("no plant.q")?;
    println!(
        "{}: {} cycles compiled, plant.q = {q:?} at t = {} s",
        sim.name(),
        sim.cycle(),
        fpiac::engine::round_time(sim.cycle() as f64 * sim.dt())
    );
    Ok(())
}
