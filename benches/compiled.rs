//! Compiled graph versus hand-fused loop (issue 16), in the same run:
//! Fig. 13 and Fig. 5, logging off, the compiled modules of
//! `examples/compiled/` (the figures' graphs as they are, tracking-error
//! helpers included, which the fused loops do not compute) against
//! `common/fused.rs`; the engine's graph against the same loop for
//! reference, and the floor of the graph's semantics (the fused loops doing
//! the graph's work besides: every signal in the buffer and checked,
//! `run_as_graph`) against the fused loops and against the compiled
//! graphs. Medians of `FPIAC_ROUNDS` (default 21) alternating rounds.
//!
//! `cargo bench --bench compiled`

#[rustfmt::skip]
#[path = "../examples/compiled/fig05.rs"]
mod fig05;
#[rustfmt::skip]
#[path = "../examples/compiled/fig13.rs"]
mod fig13;
#[path = "common/fused.rs"]
mod fused;
#[path = "common/timing.rs"]
mod timing;

use fpiac::engine::{Kernel, Simulation};
use timing::{alternate, rounds, seconds};

/// A figure's graph with logging off.
fn load(name: &str) -> Simulation {
    let mut sim = timing::load(name);
    sim.set_recording(false);
    sim
}

/// One full run from cycle 0 (s) of the compiled schedule.
fn compiled<K: Kernel>(sim: &mut Simulation, kernel: &mut K) -> f64 {
    seconds(|| {
        sim.reset();
        kernel.reset();
        sim.run_kernel(kernel).unwrap();
    })
}

macro_rules! fused_time {
    ($f:expr) => {
        || {
            seconds(|| {
                $f.reset();
                $f.run(|r| {
                    std::hint::black_box(r);
                })
                .unwrap();
            })
        }
    };
}

macro_rules! as_graph {
    ($f:expr) => {
        || {
            seconds(|| {
                $f.reset();
                $f.run_as_graph(f64::INFINITY, |s| {
                    std::hint::black_box(s);
                })
                .unwrap();
            })
        }
    };
}

fn main() {
    println!(
        "compiled / hand-fused, logging off, medians of {} alternating rounds",
        rounds(21)
    );
    let mut s13 = load("fig13_springs_affine");
    let mut k13 = fig13::Compiled::new(&s13).unwrap();
    let mut f13 = fused::Fig13::new();
    let n13 = s13.cycles() as f64;
    let (c, h, r) = alternate(
        rounds(21),
        n13,
        || compiled(&mut s13, &mut k13),
        fused_time!(f13),
    );
    println!("fig13: compiled {c:.1} ns/cycle, hand-fused {h:.1} ns/cycle, ratio {r:.3}");
    let mut s05 = load("fig05_corrupted_arm");
    let mut k05 = fig05::Compiled::new(&s05).unwrap();
    let mut f05 = fused::Fig05::new();
    let n05 = s05.cycles() as f64;
    let (c, h, r) = alternate(
        rounds(21),
        n05,
        || compiled(&mut s05, &mut k05),
        fused_time!(f05),
    );
    println!("fig05: compiled {c:.1} ns/cycle, hand-fused {h:.1} ns/cycle, ratio {r:.3}");
    // the floor of the graph's semantics: the fused loops doing the graph's
    // work besides (every signal in the buffer, checked; `run_as_graph`)
    let mut g13 = fused::Fig13::new();
    let (g, h, r) = alternate(rounds(21), n13, as_graph!(g13), fused_time!(f13));
    println!(
        "fig13: hand-fused as the graph {g:.1} ns/cycle, hand-fused {h:.1} ns/cycle, ratio {r:.3}"
    );
    let mut g05 = fused::Fig05::new();
    let (g, h, r) = alternate(rounds(21), n05, as_graph!(g05), fused_time!(f05));
    println!(
        "fig05: hand-fused as the graph {g:.1} ns/cycle, hand-fused {h:.1} ns/cycle, ratio {r:.3}"
    );
    // the compiled graphs against that floor directly
    let (c, g, r) = alternate(
        rounds(21),
        n13,
        || compiled(&mut s13, &mut k13),
        as_graph!(g13),
    );
    println!(
        "fig13: compiled {c:.1} ns/cycle, hand-fused as the graph {g:.1} ns/cycle, ratio {r:.3}"
    );
    let (c, g, r) = alternate(
        rounds(21),
        n05,
        || compiled(&mut s05, &mut k05),
        as_graph!(g05),
    );
    println!(
        "fig05: compiled {c:.1} ns/cycle, hand-fused as the graph {g:.1} ns/cycle, ratio {r:.3}"
    );
    for (name, fig) in [
        ("fig13", "fig13_springs_affine"),
        ("fig05", "fig05_corrupted_arm"),
    ] {
        let mut a = load(fig);
        let mut b = load(fig);
        let mut k: Box<dyn FnMut() -> f64> = if name == "fig13" {
            let mut kern = fig13::Compiled::new(&b).unwrap();
            Box::new(move || compiled(&mut b, &mut kern))
        } else {
            let mut kern = fig05::Compiled::new(&b).unwrap();
            Box::new(move || compiled(&mut b, &mut kern))
        };
        let n = a.cycles() as f64;
        let (g, c, r) = alternate(
            rounds(21),
            n,
            || {
                seconds(|| {
                    a.reset();
                    a.run().unwrap();
                })
            },
            &mut k,
        );
        println!(
            "{name}: engine {g:.1} ns/cycle, compiled {c:.1} ns/cycle, engine / compiled {r:.3}"
        );
    }
}
