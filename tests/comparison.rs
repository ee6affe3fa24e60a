//! The controller comparison (`graphs/comparison/`, `docs/COMPARISON.md`):
//! golden files of every controller's graph on both robots, and the claims
//! of the comparison's verdict, computed from the same runs.
//!
//! Golden files: every graph is run as written, downsampled to every 50th
//! cycle, and compared with `tests/golden/comparison_<name>.csv` column by
//! column: `|actual - golden| <= abs + 1e-9 |golden|` with `abs` 1e-9 for
//! coordinates, errors, sliding variables and estimates and 1e-6 for
//! torques (the tolerances of `tests/robots.rs`: room for another
//! platform's `sin` and `cos`, not for a change of an equation).
//! `UPDATE_GOLDEN=1 cargo test --test comparison` rewrites the files
//! (inspect the diffs).

#[path = "common/golden.rs"]
mod golden_table;

use fpiac::engine::{Graph, SignalLog};

const LAWS: [&str; 5] = [
    "computed_torque",
    "pd_gravity",
    "pid",
    "slotine_li",
    "sliding_mode",
];

const SIGNALS: &[&str] = &[
    "plant.q",
    "tracking_error.y",
    "controller.u",
    "controller.s",
    "controller.theta",
    "model.u",
];

const STRIDE: usize = 50;

fn run(graph: &str, set: &[(&str, &str)]) -> SignalLog {
    let mut g = Graph::load(graph).unwrap();
    for (p, v) in set {
        g.set(p, v).unwrap();
    }
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    sim.log().clone()
}

fn tolerance(column: &str) -> f64 {
    if column.contains(".u[") { 1e-6 } else { 1e-9 }
}

#[test]
fn every_controller_on_both_robots_matches_its_golden_file() {
    for robot in ["ur5", "arm3"] {
        for law in LAWS {
            let name = format!("{robot}_{law}");
            let log = run(&format!("graphs/comparison/{name}.ron"), &[]);
            let actual = golden_table::table(&log, SIGNALS, STRIDE);
            assert!(actual.0.len() > 10, "{name}: signals logged");
            let path = format!("tests/golden/comparison_{name}.csv");
            if let Err(e) = golden_table::check_file(&path, &actual, tolerance) {
                panic!("{name}: {e}");
            }
        }
    }
}

/// RMS of the tracking error over the last half (`t >= 5 s`).
fn rms_last_half(log: &SignalLog) -> f64 {
    let t = log.time();
    let first = t.iter().position(|&t| t >= 5.0 - 1e-9).unwrap();
    let mut e = Vec::new();
    for c in log
        .columns()
        .iter()
        .filter(|c| c.starts_with("tracking_error.y["))
    {
        e.extend_from_slice(&log.column(c).unwrap()[first..]);
    }
    (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
}

fn rms_of(robot: &str, law: &str, set: &[(&str, &str)]) -> f64 {
    let graph = match law {
        "fpiac" if robot == "ur5" => "graphs/ur5_fpiac.ron".to_string(),
        "fpiac" => "graphs/fig01_fpiac_arm.ron".to_string(),
        _ => format!("graphs/comparison/{robot}_{law}.ron"),
    };
    rms_last_half(&run(&graph, set))
}

/// The verdict's first claim: without noise at 1 ms, FPIAC tracks better
/// than computed torque control with the same wrong model and the same
/// kinematic block on both robots (it is computed torque plus the
/// deformation), and both model-based laws with an integral beat PD with
/// gravity compensation, which has none.
#[test]
fn fpiac_improves_on_computed_torque_with_the_same_wrong_model() {
    for robot in ["ur5", "arm3"] {
        let fpiac = rms_of(robot, "fpiac", &[]);
        let ct = rms_of(robot, "computed_torque", &[]);
        let pd = rms_of(robot, "pd_gravity", &[]);
        assert!(
            fpiac < ct / 1.5,
            "{robot}: FPIAC {fpiac:.3e}, computed torque {ct:.3e}"
        );
        assert!(
            ct < pd,
            "{robot}: computed torque {ct:.3e}, PD + gravity {pd:.3e}"
        );
    }
}
