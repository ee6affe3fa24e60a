//! The hand-fused baselines of `benches/common/fused.rs` (used by
//! `benches/ratio.rs`) compute the same signals as the graphs they stand
//! for, over the full run: every recorded column, every cycle, within
//! `|fused - graph| <= 1e-12 * max(1, |graph|)` (relative above 1, absolute
//! below). In practice they agree to the bit: the baselines perform the
//! same floating-point operations in the same order. So does the fused loop cut into
//! ideal blocks and run by the engine (`benches/common/ideal_fig13.rs`,
//! `benches/common/ideal_fig05.rs`).

#[path = "../benches/common/fused.rs"]
mod fused;
#[path = "../benches/common/ideal_fig05.rs"]
mod ideal_fig05;
#[path = "../benches/common/ideal_fig13.rs"]
mod ideal_fig13;
#[path = "../benches/common/static_step.rs"]
mod static_step;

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

#[test]
fn fig13_ideal_blocks_in_the_engine_match_the_hand_fused_loop() {
    let mut f = fused::Fig13::new();
    let mut rows = Vec::new();
    f.run(|r| rows.push(*r)).unwrap();
    compare_with(
        "ideal_fig13",
        ideal_fig13::ideal_fig13(),
        &fused::FIG13_COLUMNS,
        &rows,
    );
}

#[test]
fn fig13_ideal_blocks_without_the_engine_match_the_engine() {
    fn check<C: static_step::Call>() {
        let mut s = ideal_fig13::StaticIdeal::<C>::new();
        let mut rows = Vec::new();
        s.run(|r| rows.push(*r)).unwrap();
        compare_with(
            "ideal_fig13",
            ideal_fig13::ideal_fig13(),
            &ideal_fig13::IDEAL_COLUMNS,
            &rows,
        );
        s.reset();
        let mut again = Vec::new();
        s.run(|r| again.push(*r)).unwrap();
        assert_eq!(rows, again);
    }
    check::<static_step::Inlined>();
    check::<static_step::Called>();
}

#[test]
fn fig05_ideal_blocks_in_the_engine_match_the_hand_fused_loop() {
    let mut f = fused::Fig05::new();
    let mut rows = Vec::new();
    f.run(|r| rows.push(*r)).unwrap();
    compare_with(
        "ideal_fig05",
        ideal_fig05::ideal_fig05(),
        &fused::FIG05_COLUMNS,
        &rows,
    );
}

#[test]
fn fig05_ideal_blocks_without_the_engine_match_the_engine() {
    fn check<C: static_step::Call>() {
        let mut s = ideal_fig05::StaticIdeal05::<C>::new();
        let mut rows = Vec::new();
        s.run(|r| rows.push(*r)).unwrap();
        compare_with(
            "ideal_fig05",
            ideal_fig05::ideal_fig05(),
            &ideal_fig05::IDEAL05_COLUMNS,
            &rows,
        );
    }
    check::<static_step::Inlined>();
    check::<static_step::Called>();
}
