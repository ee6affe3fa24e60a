//! Graph building against the number of blocks (issue 28): N/3 independent
//! `Sine -> Gain -> Delay` chains, N = 10^3 .. 10^5, written as graph files
//! and timed
//!
//! - through the binary: `fpiac check FILE` and `fpiac run FILE` of 10
//!   cycles (`--log none`), wall time and peak memory (`/usr/bin/time`
//!   when it is there);
//! - in the process, by phase: loading the file (`Graph::load`), checking
//!   and compiling it (`Graph::build`), and the 10 cycles.
//!
//! Then `fpiac dynamics` of a chain of revolute links written as a URDF
//! file (1,000 and 2,000 links; `FPIAC_CHAIN_MAX=5000` adds the issue's
//! 5,000), wall time and peak memory, its JSON thrown away.
//!
//! The binary timed is this build's `fpiac`, or the one `FPIAC_BIN` names
//! (an older build, for a before/after table in one session). Times are the
//! median of 3 runs (1 for N = 10^5). `FPIAC_BUILD_MAX=30000` stops earlier.
//!
//! `cargo bench --bench build`

#[path = "common/timing.rs"]
mod timing;

use fpiac::engine::Graph;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use timing::{median, out_dir, seconds, write_csv};

/// Writes the graph of `n / 3` chains and returns its path.
fn write_chains(dir: &Path, n: usize) -> PathBuf {
    let k = n / 3;
    let mut s = format!(
        "(\n    name: \"chains_{n}\",\n    dt: 0.001,\n    duration: 0.01,\n    blocks: {{\n"
    );
    for i in 0..k {
        s.push_str(&format!(
            "        \"s{i}\": {{\"Sine\": (amplitude: [1.0], omega: [6.283185307179586])}},\n        \"g{i}\": {{\"Gain\": (k: 0.5)}},\n        \"d{i}\": {{\"Delay\": (initial: [0.0])}},\n"
        ));
    }
    s.push_str("    },\n    wires: [\n");
    for i in 0..k {
        s.push_str(&format!(
            "        (\"s{i}.q\", \"g{i}.u\"),\n        (\"g{i}.y\", \"d{i}.u\"),\n"
        ));
    }
    s.push_str("    ],\n)\n");
    let path = dir.join(format!("chains_{n}.ron"));
    std::fs::write(&path, s).unwrap();
    path
}

/// Writes a model file of a URDF chain of `n` revolute links (1 kg, 0.1 m
/// apart) and returns its path.
fn write_chain(dir: &Path, n: usize) -> PathBuf {
    let mut u =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"chain\">\n  <link name=\"base\"/>\n");
    for i in 0..n {
        let parent = if i == 0 {
            "base".to_string()
        } else {
            format!("l{}", i - 1)
        };
        u.push_str(&format!(
            "  <link name=\"l{i}\"><inertial><origin xyz=\"0 0 0.05\"/><mass value=\"1.0\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n  <joint name=\"j{i}\" type=\"revolute\"><origin xyz=\"0 0 0.1\"/><parent link=\"{parent}\"/><child link=\"l{i}\"/><axis xyz=\"0 1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"1\"/></joint>\n"
        ));
    }
    u.push_str("</robot>\n");
    std::fs::write(dir.join(format!("chain{n}.urdf")), u).unwrap();
    let model = dir.join(format!("chain{n}.ron"));
    std::fs::write(&model, format!("{{\"Urdf\": (file: \"chain{n}.urdf\")}}")).unwrap();
    model
}

/// Wall seconds and peak resident kB of `bin args`, the kB from
/// `/usr/bin/time -f %M` when it exists (else 0).
fn timed(bin: &Path, args: &[&str]) -> (f64, f64) {
    let gnu_time = Path::new("/usr/bin/time");
    let mut kb = 0.0;
    let t = seconds(|| {
        let o = if gnu_time.exists() {
            Command::new(gnu_time)
                .arg("-f")
                .arg("%M")
                .arg(bin)
                .args(args)
                .stdout(Stdio::null())
                .output()
        } else {
            Command::new(bin).args(args).stdout(Stdio::null()).output()
        }
        .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let err = String::from_utf8_lossy(&o.stderr);
        kb = err
            .lines()
            .last()
            .and_then(|l| l.trim().parse().ok())
            .unwrap_or(0.0);
    });
    (t, kb)
}

fn main() {
    let bin = std::env::var_os("FPIAC_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_fpiac")));
    let max: usize = std::env::var("FPIAC_BUILD_MAX")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100_000);
    let dir = out_dir().join("build");
    std::fs::create_dir_all(&dir).unwrap();
    println!(
        "graph building: N/3 Sine -> Gain -> Delay chains; binary {}",
        bin.display()
    );
    println!(
        "{:>7} {:>9} {:>8} {:>9} {:>8} | {:>7} {:>7} {:>8}",
        "blocks", "check_s", "check_MB", "run10_s", "run_MB", "load_s", "build_s", "cycles_s"
    );
    let mut rows = Vec::new();
    for n in [1_000, 3_000, 10_000, 30_000, 100_000] {
        if n > max {
            break;
        }
        let path = write_chains(&dir, n);
        let file = path.to_str().unwrap();
        let out = dir.join(format!("out_{n}"));
        let reps = if n >= 100_000 { 1 } else { 3 };
        let (mut check, mut run) = (Vec::new(), Vec::new());
        let (mut check_kb, mut run_kb) = (0.0, 0.0);
        for _ in 0..reps {
            let (t, kb) = timed(&bin, &["check", file]);
            check.push(t);
            check_kb = kb;
            let args = ["run", file, "--log", "none", "--out", out.to_str().unwrap()];
            let (t, kb) = timed(&bin, &args);
            run.push(t);
            run_kb = kb;
        }
        // the phases, in this process
        let (mut load, mut build, mut cycles) = (Vec::new(), Vec::new(), Vec::new());
        for _ in 0..reps {
            let mut g = None;
            load.push(seconds(|| g = Some(Graph::load(&path).unwrap())));
            let g = g.unwrap();
            let mut sim = None;
            build.push(seconds(|| sim = Some(g.build().unwrap())));
            let mut sim = sim.unwrap();
            sim.set_recording(false);
            cycles.push(seconds(|| sim.run().unwrap()));
        }
        let row = vec![
            (n / 3 * 3) as f64,
            median(&mut check),
            check_kb / 1e3,
            median(&mut run),
            run_kb / 1e3,
            median(&mut load),
            median(&mut build),
            median(&mut cycles),
        ];
        println!(
            "{:>7} {:>9.3} {:>8.0} {:>9.3} {:>8.0} | {:>7.3} {:>7.3} {:>8.4}",
            row[0], row[1], row[2], row[3], row[4], row[5], row[6], row[7]
        );
        rows.push(row);
        let _ = std::fs::remove_dir_all(&out);
        std::fs::remove_file(&path).unwrap();
    }
    let csv = write_csv(
        "build.csv",
        "blocks,check_s,check_mb,run10_s,run_mb,load_s,build_s,cycles10_s",
        &rows,
    );
    println!("written: {}", csv.display());
    let links: usize = std::env::var("FPIAC_CHAIN_MAX")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2_000);
    println!("fpiac dynamics of a URDF chain");
    println!("{:>7} {:>9} {:>8}", "links", "wall_s", "peak_MB");
    for n in [1_000, 2_000, 5_000] {
        if n > links {
            break;
        }
        let model = write_chain(&dir, n);
        let q = format!("[{}]", vec!["0.1"; n].join(", "));
        let args = ["dynamics", model.to_str().unwrap(), "--q", &q, "--qd", &q];
        let (t, kb) = timed(&bin, &args);
        println!("{n:>7} {t:>9.2} {:>8.0}", kb / 1e3);
        std::fs::remove_file(&model).unwrap();
        std::fs::remove_file(dir.join(format!("chain{n}.urdf"))).unwrap();
    }
}
