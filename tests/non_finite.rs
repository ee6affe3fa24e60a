//! No `NaN` or `inf` leaves the program as data: a run that diverges
//! writes only finite rows, a sweep row of values whose squares overflow
//! has a finite RMS (stopped or not), the summary line too, and a table
//! holding such a token is refused by `fpiac sweep merge` with its file,
//! line and column. (`fpiac dynamics` is in tests/robots_cli.rs; the CSV
//! number writer's own rule in src/engine/record/log.rs.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// x(k+1) = 1e100 x(k) from x(0) = 1: `grow.y` is 1e100, 1e200, 1e300 in
/// cycles 0 to 2 (finite, their squares are not) and inf in cycle 3.
const GROWING: &str = r#"(
    name: "growing",
    dt: 0.001,
    duration: 0.01,
    blocks: {
        "grow": {"Gain": (k: 1e100)},
        "delay": {"Delay": (initial: [1.0], kind: Scalar)},
    },
    wires: [
        ("delay.y", "grow.u"),
        ("grow.y", "delay.u"),
    ],
    metrics: (error: ["grow.y"], force: ["grow.y"], angle: "grow.y"),
)
"#;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fpiac-nonfinite-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn fpiac(args: &[&str], extra: &[&Path]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(args)
        .args(extra)
        .output()
        .unwrap()
}

/// Whether `text` holds a word that Rust, Python or JavaScript would read
/// as a non-finite number.
fn has_non_finite_token(text: &str) -> bool {
    text.split(|c: char| !c.is_ascii_alphanumeric())
        .any(|w| ["nan", "inf", "infinity"].contains(&w.to_ascii_lowercase().as_str()))
}

fn write_graph(dir: &Path) -> PathBuf {
    let g = dir.join("growing.ron");
    std::fs::write(&g, GROWING).unwrap();
    g
}

#[test]
fn a_run_that_overflows_writes_only_its_finite_rows() {
    let dir = temp_dir("run");
    let g = write_graph(&dir);
    let out = dir.join("out");
    let o = fpiac(&["run"], &[&g, Path::new("--out"), &out]);
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let csv = std::fs::read_to_string(out.join("signals.csv")).unwrap();
    assert!(!has_non_finite_token(&csv), "{csv}");
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 3, "cycles 0..2 before the fault: {csv}");
    for r in rows {
        for f in r.split(',') {
            assert!(f.parse::<f64>().unwrap().is_finite(), "{r}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_summary_rms_of_values_whose_squares_overflow_is_finite() {
    let dir = temp_dir("summary");
    let g = write_graph(&dir);
    let out = dir.join("out");
    // three cycles: 1e100, 1e200, 1e300, then the run ends before inf
    let o = fpiac(
        &["run"],
        &[
            &g,
            Path::new("--duration"),
            Path::new("0.003"),
            Path::new("--out"),
            &out,
        ],
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // the tracking error from t >= 0.0015 s: cycle 2 alone
    assert!(
        stdout.contains("tracking error RMS 1.000e300, max 1.000e300"),
        "{stdout}"
    );
    assert!(!has_non_finite_token(&stdout), "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn field(csv: &str, row: usize, column: &str) -> String {
    let t = fpiac::sweep::SweepTable::from_csv(csv, "sweep.csv").unwrap();
    t.rows[row][t.column(column).unwrap()].clone()
}

#[test]
fn a_sweep_row_whose_squares_overflow_has_finite_metrics() {
    let dir = temp_dir("sweep");
    let g = write_graph(&dir);
    let out = dir.join("out");
    let o = fpiac(
        &["sweep"],
        &[
            &g,
            Path::new("--grid"),
            Path::new("grow.k=[1e100,10.0]"),
            Path::new("--settle"),
            Path::new("0"),
            Path::new("--out"),
            &out,
        ],
    );
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    // every number (the reason is a message: it names the inf it stopped at)
    for row in 0..2 {
        for c in [
            "time",
            "rms_error",
            "max_error",
            "max_force",
            "max_force_settled",
            "final_angle",
        ] {
            let f = field(&csv, row, c);
            assert!(
                f.is_empty() || f.parse::<f64>().unwrap().is_finite(),
                "{c}: {csv}"
            );
        }
    }
    // row 0 stopped at the overflow, its metrics those of cycles 0..2
    assert_eq!(field(&csv, 0, "status"), "stopped", "{csv}");
    assert_eq!(field(&csv, 0, "cycle"), "3", "{csv}");
    let rms: f64 = field(&csv, 0, "rms_error").parse().unwrap();
    let expected = 1e300 / 3f64.sqrt();
    assert!((rms - expected).abs() <= 1e-15 * expected, "{rms} {csv}");
    for m in ["max_error", "max_force", "max_force_settled", "final_angle"] {
        assert_eq!(field(&csv, 0, m), "1e300", "{m}: {csv}");
    }
    // row 1 (k = 10) ran every cycle: 10, 100, ..., 1e10
    assert_eq!(field(&csv, 1, "status"), "ok", "{csv}");
    assert_eq!(field(&csv, 1, "max_error"), "10000000000", "{csv}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn merge_refuses_a_table_with_a_non_finite_metric_naming_file_line_and_column() {
    let dir = temp_dir("merge");
    let header = "index,grow.k,status,cycle,time,reason,rms_error,max_error,max_force,max_force_settled,final_angle\n";
    for (value, column) in [("NaN", 6), ("inf", 8), ("-inf", 10), ("x", 4)] {
        let mut fields = vec!["0", "1.0", "ok", "", "", "", "1", "1", "1", "1", "1"];
        if column == 4 {
            fields[2] = "stopped";
            fields[3] = "3";
        }
        fields[column] = value;
        let shard = dir.join("shard.csv");
        std::fs::write(
            &shard,
            format!("{header}1,2.0,ok,,,,1,1,1,1,1\n{}\n", fields.join(",")),
        )
        .unwrap();
        let merged = dir.join("merged.csv");
        let o = fpiac(&["sweep", "merge"], &[&shard, Path::new("--out"), &merged]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        let name = header.trim_end().split(',').nth(column).unwrap();
        let expected = format!(
            "error: {}:3: column `{name}`: `{value}` is not a finite number (a sweep writes a number or nothing)\n",
            shard.display()
        );
        assert_eq!(stderr, expected);
        assert!(!merged.exists(), "nothing written");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
