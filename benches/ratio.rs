//! Graph versus hand-fused loop, measured in the same run, and the speed
//! targets of issue #5:
//!
//! - graph / hand-fused <= 1.2 for Fig. 13 and Fig. 5 (logging off);
//! - Fig. 13 with logging off >= 1e6 cycles per second;
//! - logging every signal costs at most 2x (every figure graph).
//!
//! Graph and baseline runs alternate, `ROUNDS` times; medians are printed
//! (the machine is shared, so single runs are noisy).
//!
//! It also times Fig. 13 against its compiled form (the same blocks without
//! the engine, `examples/compiled/fig13.rs`, `fpiac compile`; the compiled
//! forms against the fused loops are `benches/compiled.rs`), and each
//! block's marginal cost in the graph.
//!
//! `cargo bench --bench ratio` (`FPIAC_PERF_DOCS=1` writes docs/perf/ratio.csv:
//! rows Fig. 13, Fig. 5, then Fig. 13 graph / compiled, in the same three
//! columns; marginal.csv: one row per Fig. 13 block in graph order)

#[path = "common/fused.rs"]
mod fused;
#[rustfmt::skip]
#[path = "../examples/compiled/fig13.rs"]
mod compiled_fig13;
#[path = "common/timing.rs"]
mod timing;

use fpiac::engine::{Graph, Simulation};
use timing::{alternate, load, rounds, seconds};

/// A figure's graph with logging off.
fn figure(name: &str) -> Simulation {
    let mut sim = load(name);
    sim.set_recording(false);
    sim
}

/// What the bench times: one full run from cycle 0, signals discarded.
trait Workload {
    /// Cycles of one run.
    fn cycles(&self) -> usize;
    /// One full run, after a reset.
    fn run_once(&mut self);
}

impl Workload for Simulation {
    fn cycles(&self) -> usize {
        Simulation::cycles(self)
    }
    fn run_once(&mut self) {
        self.reset();
        self.run().unwrap();
    }
}

/// [`Workload`] for the hand-written loops, which hand each cycle's
/// signals to a sink.
macro_rules! sink_workload {
    ($(impl<$g:ident: $b:path>)? for $t:ty) => {
        impl$(<$g: $b>)? Workload for $t {
            fn cycles(&self) -> usize {
                self.cycles
            }
            fn run_once(&mut self) {
                self.reset();
                self.run(|r| {
                    std::hint::black_box(r);
                })
                .unwrap();
            }
        }
    };
}

sink_workload!(for fused::Fig13);
sink_workload!(for fused::Fig05);
/// The compiled Fig. 13: its simulation and its kernel.
struct Compiled13(Simulation, compiled_fig13::Compiled);

impl Workload for Compiled13 {
    fn cycles(&self) -> usize {
        self.0.cycles()
    }
    fn run_once(&mut self) {
        self.0.reset();
        fpiac::engine::Kernel::reset(&mut self.1);
        self.0.run_kernel(&mut self.1).unwrap();
    }
}

/// One run of `w` (s).
fn time(w: &mut impl Workload) -> f64 {
    seconds(|| w.run_once())
}

/// `a` and `b` alternated (see [`alternate`]): `[a, b, a / b]`, medians of
/// ns per cycle and of the ratio.
fn against(a: &mut impl Workload, b: &mut impl Workload) -> Vec<f64> {
    let cycles = a.cycles() as f64;
    let (x, y, r) = alternate(rounds(31), cycles, || time(a), || time(b));
    vec![x, y, r]
}

/// Each block's marginal cost in `base` (ns per cycle): the graph with a
/// second copy of the block (same inputs, outputs unused) minus the graph,
/// alternated.
fn marginal_costs(base: &Graph) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for b in &base.blocks {
        let mut g = base.clone();
        let copy = format!("{}_copy", b.name);
        g.blocks.push(fpiac::engine::NamedBlock {
            name: copy.clone(),
            node: b.node.clone(),
        });
        let prefix = format!("{}.", b.name);
        let extra: Vec<_> = base
            .wires
            .iter()
            .filter_map(|w| {
                let port = w.to.strip_prefix(&prefix)?;
                Some((w.from.clone(), format!("{copy}.{port}")))
            })
            .collect();
        for (from, to) in extra {
            g.connect(&from, &to);
        }
        let mut with = g.build().unwrap();
        with.set_recording(false);
        let mut plain = base.clone().build().unwrap();
        plain.set_recording(false);
        let t = against(&mut with, &mut plain);
        out.push((b.name.clone(), t[0] - t[1]));
    }
    out
}

fn verdict(ok: bool) -> &'static str {
    if ok { "met" } else { "NOT met" }
}

fn main() {
    println!(
        "graph / hand-fused, logging off, medians of {} alternating runs",
        rounds(31)
    );
    let mut rows = Vec::new();
    let mut f13 = fused::Fig13::new();
    let mut f05 = fused::Fig05::new();
    let r13 = against(&mut figure("fig13_springs_affine"), &mut f13);
    let r05 = against(&mut figure("fig05_corrupted_arm"), &mut f05);
    let g13 = r13[0];
    for (name, t) in [("fig13", r13), ("fig05", r05)] {
        let (g, h, r) = (t[0], t[1], t[2]);
        println!(
            "{name}: graph {g:7.1} ns/cycle, hand-fused {h:7.1} ns/cycle, ratio {r:.3} (target <= 1.2: {})",
            verdict(r <= 1.2)
        );
        rows.push(t);
    }
    // subsystems are flattened at build: the figures with their controller
    // as a subsystem file cost what the flat figures cost
    for (flat, composed) in [
        ("fig13_springs_affine", "fig13"),
        ("fig05_corrupted_arm", "fig05"),
    ] {
        let mut nested = fpiac::engine::Graph::load(format!(
            "tests/engine/graphs/subsystems/{composed}_composed.ron"
        ))
        .unwrap()
        .build()
        .unwrap();
        nested.set_recording(false);
        let t = against(&mut nested, &mut figure(flat));
        println!(
            "{composed}: controller as a subsystem {:7.1} ns/cycle, flat {:7.1} ns/cycle, ratio {:.3}",
            t[0], t[1], t[2]
        );
    }
    // where the ratio goes: the same blocks without the engine (compiled),
    // alternated with the graph itself
    let sim = figure("fig13_springs_affine");
    let kernel = compiled_fig13::Compiled::new(&sim).unwrap();
    let t = against(
        &mut figure("fig13_springs_affine"),
        &mut Compiled13(sim, kernel),
    );
    println!(
        "fig13 graph {:7.1} ns/cycle, compiled (the same blocks, no engine) {:7.1} ns/cycle: graph / compiled {:.3}",
        t[0], t[1], t[2]
    );
    rows.push(t);
    // each block's cost in context: the graph with a second copy of the
    // block (same inputs, outputs unused) minus the graph
    println!("fig13, marginal cost of each block (a copy added; logging off):");
    let path = format!(
        "{}/graphs/fig13_springs_affine.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut marginal = Vec::new();
    for (name, ns) in marginal_costs(&Graph::load(&path).unwrap()) {
        println!("  {name:15} {ns:6.1} ns/cycle");
        marginal.push(vec![ns]);
    }
    timing::write_csv("marginal.csv", "fig13_block_ns_per_cycle", &marginal);
    let rate = 1e9 / g13;
    println!(
        "fig13 logging off: {:.3} M cycles/s (target >= 1 M: {})",
        rate / 1e6,
        verdict(rate >= 1e6)
    );

    println!(
        "logging on / off, medians of {} alternating runs",
        rounds(31)
    );
    let mut log_rows = Vec::new();
    for name in [
        "fig01_fpiac_arm",
        "fig03_fpi_mrac_arm",
        "fig05_corrupted_arm",
        "fig13_springs_affine",
        "fig26_springs_complex",
    ] {
        let t = against(&mut load(name), &mut figure(name));
        let (a, b, r) = (t[0], t[1], t[2]);
        println!(
            "{name}: on {a:7.1} ns/cycle, off {b:7.1} ns/cycle, ratio {r:.3} (target <= 2: {})",
            verdict(r <= 2.0)
        );
        log_rows.push(t);
    }
    let p = timing::write_csv(
        "ratio.csv",
        "graph_ns_per_cycle,fused_ns_per_cycle,ratio",
        &rows,
    );
    timing::write_csv(
        "logging.csv",
        "on_ns_per_cycle,off_ns_per_cycle,ratio",
        &log_rows,
    );
    println!("series written under {}", p.parent().unwrap().display());
}
