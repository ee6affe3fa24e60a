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
