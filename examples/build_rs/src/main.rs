//! Fig. 13's controller and plant, compiled by `build.rs`, run cycle by
//! cycle; `--set`-like overrides as arguments (`desired.a=5.0`).

mod fig13 {
    include!(concat!(env!("OUT_DIR"), "/fig13.rs"));
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // parameters: run-time values, from the graph file (and overrides)
    let mut graph = fpiac::engine::Graph::load(fig13::GRAPH)?;
    for set in std::env::args().skip(1) {
        let (path, value) = set.split_once('=').ok_or("expected BLOCK.PARAM=VALUE")?;
        graph.set(path, value)?;
    }
    let mut sim = graph.build()?;
    // structure: fixed at compile time, checked against the loaded graph
    let mut kernel = fig13::Compiled::new(&sim)?;
    while sim.cycle() < sim.cycles() {
        sim.step_kernel(&mut kernel)?;
    }
    let q = sim.output("plant", "q").ok_or("no plant.q")?;
    println!("{} cycles compiled, plant.q = {q:?}", sim.cycle());
    Ok(())
}
