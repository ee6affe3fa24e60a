//! The hand-fused baselines of `benches/common/fused.rs` (used by
//! `benches/ratio.rs`) compute the same signals as the graphs they stand
//! for, over the full run: every recorded column, every cycle, within
//! `|fused - graph| <= 1e-12 * max(1, |graph|)` (relative above 1, absolute
//! below). In practice they agree to the bit: the baselines perform the
//! same floating-point operations in the same order.

#[path = "../benches/common/fused.rs"]
mod fused;

use fpiac::engine::Graph;

fn compare<const W: usize>(graph: &str, columns: &[&str; W], rows: &[[f64; W]]) {
    compare_with(graph, Graph::load(graph).unwrap(), columns, rows);
}

fn compare_with<const W: usize>(graph: &str, g: Graph, columns: &[&str; W], rows: &[[f64; W]]) {
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    let log = sim.log();
    assert_eq!(log.rows(), rows.len(), "{graph}: number of cycles");
    for (c, name) in columns.iter().enumerate() {
        let want = log
            .column(name)
            .unwrap_or_else(|| panic!("{graph}: no column {name}"));
        for (k, (w, row)) in want.iter().zip(rows).enumerate() {
            let got = row[c];
            assert!(
                (got - w).abs() <= 1e-12 * w.abs().max(1.0),
                "{graph}: {name} at cycle {k}: fused {got} vs graph {w}"
            );
        }
    }
}

#[test]
fn fig13_hand_fused_matches_the_graph() {
    let mut f = fused::Fig13::new();
    let mut rows = Vec::new();
    f.run(|r| rows.push(*r)).unwrap();
    compare(
        "graphs/fig13_springs_affine.ron",
        &fused::FIG13_COLUMNS,
        &rows,
    );
    // a reset gives the same run again
    f.reset();
    let mut again = Vec::new();
    f.run(|r| again.push(*r)).unwrap();
    assert_eq!(rows, again);
}

#[test]
fn fig05_hand_fused_matches_the_graph() {
    let mut f = fused::Fig05::new();
    let mut rows = Vec::new();
    f.run(|r| rows.push(*r)).unwrap();
    compare(
        "graphs/fig05_corrupted_arm.ron",
        &fused::FIG05_COLUMNS,
        &rows,
    );
}

#[rustfmt::skip]
#[path = "../examples/compiled/fig13.rs"]
#[allow(dead_code)]
mod compiled_fig13;
#[rustfmt::skip]
#[path = "../examples/compiled/fig05.rs"]
#[allow(dead_code)]
mod compiled_fig05;

use fpiac::engine::{Cycle, Kernel, Simulation};

/// Drives `kernel` (the compiled `sim`) beside `run` (a fused loop's
/// `run_as_graph`, handing each cycle's buffer to the closure it gets):
/// the buffers are the same to the bit, every cycle, for the whole run.
fn the_graphs_buffer_every_cycle(
    sim: &Simulation,
    mut kernel: impl Kernel,
    run: impl FnOnce(&mut dyn FnMut(&[f64])) -> Result<(), String>,
) {
    let mut buf = vec![0.0; sim.layout().signal_len];
    let mut k = 0;
    run(&mut |s: &[f64]| {
        let c = Cycle::new(k, sim.dt());
        kernel.outputs(&c, &mut buf).unwrap();
        assert_eq!(s.len(), buf.len());
        for (i, (a, b)) in s.iter().zip(&buf).enumerate() {
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "cycle {k}, signal {i}: fused {a}, graph {b}"
            );
        }
        kernel.updates(&c, &buf).unwrap();
        k += 1;
    })
    .unwrap();
    assert_eq!(k, sim.cycles());
}

fn built(graph: &str) -> Simulation {
    Graph::load(graph).unwrap().build().unwrap()
}

/// The fused loop run as the graph (`run_as_graph`: every signal of the
/// buffer, checked) hands over the compiled graph's buffer to the bit,
/// every cycle, so the floor it measures does the graph's work.
#[test]
fn fig13_hand_fused_as_the_graph_gives_the_graphs_buffer() {
    let sim = built("graphs/fig13_springs_affine.ron");
    let mut f = fused::Fig13::new();
    let kernel = compiled_fig13::Compiled::new(&sim).unwrap();
    the_graphs_buffer_every_cycle(&sim, kernel, |check| {
        f.run_as_graph(f64::INFINITY, |s| check(s))
    });
    // the check is there: a limit below the signals stops the loop
    f.reset();
    let err = f.run_as_graph(2.0, |_| {}).unwrap_err();
    assert!(err.contains("cycle 0"), "{err}");
}

/// As the Fig. 13 test, for Fig. 5.
#[test]
fn fig05_hand_fused_as_the_graph_gives_the_graphs_buffer() {
    let sim = built("graphs/fig05_corrupted_arm.ron");
    let mut f = fused::Fig05::new();
    let kernel = compiled_fig05::Compiled::new(&sim).unwrap();
    the_graphs_buffer_every_cycle(&sim, kernel, |check| {
        f.run_as_graph(f64::INFINITY, |s| check(s))
    });
    f.reset();
    let err = f.run_as_graph(0.5, |_| {}).unwrap_err();
    assert!(err.contains("cycle 0"), "{err}");
}
