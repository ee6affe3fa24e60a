//! The library's one run (`fpiac::run`), as a program that embeds fpiac
//! calls it: its own stop flag, no signal handler installed, the same
//! report lines and manifest key as `fpiac run`.

use fpiac::run::{EngineStep, Front, Quiet, RunError, RunOptions, StopFlag, run};
use std::path::{Path, PathBuf};
use std::process::Command;

const GRAPH: &str = "graphs/demo_filtered_sine.ron";

fn out_dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("fpiac-run-{name}-{}", std::process::id()))
}

fn options(out: &Path) -> RunOptions {
    RunOptions {
        out: Some(out.to_path_buf()),
        duration: Some(0.5),
        ..RunOptions::default()
    }
}

/// The SIGINT disposition of this process (`SIG_DFL`, or `SIG_IGN` when the
/// tests were started in the background by a shell without job control,
/// unless someone installed a handler).
fn sigint_handler() -> libc::sighandler_t {
    // SAFETY: querying (null new action) into a zeroed sigaction.
    unsafe {
        let mut old: libc::sigaction = std::mem::zeroed();
        libc::sigaction(libc::SIGINT, std::ptr::null(), &mut old);
        old.sa_sigaction
    }
}

#[test]
fn a_library_run_installs_no_signal_handler_and_says_what_fpiac_run_says() {
    let out = out_dir("lines");
    let before = sigint_handler();
    let report = run(
        Path::new(GRAPH),
        &options(&out),
        Front::Engine,
        |_| Ok(EngineStep),
        &StopFlag::new(),
        &mut Quiet,
    )
    .unwrap();
    // unchanged by the run: no handler of fpiac's
    assert_eq!(sigint_handler(), before);
    assert!(before == libc::SIG_DFL || before == libc::SIG_IGN);
    assert_eq!(report.cycles, 500);
    assert_eq!(
        report.csv.as_deref(),
        Some(out.join("signals.csv").as_path())
    );
    // the lines `fpiac run` prints, but for the wall time in the summary
    let cli = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(["run", GRAPH, "--duration", "0.5", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(cli.status.success());
    let printed: Vec<String> = String::from_utf8_lossy(&cli.stdout)
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(printed.len(), report.lines.len(), "{printed:?}");
    let summary = |l: &str| l.split(" s simulated").next().unwrap_or(l).to_string();
    assert_eq!(summary(&printed[0]), summary(&report.lines[0]));
    assert_eq!(printed[1..], report.lines[1..]);
    assert!(printed.contains(&"overrides: --duration 0.5".to_string()));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_raised_stop_flag_stops_the_run_with_its_signal_and_keeps_the_file() {
    let out = out_dir("stop");
    let stop = StopFlag::new();
    stop.request(15);
    let e = run(
        Path::new(GRAPH),
        &options(&out),
        Front::Engine,
        |_| Ok(EngineStep),
        &stop,
        &mut Quiet,
    )
    .unwrap_err();
    assert!(matches!(e, RunError::Interrupted { signal: 15, .. }));
    assert_eq!(e.exit_code(), 143);
    let csv = out.join("signals.csv");
    assert_eq!(
        e.to_string(),
        format!(
            "interrupted at cycle 0 (t = 0 s) by SIGTERM\n  note: no cycle was recorded; `{}` holds the header only",
            csv.display()
        )
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1, "the header only");
    let manifest = std::fs::read_to_string(out.join("signals.manifest.ron")).unwrap();
    assert!(
        manifest.contains("status: \"interrupted by SIGTERM\""),
        "{manifest}"
    );
    assert!(manifest.contains("exit_code: Some(143)"), "{manifest}");
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn options_that_cannot_work_together_are_refused_before_loading() {
    let opts = RunOptions {
        log_every: 0,
        ..RunOptions::default()
    };
    let e = run(
        Path::new("graphs/no_such_graph.ron"),
        &opts,
        Front::Engine,
        |_| Ok(EngineStep),
        &StopFlag::new(),
        &mut Quiet,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "error: --log-every 0: keep one row in N needs N >= 1"
    );
    assert_eq!(e.exit_code(), 2);
}
