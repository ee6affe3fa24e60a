//! `fpiac sweep` checks its flags and its grid points before the first
//! run: invalid points refuse the sweep (exit 2) unless `--allow-invalid`;
//! `--map` names swept axes; `--metric` is a closed choice.

use fpiac::engine::Graph;
use fpiac::sweep::{AXIS_SAMPLE, Axis, EXHAUSTIVE_POINTS, Grid, check_points, points_to_check};
use std::path::PathBuf;
use std::process::{Command, Output};

const FIG13: &str = "graphs/fig13_springs_affine.ron";

fn out(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fpiac-sweep-check-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn sweep(args: &[&str], dir: &PathBuf) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .arg("sweep")
        .arg(FIG13)
        .args(["--duration", "0.05"])
        .args(args)
        .arg("--out")
        .arg(dir)
        .output()
        .unwrap()
}

fn grid(axes: &[&str]) -> Grid {
    let axes = axes.iter().map(|a| Axis::parse(a).unwrap()).collect();
    Grid::new(axes, &[]).unwrap().0
}

#[test]
fn invalid_points_refuse_the_sweep_before_any_run() {
    let dir = out("refuse");
    let o = sweep(
        &[
            "--grid",
            "deformation.lambda_a=0.6:1.2:4",
            "--grid",
            "desired.a=[1.0,7.0]",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    let expected = "\
error: 2 of 8 grid points are invalid; nothing was run
  point 6 (deformation.lambda_a=1.2, desired.a=1.0): block `deformation` (AbstractRotation): parameter `lambda_a`: must be in [0, 1], got 1.2
  point 7 (deformation.lambda_a=1.2, desired.a=7.0): block `deformation` (AbstractRotation): parameter `lambda_a`: must be in [0, 1], got 1.2
  help: narrow the grid to valid values, or add `--allow-invalid` to run them anyway (status `invalid` in sweep.csv)
";
    assert_eq!(String::from_utf8_lossy(&o.stderr), expected);
    assert!(!dir.join("sweep.csv").exists());
    assert!(!dir.join("sweep.csv.journal").exists());
}

#[test]
fn allow_invalid_runs_them_with_the_status_invalid() {
    let dir = out("allow");
    let o = sweep(
        &[
            "--grid",
            "deformation.lambda_a=0.6:1.2:4",
            "--allow-invalid",
        ],
        &dir,
    );
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let statuses: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap())
        .collect();
    assert_eq!(statuses, ["ok", "ok", "ok", "invalid"]);
}

#[test]
fn a_map_typo_is_refused_before_any_run() {
    let dir = out("map");
    let o = sweep(
        &[
            "--grid",
            "deformation.lambda_a=0.5:0.9:3",
            "--grid",
            "desired.a=[1.0,7.0]",
            "--map",
            "lambda_a,desired.a",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "error: --map lambda_a,desired.a: `lambda_a` is not a swept axis; the axes are: deformation.lambda_a, desired.a\n"
    );
    assert!(!dir.join("sweep.csv.journal").exists());
    let o = sweep(
        &[
            "--grid",
            "deformation.lambda_a=0.5:0.9:3",
            "--grid",
            "desired.a=[1.0,7.0]",
            "--grid",
            "desired.b=[0.5,1.0]",
            "--map",
            "deformation.lambda_a,desired.a",
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "error: --map deformation.lambda_a,desired.a: axis `desired.b` has several values; a map needs every other axis fixed (sweep it with one value)\n"
    );
}

#[test]
fn metric_and_shard_are_checked_by_the_command_line() {
    let dir = out("metric");
    let o = sweep(&["--grid", "desired.a=[1.0]", "--metric", "rms"], &dir);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(
            "[possible values: rms_error, max_error, max_force, max_force_settled, final_angle]"
        ),
        "{err}"
    );
    let o = sweep(&["--grid", "desired.a=[1.0]", "--shard", "2/2"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "error: --shard 2/2: expected I/N with 0 <= I < N (0-based), e.g. `0/4` ... `3/4`\n"
    );
    let o = sweep(&["--grid", "desired.zz=[1.0]"], &dir);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("has no parameter `zz`"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn help_lists_the_metrics_and_says_merge_redraws_maps() {
    let o = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(["sweep", "--help"])
        .output()
        .unwrap();
    // clap wraps lines to the terminal's width: compare words
    let help = String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        help.contains("[possible values: rms_error, max_error"),
        "{help}"
    );
    assert!(help.contains("redraws a map"), "{help}");
    assert!(help.contains("--allow-invalid"), "{help}");
}

#[test]
fn a_small_grid_is_checked_whole_and_a_large_one_by_a_bounded_sample() {
    let small = grid(&["deformation.lambda_a=0:1:40", "desired.a=[1.0,2.0]"]);
    let (p, whole) = points_to_check(&small, None);
    assert!(whole);
    assert_eq!(p, (0..80).collect::<Vec<_>>());
    // 2e9 points: each axis on its own, both ends of each range included
    let big = grid(&["deformation.lambda_a=0.1:1.9:2000", "desired.a=1:7:1000000"]);
    let (p, whole) = points_to_check(&big, None);
    assert!(!whole);
    assert!(p.len() <= 2 * AXIS_SAMPLE + 2 && p.len() > AXIS_SAMPLE);
    for end in [0, 1999 * 1_000_000, 999_999, big.len() - 1] {
        assert!(p.contains(&end), "{end} not checked");
    }
    let g = Graph::load(FIG13).unwrap();
    let c = check_points(&g, &big, None);
    assert_eq!(c.checked, p.len());
    // lambda_a leaves [0, 1] past value 999 of 2000: every sampled value
    // beyond it is reported, among them the end of the range
    assert!(c.invalid.iter().any(|q| q.index == 1999 * 1_000_000));
    assert!(c.invalid.iter().all(|q| q.reason.contains("lambda_a")));
    assert!(c.invalid.iter().all(|q| q.index >= 999 * 1_000_000));
    // a shard of a small grid: only its points
    let (p, whole) = points_to_check(&small, Some(fpiac::sweep::Shard { index: 1, count: 4 }));
    assert!(whole && p.iter().all(|i| i % 4 == 1) && p.len() == 20);
    const { assert!(EXHAUSTIVE_POINTS >= 80) };
}
