//! The command line: exit codes, summaries, output files.

use std::process::Command;

fn fpiac(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("fpiac-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn run_writes_signals_and_a_summary() {
    let dir = temp_dir("run");
    let (code, out, err) = fpiac(&[
        "run",
        "graphs/demo_filtered_sine.ron",
        "--out",
        dir.to_str().unwrap(),
        "--set",
        "gain.k=0.5",
        "--duration",
        "0.5",
    ]);
    assert_eq!(code, 0, "{err}");
    let line = out.lines().next().unwrap();
    assert!(
        line.starts_with("demo_filtered_sine: 500 cycles, 0.5 s simulated, "),
        "{line}"
    );
    assert!(line.ends_with(" cycles/s"), "{line}");
    let csv = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
    assert_eq!(csv.lines().count(), 501);
    assert!(csv.starts_with("t,source.q[0],noise.y[0],filter.q[0],filter.qd[0],delay.y[0]\n"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn log_none_writes_nothing_and_log_all_records_every_output() {
    let dir = temp_dir("lognone");
    let (code, out, _) = fpiac(&[
        "run",
        "graphs/demo_filtered_sine.ron",
        "--out",
        dir.to_str().unwrap(),
        "--log",
        "none",
    ]);
    assert_eq!(code, 0);
    assert!(!out.contains("signals:"));
    assert!(!dir.exists());
    let (code, _, _) = fpiac(&[
        "run",
        "graphs/demo_filtered_sine.ron",
        "--out",
        dir.to_str().unwrap(),
        "--log",
        "all",
    ]);
    assert_eq!(code, 0);
    let csv = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(header.split(',').count(), 1 + 4 + 1 + 2 + 1 + 1 + 1 + 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_exits_2_without_panic() {
    for args in [
        vec!["check", "tests/engine/graphs/algebraic_loop.ron"],
        vec!["run", "tests/engine/graphs/misspelt_param.ron"],
        vec!["run", "graphs/demo_filtered_sine.ron", "--set", "gain.kk=1"],
        vec!["run", "graphs/demo_filtered_sine.ron", "--set", "gain.k"],
        vec!["run", "graphs/demo_filtered_sine.ron", "--dt", "-1"],
        vec!["dot", "no/such/file.ron"],
    ] {
        let (code, _, err) = fpiac(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.starts_with("error: "), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn unwritable_output_folder_exits_2() {
    let dir = temp_dir("blocked");
    std::fs::write(&dir, "a file, not a folder").unwrap();
    let (code, _, err) = fpiac(&[
        "run",
        "graphs/demo_filtered_sine.ron",
        "--out",
        dir.join("sub").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("cannot create the output folder"), "{err}");
    std::fs::remove_file(&dir).unwrap();
}

#[test]
fn check_prints_the_schedule_and_dot_the_ports() {
    let (code, out, _) = fpiac(&["check", "tests/engine/graphs/feedback_delay.ron"]);
    assert_eq!(code, 0);
    assert_eq!(
        out,
        "feedback_delay: ok (4 blocks, 20 cycles of 0.001 s)\nschedule (outputs computed in this order each cycle):\n    1. one (Constant)\n    2. delay (Delay)\n    3. half (Gain)\n    4. sum (Sum)\n"
    );
    let (code, dot, _) = fpiac(&["dot", "tests/engine/graphs/feedback_delay.ron"]);
    assert_eq!(code, 0);
    assert!(dot.starts_with("digraph \"feedback_delay\" {"));
    assert!(
        dot.contains("\"delay\":o_y:s -> \"half\":i_u:n [label=\"position[1]\", style=dashed, color=\"#3465a4\", fontcolor=\"#3465a4\"];"),
        "{dot}"
    );
    assert!(
        dot.contains("\"half\":o_y:s -> \"sum\":i_u1:n [label=\"position[1]\"];"),
        "{dot}"
    );
}

#[test]
fn blocks_lists_every_type_with_ports() {
    let (code, out, _) = fpiac(&["blocks"]);
    assert_eq!(code, 0);
    for t in ["ChainFilter", "Delay", "GaussianNoise", "TanhSine", "Sum"] {
        assert!(
            out.contains(&format!("\n{t}: ")) || out.starts_with(&format!("{t}: ")),
            "{t}"
        );
    }
    assert!(out.contains("  inputs:  u: any[2]\n  outputs: q: (as inputs), qd: (as inputs), qdd: (as inputs), qddd: (as inputs)\n"));
}
