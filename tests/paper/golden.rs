//! Golden files: every figure configuration is run, downsampled to every
//! tenth cycle, and compared with `tests/golden/<name>.csv` column by column
//! with the per-signal tolerances below. `UPDATE_GOLDEN=1 cargo test --test
//! paper golden` rewrites the files (inspect the diff before committing).
//!
//! Tolerances: `|actual - golden| <= abs + rel * |golden|` with `rel = 1e-9`
//! and `abs` by kind: 1e-9 for coordinates and velocities (m, rad), 1e-6 for
//! accelerations, jerks and forces (their scale is up to 1e4), 1e-9 rad for
//! the rotation angle. The runs are deterministic, so on this machine they
//! agree to the bit; the tolerances leave room for another platform's `sin`,
//! `cos` and `tanh` differing in the last bit, not for any change of the
//! equations.

use super::{CONFIGS, Config, run};
use fpiac::engine::SignalLog;

/// The recorded signals of a golden file, by the block and port names of
/// SPEC §8 (those the graph has).
const SIGNALS: &[&str] = &[
    "nominal.q",
    "plant.q",
    "plant.qd",
    "plant.qdd",
    "kinematic.desired",
    "kinematic_q1.desired",
    "kinematic_q3.desired",
    "desired.u",
    "response.u",
    "model.u",
    "deformation.deformed",
    "deformation.angle",
];

/// Keep every `STRIDE`-th cycle.
const STRIDE: usize = 10;

fn tolerance(column: &str) -> f64 {
    if column.starts_with("plant.qdd")
        || column.starts_with("kinematic")
        || column.ends_with(".u[0]")
        || column.contains(".u[")
        || column.starts_with("deformation.deformed")
    {
        1e-6
    } else {
        1e-9
    }
}

/// The downsampled golden table of a log: header and rows.
fn table(log: &SignalLog) -> (Vec<String>, Vec<Vec<f64>>) {
    let keep: Vec<usize> = log
        .columns()
        .iter()
        .enumerate()
        .filter(|(_, c)| SIGNALS.iter().any(|s| c.starts_with(&format!("{s}["))))
        .map(|(i, _)| i + 1)
        .collect();
    let mut header = vec!["t".to_string()];
    header.extend(keep.iter().map(|&i| log.columns()[i - 1].clone()));
    let rows = (0..log.rows())
        .step_by(STRIDE)
        .map(|r| {
            let row = log.row(r);
            std::iter::once(row[0])
                .chain(keep.iter().map(|&i| row[i]))
                .collect()
        })
        .collect();
    (header, rows)
}

fn to_csv(header: &[String], rows: &[Vec<f64>]) -> String {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        for (i, v) in r.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            fpiac::engine::write_number(&mut s, *v);
        }
        s.push('\n');
    }
    s
}

fn from_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Compares a run with its golden table; the error names the first
/// offending column, row and values.
fn compare(
    golden: &(Vec<String>, Vec<Vec<f64>>),
    actual: &(Vec<String>, Vec<Vec<f64>>),
) -> Result<(), String> {
    if golden.0 != actual.0 {
        return Err(format!(
            "columns differ:\n golden {:?}\n actual {:?}",
            golden.0, actual.0
        ));
    }
    if golden.1.len() != actual.1.len() {
        return Err(format!(
            "{} rows, golden has {}",
            actual.1.len(),
            golden.1.len()
        ));
    }
    for (r, (g, a)) in golden.1.iter().zip(&actual.1).enumerate() {
        for (c, (gv, av)) in g.iter().zip(a).enumerate() {
            let name = &golden.0[c];
            let tol = tolerance(name) + 1e-9 * gv.abs();
            let within = (gv - av).abs() <= tol; // false for NaN too
            if !within {
                return Err(format!(
                    "column {name}, row {r} (t = {}): {av} differs from the golden {gv} by more than {tol:e}",
                    g[0]
                ));
            }
        }
    }
    Ok(())
}

fn check(config: &Config) {
    let (log, fault) = run(config.graph, config.set);
    assert!(fault.is_none(), "{}: {fault:?}", config.name);
    let actual = table(&log);
    let path = format!("tests/golden/{}.csv", config.name);
    if std::env::var("UPDATE_GOLDEN").is_ok_and(|v| v == "1") {
        std::fs::write(&path, to_csv(&actual.0, &actual.1)).unwrap();
        return;
    }
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!("{path}: {e}; create it with UPDATE_GOLDEN=1 cargo test --test paper golden")
    });
    if let Err(e) = compare(&from_csv(&text), &actual) {
        panic!("{}: {e}", config.name);
    }
}

#[test]
fn every_figure_matches_its_golden_file() {
    for config in CONFIGS {
        check(config);
    }
}

#[test]
fn a_perturbed_signal_fails_the_comparison() {
    let (log, _) = run("fig13_springs_affine", &[]);
    let golden = table(&log);
    assert_eq!(compare(&golden, &golden), Ok(()));
    let force = golden
        .0
        .iter()
        .position(|c| c == "deformation.deformed[0]")
        .unwrap();
    let mut bad = golden.clone();
    bad.1[500][force] += 1e-5;
    let e = compare(&golden, &bad).unwrap_err();
    assert!(
        e.starts_with("column deformation.deformed[0], row 500 (t = 5): "),
        "{e}"
    );
    let q = golden.0.iter().position(|c| c == "plant.q[1]").unwrap();
    let mut bad = golden.clone();
    bad.1[10][q] *= 1.0 + 1e-8;
    assert!(
        compare(&golden, &bad)
            .unwrap_err()
            .starts_with("column plant.q[1], row 10 ")
    );
    // round trip through the file format is exact
    assert_eq!(from_csv(&to_csv(&golden.0, &golden.1)), golden);
}
