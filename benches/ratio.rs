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
//! It also times Fig. 13 against the same blocks without the engine
//! (`common/static_fig13.rs`), the hand-fused loop cut into ideal blocks
//! run by the engine (`common/ideal_fig13.rs`, `common/ideal_fig05.rs`)
//! against the fused loop, and each block's marginal cost in the graph.
//!
//! `cargo bench --bench ratio` (`FPIAC_PERF_DOCS=1` writes docs/perf/ratio.csv:
//! rows Fig. 13, Fig. 5, then Fig. 13 graph / static dispatch, Fig. 13
//! ideal blocks in the engine, called statically and inlined, and the same
//! three for Fig. 5, each against the hand-fused loop, in the same three
//! columns;
//! marginal.csv: one row per Fig. 13 block in graph order)

#[path = "common/fused.rs"]
mod fused;
#[path = "common/ideal_fig05.rs"]
mod ideal_fig05;
#[path = "common/ideal_fig13.rs"]
mod ideal_fig13;
#[path = "common/static_fig13.rs"]
mod static_fig13;
#[path = "common/static_step.rs"]
mod static_step;
#[path = "common/timing.rs"]
mod timing;

use fpiac::engine::{Graph, Simulation};
use timing::{median, seconds};

/// Alternating rounds (`FPIAC_ROUNDS` overrides, e.g. 1 under callgrind).
fn rounds() -> usize {
    std::env::var("FPIAC_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(31)
}

fn load(name: &str) -> Simulation {
    let path = format!("{}/graphs/{name}.ron", env!("CARGO_MANIFEST_DIR"));
    Graph::load(&path).unwrap().build().unwrap()
}

fn graph_run(sim: &mut Simulation) -> f64 {
    seconds(|| {
        sim.reset();
        sim.run().unwrap();
    })
}

/// Median graph and fused times per cycle (ns) and the median ratio.
fn compare(name: &str, fused_run: impl FnMut() -> f64) -> (f64, f64, f64) {
    let mut sim = load(name);
    sim.set_recording(false);
    let cycles = sim.cycles() as f64;
    alternate(cycles, || graph_run(&mut sim), fused_run)
}

/// Runs `a` and `b` alternately `rounds()` times (after one warm-up each):
/// median times per cycle (ns) of each and the median ratio `a / b`.
fn alternate(
    cycles: f64,
    mut a: impl FnMut() -> f64,
    mut b: impl FnMut() -> f64,
) -> (f64, f64, f64) {
    a();
    b();
    let (mut ta, mut tb, mut r) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds() {
        let x = a();
        let y = b();
        ta.push(x / cycles * 1e9);
        tb.push(y / cycles * 1e9);
        r.push(x / y);
    }
    (median(&mut ta), median(&mut tb), median(&mut r))
}

/// The ideal blocks without the engine, called as `C` says, alternated with
/// the fused loop: `[static, fused, static / fused]` (ns per cycle).
fn ideal_floor<C: static_step::Call>(fused: &mut fused::Fig13) -> Vec<f64> {
    let mut st = ideal_fig13::StaticIdeal::<C>::new();
    let (a, b, r) = alternate(
        st.cycles as f64,
        || {
            seconds(|| {
                st.reset();
                st.run(|r| {
                    std::hint::black_box(r);
                })
                .unwrap();
            })
        },
        || fused13(fused),
    );
    vec![a, b, r]
}

/// [`ideal_floor`] for the Fig. 5 blocks.
fn ideal_floor05<C: static_step::Call>(fused: &mut fused::Fig05) -> Vec<f64> {
    let mut st = ideal_fig05::StaticIdeal05::<C>::new();
    let (a, b, r) = alternate(
        st.cycles as f64,
        || {
            seconds(|| {
                st.reset();
                st.run(|r| {
                    std::hint::black_box(r);
                })
                .unwrap();
            })
        },
        || fused05(fused),
    );
    vec![a, b, r]
}

/// One full run of the Fig. 13 baseline (s).
fn fused13(f: &mut fused::Fig13) -> f64 {
    seconds(|| {
        f.reset();
        f.run(|r| {
            std::hint::black_box(r);
        })
        .unwrap();
    })
}

/// One full run of the Fig. 5 baseline (s).
fn fused05(f: &mut fused::Fig05) -> f64 {
    seconds(|| {
        f.reset();
        f.run(|r| {
            std::hint::black_box(r);
        })
        .unwrap();
    })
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
            block: b.block.clone(),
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
        let cycles = plain.cycles() as f64;
        let (tw, tp, _) = alternate(cycles, || graph_run(&mut with), || graph_run(&mut plain));
        out.push((b.name.clone(), tw - tp));
    }
    out
}

fn verdict(ok: bool) -> &'static str {
    if ok { "met" } else { "NOT met" }
}

fn main() {
    println!(
        "graph / hand-fused, logging off, medians of {} alternating runs",
        rounds()
    );
    let mut rows = Vec::new();
    let mut f13 = fused::Fig13::new();
    let (g13, h13, r13) = compare("fig13_springs_affine", || fused13(&mut f13));
    let mut f05 = fused::Fig05::new();
    let (g05, h05, r05) = compare("fig05_corrupted_arm", || fused05(&mut f05));
    for (name, g, h, r) in [("fig13", g13, h13, r13), ("fig05", g05, h05, r05)] {
        println!(
            "{name}: graph {g:7.1} ns/cycle, hand-fused {h:7.1} ns/cycle, ratio {r:.3} (target <= 1.2: {})",
            verdict(r <= 1.2)
        );
        rows.push(vec![g, h, r]);
    }
    // where the ratio goes: the same blocks without the engine, alternated
    // with the graph itself
    let mut st = static_fig13::StaticFig13::new();
    let mut sim13 = load("fig13_springs_affine");
    sim13.set_recording(false);
    let (g13b, s13, rgs) = alternate(
        st.cycles as f64,
        || graph_run(&mut sim13),
        || {
            seconds(|| {
                st.reset();
                st.run(|r| {
                    std::hint::black_box(r);
                })
                .unwrap();
            })
        },
    );
    println!(
        "fig13 graph {g13b:7.1} ns/cycle, static dispatch (the same blocks, no engine) {s13:7.1} ns/cycle: graph / static {rgs:.3}"
    );
    rows.push(vec![g13b, s13, rgs]);
    // the floor of a graph of dynamically dispatched blocks: the fused
    // loop's own stages as blocks, run by the engine
    let mut ideal = ideal_fig13::ideal_fig13().build().unwrap();
    ideal.set_recording(false);
    let mut f13b = fused::Fig13::new();
    let (i13, h13b, rif) = alternate(
        ideal.cycles() as f64,
        || graph_run(&mut ideal),
        || fused13(&mut f13b),
    );
    println!(
        "fig13 ideal blocks in the engine {i13:7.1} ns/cycle, hand-fused {h13b:7.1} ns/cycle: ideal / hand-fused {rif:.3}"
    );
    rows.push(vec![i13, h13b, rif]);
    // the same floor for Fig. 5
    let mut ideal05 = ideal_fig05::ideal_fig05().build().unwrap();
    ideal05.set_recording(false);
    let mut f05b = fused::Fig05::new();
    let (i05, h05b, rif05) = alternate(
        ideal05.cycles() as f64,
        || graph_run(&mut ideal05),
        || fused05(&mut f05b),
    );
    println!(
        "fig05 ideal blocks in the engine {i05:7.1} ns/cycle, hand-fused {h05b:7.1} ns/cycle: ideal / hand-fused {rif05:.3}"
    );
    // ... and the Fig. 13 blocks without the engine: called, then inlined
    let called = ideal_floor::<static_step::Called>(&mut f13b);
    println!(
        "fig13 ideal blocks called statically {:7.1} ns/cycle, hand-fused {:7.1} ns/cycle: {:.3}",
        called[0], called[1], called[2]
    );
    rows.push(called);
    let inlined = ideal_floor::<static_step::Inlined>(&mut f13b);
    println!(
        "fig13 ideal blocks inlined            {:7.1} ns/cycle, hand-fused {:7.1} ns/cycle: {:.3}",
        inlined[0], inlined[1], inlined[2]
    );
    rows.push(inlined);
    rows.push(vec![i05, h05b, rif05]);
    let called05 = ideal_floor05::<static_step::Called>(&mut f05b);
    println!(
        "fig05 ideal blocks called statically {:7.1} ns/cycle, hand-fused {:7.1} ns/cycle: {:.3}",
        called05[0], called05[1], called05[2]
    );
    rows.push(called05);
    let inlined05 = ideal_floor05::<static_step::Inlined>(&mut f05b);
    println!(
        "fig05 ideal blocks inlined            {:7.1} ns/cycle, hand-fused {:7.1} ns/cycle: {:.3}",
        inlined05[0], inlined05[1], inlined05[2]
    );
    rows.push(inlined05);
    // each block's cost in context: the graph with a second copy of the
    // block (same inputs, outputs unused) minus the graph, for the figure's
    // graph and for the ideal blocks
    println!("fig13, marginal cost of each block (a copy added; logging off), graph / ideal:");
    let path = format!(
        "{}/graphs/fig13_springs_affine.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    let real = marginal_costs(&Graph::load(&path).unwrap());
    let ideal = marginal_costs(&ideal_fig13::ideal_fig13());
    let mut marginal = Vec::new();
    for (name, ns) in &real {
        let i = ideal
            .iter()
            .find(|(n, _)| n == name)
            .map_or(f64::NAN, |(_, v)| *v);
        println!("  {name:15} {ns:6.1} / {i:6.1} ns/cycle");
        marginal.push(vec![*ns, i]);
    }
    timing::write_csv(
        "marginal.csv",
        "fig13_block_ns_per_cycle,ideal_block_ns_per_cycle",
        &marginal,
    );
    let rate = 1e9 / g13;
    println!(
        "fig13 logging off: {:.3} M cycles/s (target >= 1 M: {})",
        rate / 1e6,
        verdict(rate >= 1e6)
    );

    println!("logging on / off, medians of {} alternating runs", rounds());
    let mut log_rows = Vec::new();
    for name in [
        "fig01_fpiac_arm",
        "fig03_fpi_mrac_arm",
        "fig05_corrupted_arm",
        "fig13_springs_affine",
        "fig26_springs_complex",
    ] {
        let mut off = load(name);
        off.set_recording(false);
        let mut on = load(name);
        let cycles = on.cycles() as f64;
        graph_run(&mut on);
        graph_run(&mut off);
        let (mut a, mut b, mut r) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..rounds() {
            let ton = graph_run(&mut on);
            let toff = graph_run(&mut off);
            a.push(ton / cycles * 1e9);
            b.push(toff / cycles * 1e9);
            r.push(ton / toff);
        }
        let (a, b, r) = (median(&mut a), median(&mut b), median(&mut r));
        println!(
            "{name}: on {a:7.1} ns/cycle, off {b:7.1} ns/cycle, ratio {r:.3} (target <= 2: {})",
            verdict(r <= 2.0)
        );
        log_rows.push(vec![a, b, r]);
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
