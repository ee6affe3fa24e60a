//! The compiled modules checked in under `examples/compiled/` (used by
//! `examples/compiled.rs` and `benches/compiled.rs`) are what
//! `fpiac::codegen::module_source` writes today, they compute the engine's
//! signals bit for bit in memory, and a compiled cycle allocates nothing.
//! `UPDATE_COMPILED=1 cargo test --test compiled_modules` rewrites them.

#[path = "common/counting.rs"]
mod counting;
#[rustfmt::skip]
#[path = "../examples/compiled/fig05.rs"]
mod fig05;
#[rustfmt::skip]
#[path = "../examples/compiled/fig13.rs"]
mod fig13;

use counting::{allocations, count_this_thread};
use fpiac::engine::{Graph, Kernel, Simulation};

const MODULES: &[(&str, &str)] = &[
    (
        "examples/compiled/fig13.rs",
        "graphs/fig13_springs_affine.ron",
    ),
    (
        "examples/compiled/fig05.rs",
        "graphs/fig05_corrupted_arm.ron",
    ),
];

#[test]
fn the_checked_in_modules_are_up_to_date() {
    for (module, graph) in MODULES {
        let code = fpiac::codegen::module_source(graph.as_ref()).unwrap();
        if std::env::var("UPDATE_COMPILED").is_ok_and(|v| v == "1") {
            std::fs::write(module, &code).unwrap();
            continue;
        }
        let have = std::fs::read_to_string(module).unwrap();
        assert!(
            have == code,
            "{module} is not what fpiac::codegen::module_source({graph}) writes: UPDATE_COMPILED=1 cargo test --test compiled_modules"
        );
    }
}

fn same_signals<K: Kernel>(graph: &str, make: fn(&Simulation) -> Result<K, String>) {
    let mut engine = Graph::load(graph).unwrap().build().unwrap();
    let mut compiled = engine.clone();
    let mut kernel = make(&compiled).unwrap();
    engine.run().unwrap();
    compiled.run_kernel(&mut kernel).unwrap();
    assert!(engine.log().rows() > 1000);
    assert_eq!(engine.log().to_csv(), compiled.log().to_csv(), "{graph}");
    // after a reset of both, the same run again
    compiled.reset();
    kernel.reset();
    compiled.run_kernel(&mut kernel).unwrap();
    assert_eq!(
        engine.log().to_csv(),
        compiled.log().to_csv(),
        "{graph}, reset"
    );
}

#[test]
fn compiled_modules_compute_the_engines_signals() {
    same_signals(fig13::GRAPH, fig13::Compiled::new);
    same_signals(fig05::GRAPH, fig05::Compiled::new);
}

fn allocations_while_running<K: Kernel>(
    graph: &str,
    make: fn(&Simulation) -> Result<K, String>,
    recording: bool,
) -> usize {
    let mut sim = Graph::load(graph).unwrap().build().unwrap();
    sim.set_recording(recording);
    let mut kernel = make(&sim).unwrap();
    sim.step_kernel(&mut kernel).unwrap();
    count_this_thread();
    let before = allocations();
    sim.run_kernel(&mut kernel).unwrap();
    allocations() - before
}

#[test]
fn a_compiled_cycle_does_not_allocate() {
    for recording in [false, true] {
        assert_eq!(
            allocations_while_running(fig13::GRAPH, fig13::Compiled::new, recording),
            0
        );
        assert_eq!(
            allocations_while_running(fig05::GRAPH, fig05::Compiled::new, recording),
            0
        );
    }
}

#[test]
fn a_module_refuses_a_simulation_of_another_graph() {
    let sim = Graph::load("graphs/fig05_corrupted_arm.ron")
        .unwrap()
        .build()
        .unwrap();
    let e = fig13::Compiled::new(&sim).unwrap_err();
    assert!(
        e.starts_with("the graph's structure differs from the one compiled from `graphs/fig13_springs_affine.ron`: "),
        "{e}"
    );
}
