//! `fpiac run` on long runs: the log is streamed to disk, each termination
//! signal stops the run with its exit code and a complete file, SIGKILL
//! leaves every complete row up to the last flush, `--log-every` thins the
//! rows, and the in-memory recorder and the stream write the same CSV.

#[path = "common/files.rs"]
mod files;

use fpiac::engine::{Graph, StreamLog, partial_path};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("fpiac-durable-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn spawn_long_run(out: &std::path::Path, extra: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(["run", "tests/bad_inputs/long_run.ron", "--out"])
        .arg(out)
        .args(extra)
        .stderr(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap()
}

fn kill(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

/// Every line after the header has two finite numbers; the times step by
/// `every` ms from 0.
fn assert_complete_rows(csv: &str, every: usize) -> usize {
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("t,g.y[0]"));
    let mut n = 0;
    for (k, l) in lines.enumerate() {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), 2, "row {k}: `{l}`");
        let t = (k * every) as f64 * 0.001;
        assert!((v[0] - t).abs() < 1e-9, "row {k}: t = {} not {t}", v[0]);
        assert!((v[1] - 2.0 * t).abs() < 1e-6, "row {k}");
        n += 1;
    }
    n
}

#[test]
fn each_termination_signal_stops_flushes_and_renames() {
    for (sig, code, name) in [
        ("-INT", 130, "SIGINT"),
        ("-TERM", 143, "SIGTERM"),
        ("-HUP", 129, "SIGHUP"),
    ] {
        let out = temp_dir(&format!("sig{code}"));
        let child = spawn_long_run(&out, &[]);
        std::thread::sleep(Duration::from_millis(600));
        let sent = Instant::now();
        kill(&child, sig);
        let o = child.wait_with_output().unwrap();
        let to_exit = sent.elapsed();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{name}: {stderr}");
        assert!(stderr.contains(&format!(") by {name}\n")), "{stderr}");
        assert!(to_exit < Duration::from_secs(5), "{name}: {to_exit:?}");
        let csv = std::fs::read_to_string(out.join("signals.csv")).unwrap();
        let rows = assert_complete_rows(&csv, 1);
        // the note names the last cycle written, and the file has them all
        let k: usize = stderr
            .split("cycles 0..")
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("{stderr}"));
        assert_eq!(rows, k + 1);
        let names = files::file_names(&out);
        assert_eq!(
            names,
            ["signals.csv", "signals.manifest.ron"],
            "no partial file left"
        );
        std::fs::remove_dir_all(&out).unwrap();
    }
}

/// The partial file as the run's writer leaves it: a shared lock waits for
/// the writer, which holds an exclusive one until it has exited.
fn read_when_written(path: &std::path::Path) -> String {
    use std::os::fd::AsRawFd as _;
    let file = std::fs::File::open(path).unwrap();
    // SAFETY: flock on an open descriptor.
    assert_eq!(unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_SH) }, 0);
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn sigkill_leaves_complete_rows_at_most_a_second_old() {
    // killed at moments spread over a flush period (the run writes about a
    // megabyte a millisecond or two, so most kills land while rows are
    // being written), then once after 2.5 s
    let delays = [310, 370, 430, 490, 550, 610, 670, 730, 790, 850, 2500];
    for (i, ms) in delays.into_iter().enumerate() {
        let out = temp_dir(&format!("kill{i}"));
        let mut child = spawn_long_run(&out, &[]);
        let partial = partial_path(&out.join("signals.csv"));
        std::thread::sleep(Duration::from_millis(ms));
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        assert!(!out.join("signals.csv").exists());
        let csv = read_when_written(&partial);
        assert!(csv.ends_with('\n'), "killed after {ms} ms: torn last row");
        let rows = assert_complete_rows(&csv, 1);
        if ms >= 2500 {
            // at least the first second and a half is there (flushes each second)
            assert!(rows > 1000, "{rows} rows");
        }
        std::fs::remove_dir_all(&out).unwrap();
    }
}

#[test]
fn rare_rows_are_flushed_once_a_second() {
    let out = temp_dir("clock");
    // one row in 1e5 cycles: a few kB a second however fast the machine, far
    // less than the 1 MB buffer, so only the clock flushes; 1e10 cycles: the
    // cheap graph must not finish within the test
    let mut child = spawn_long_run(&out, &["--log-every", "100000", "--duration", "1e7"]);
    let partial = partial_path(&out.join("signals.csv"));
    std::thread::sleep(Duration::from_millis(1300));
    let mut sizes = Vec::new();
    for _ in 0..3 {
        sizes.push(std::fs::metadata(&partial).unwrap().len());
        std::thread::sleep(Duration::from_millis(1200));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(sizes.windows(2).all(|w| w[1] > w[0]), "{sizes:?}");
    assert!(*sizes.last().unwrap() < fpiac::engine::FLUSH_BYTES as u64);
    let csv = std::fs::read_to_string(&partial).unwrap();
    assert!(csv.ends_with('\n'));
    assert_complete_rows(&csv, 100000);
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_second_signal_aborts_at_once_keeping_the_flushed_rows() {
    let out = temp_dir("twice");
    let child = spawn_long_run(&out, &[]);
    std::thread::sleep(Duration::from_millis(1500));
    // two signals back to back: the second lands before the first is handled
    // or while the run finishes; either way the process ends quickly
    kill(&child, "-INT");
    kill(&child, "-INT");
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130));
    let final_csv = out.join("signals.csv");
    let file = if final_csv.exists() {
        final_csv
    } else {
        partial_path(&final_csv)
    };
    let csv = std::fs::read_to_string(file).unwrap();
    assert!(csv.ends_with('\n'));
    assert_complete_rows(&csv, 1);
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn log_every_keeps_one_row_in_n() {
    let out = temp_dir("every");
    let o = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(["run", "tests/bad_inputs/long_run.ron", "--duration", "2"])
        .args(["--log-every", "10", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("(2 columns, 200 rows)"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("signals.csv")).unwrap();
    assert_eq!(assert_complete_rows(&csv, 10), 200);
    let o = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(["run", "tests/bad_inputs/long_run.ron", "--log-every", "0"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_big_log_is_announced_with_the_flags_to_cut_it() {
    let out = temp_dir("big");
    let mut child = spawn_long_run(&out, &[]);
    std::thread::sleep(Duration::from_millis(300));
    child.kill().unwrap();
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.starts_with("warning: the log will be about 4.0 GB (100000000 rows of 2 columns"),
        "{stderr}"
    );
    assert!(stderr.contains("`--log-every 4`") && stderr.contains("`--log none`"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_stream_writes_what_the_memory_log_writes() {
    let g = Graph::load("graphs/fig13_springs_affine.ron").unwrap();
    let mut a = g.build().unwrap();
    a.run().unwrap();
    let dir = temp_dir("same");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("signals.csv");
    let mut b = g.build().unwrap();
    let columns = b.recorder().columns().to_vec();
    b.set_recorder(Box::new(StreamLog::create(&path, columns, 1).unwrap()));
    b.run().unwrap();
    assert!(b.log().rows() == 0, "the stream keeps nothing in memory");
    assert_eq!(b.recorder().rows(), a.log().rows());
    b.recorder_mut().finish().unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), a.log().to_csv());
    assert!(!partial_path(&path).exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
