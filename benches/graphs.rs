//! Per-cycle cost of the five figure graphs (`graphs/fig*.ron`), with
//! logging off and on. Each iteration is a full run (reset, then every
//! cycle); divan's throughput line gives cycles per second.
//!
//! `cargo bench --bench graphs`

use divan::Bencher;
use divan::counter::ItemsCount;
use fpiac::engine::{Graph, Simulation};

fn main() {
    divan::main();
}

const GRAPHS: [&str; 5] = [
    "fig01_fpiac_arm",
    "fig03_fpi_mrac_arm",
    "fig05_corrupted_arm",
    "fig13_springs_affine",
    "fig26_springs_complex",
];

fn load(name: &str) -> Simulation {
    let path = format!("{}/graphs/{name}.ron", env!("CARGO_MANIFEST_DIR"));
    Graph::load(&path).unwrap().build().unwrap()
}

fn bench(bencher: Bencher, name: &str, recording: bool) {
    let mut sim = load(name);
    sim.set_recording(recording);
    // one run first, so that the log's pages are touched before timing
    sim.run().unwrap();
    bencher
        .counter(ItemsCount::new(sim.cycles()))
        .bench_local(|| {
            sim.reset();
            sim.run().unwrap();
        });
}

/// A full run with logging off.
#[divan::bench(args = GRAPHS, sample_count = 20, sample_size = 1)]
fn logging_off(bencher: Bencher, name: &str) {
    bench(bencher, name, false);
}

/// A full run recording every signal.
#[divan::bench(args = GRAPHS, sample_count = 20, sample_size = 1)]
fn logging_on(bencher: Bencher, name: &str) {
    bench(bencher, name, true);
}
