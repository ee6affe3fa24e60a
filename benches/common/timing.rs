//! Small timing helpers shared by the custom bench binaries.

#![allow(dead_code)]

use std::path::PathBuf;
use std::time::Instant;

/// Seconds taken by `f`.
pub fn seconds(f: impl FnOnce()) -> f64 {
    let t = Instant::now();
    f();
    t.elapsed().as_secs_f64()
}

/// The median of `v` (sorted in place).
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Where measured series go: `docs/perf/` when `FPIAC_PERF_DOCS=1`
/// (to update the committed figures), else `target/.../tmp/perf/`.
pub fn out_dir() -> PathBuf {
    let dir = if std::env::var("FPIAC_PERF_DOCS").is_ok_and(|v| v == "1") {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/perf")
    } else {
        PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("perf")
    };
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `rows` under `header` as CSV into `out_dir()/name`.
pub fn write_csv(name: &str, header: &str, rows: &[Vec<f64>]) -> PathBuf {
    let mut s = String::from(header);
    s.push('\n');
    for r in rows {
        let line: Vec<String> = r.iter().map(|v| format!("{v}")).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    let path = out_dir().join(name);
    std::fs::write(&path, s).unwrap();
    path
}

/// Alternating rounds: `FPIAC_ROUNDS` (e.g. 1 under callgrind), else
/// `default`.
pub fn rounds(default: usize) -> usize {
    std::env::var("FPIAC_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// A bundled graph (`graphs/<name>.ron`), built.
pub fn load(name: &str) -> fpiac::engine::Simulation {
    let path = format!("{}/graphs/{name}.ron", env!("CARGO_MANIFEST_DIR"));
    fpiac::engine::Graph::load(&path).unwrap().build().unwrap()
}

/// Runs `a` and `b` alternately `rounds` times (after one warm-up each),
/// each a run of `cycles` cycles timed in seconds: the median times per
/// cycle (ns) of each and the median ratio `a / b`.
pub fn alternate(
    rounds: usize,
    cycles: f64,
    mut a: impl FnMut() -> f64,
    mut b: impl FnMut() -> f64,
) -> (f64, f64, f64) {
    a();
    b();
    let (mut ta, mut tb, mut r) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds {
        let x = a();
        let y = b();
        ta.push(x / cycles * 1e9);
        tb.push(y / cycles * 1e9);
        r.push(x / y);
    }
    (median(&mut ta), median(&mut tb), median(&mut r))
}
