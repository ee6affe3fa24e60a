//! The catalogue of bad inputs and run-time faults, each run through the
//! binary with its whole standard error pinned in `<case>.expected` (first
//! line `exit: N`; `cases/` exit 2, `faults/` 3, `io/` 4). A case is `<case>.ron` (run as `fpiac run <case>.ron`)
//! or `<case>.args` (the arguments of `fpiac run`, one per line; of
//! `fpiac sweep` when the first line is `sweep`).
//! `UPDATE_EXPECTED=1 cargo test --test bad_inputs` rewrites the expected
//! files; read the diff before committing.

use std::path::{Path, PathBuf};
use std::process::Command;

struct Outcome {
    code: i32,
    stderr: String,
}

fn run_case(case: &Path, out: &Path) -> Outcome {
    let mut args: Vec<String> = vec!["run".into()];
    if case.extension().is_some_and(|e| e == "ron") {
        args.push(case.display().to_string());
    } else {
        let text = std::fs::read_to_string(case).unwrap();
        args.extend(text.lines().map(str::to_string));
        // an .args file that starts with `sweep` is a sweep's arguments
        if args.get(1).is_some_and(|a| a == "sweep") {
            args.remove(0);
        }
    }
    if !args.iter().any(|a| a == "--out") {
        args.push("--out".into());
        args.push(out.display().to_string());
    }
    let o = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(&args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).replace(&out.display().to_string(), "<out>");
    Outcome {
        code: o.status.code().unwrap_or(-1),
        stderr,
    }
}

fn cases(folder: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(format!("tests/bad_inputs/{folder}"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron" || e == "args"))
        .collect();
    v.sort();
    v
}

/// Runs every case of `folder`, compares with the expected files, and
/// returns the cases with their output folders.
fn check_folder(folder: &str, expected_code: i32) -> Vec<(PathBuf, PathBuf)> {
    let update = std::env::var("UPDATE_EXPECTED").is_ok_and(|v| v == "1");
    let mut failures = Vec::new();
    let mut done = Vec::new();
    for case in cases(folder) {
        let name = case.file_stem().unwrap().to_string_lossy().into_owned();
        let out = std::env::temp_dir().join(format!("fpiac-bad-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        let o = run_case(&case, &out);
        let text = format!("exit: {}\n{}", o.code, o.stderr);
        let expected_path = case.with_extension("expected");
        assert!(
            !o.stderr.contains("panicked"),
            "{name}: a panic\n{}",
            o.stderr
        );
        assert!(
            !o.stderr.contains("RUST_BACKTRACE"),
            "{name}: a panic\n{}",
            o.stderr
        );
        assert_eq!(o.code, expected_code, "{name}: exit code\n{}", o.stderr);
        if update {
            std::fs::write(&expected_path, &text).unwrap();
        } else {
            match std::fs::read_to_string(&expected_path) {
                Ok(expected) if expected == text => {}
                Ok(expected) => failures.push(format!(
                    "{name}:\n--- expected\n{expected}\n--- actual\n{text}"
                )),
                Err(_) => failures.push(format!("{name}: no {}", expected_path.display())),
            }
        }
        done.push((case, out));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    done
}

#[test]
fn every_bad_input_exits_2_with_its_message() {
    let done = check_folder("cases", 2);
    assert!(done.len() >= 35, "{} cases", done.len());
    for (_, out) in done {
        assert!(
            !out.join("signals.csv").exists(),
            "nothing is run on bad input"
        );
    }
}

#[test]
fn every_output_failure_exits_4() {
    // not the user's input: the output cannot be written
    let done = check_folder("io", 4);
    assert!(!done.is_empty());
}

#[test]
fn every_fault_exits_3_and_keeps_the_signals() {
    let done = check_folder("faults", 3);
    assert_eq!(done.len(), 6);
    for (case, out) in done {
        let csv = std::fs::read_to_string(out.join("signals.csv"))
            .unwrap_or_else(|e| panic!("{}: {e}", case.display()));
        let rows = csv.lines().count() - 1;
        let o = run_case(&case, &out);
        // the note states the recorded cycles: "cycles 0..K (t <= ...)"
        let k: usize = o
            .stderr
            .split("cycles 0..")
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("{}: no note in {}", case.display(), o.stderr));
        assert_eq!(rows, k + 1, "{}", case.display());
        assert!(csv.lines().skip(1).all(|l| {
            l.split(',')
                .all(|v| v.parse::<f64>().is_ok_and(f64::is_finite))
        }));
        let mut names: Vec<_> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        assert_eq!(
            names,
            ["signals.csv", "signals.manifest.ron"],
            "no temporary file left"
        );
        let manifest = std::fs::read_to_string(out.join("signals.manifest.ron")).unwrap();
        assert!(manifest.contains("exit_code: Some(3)"), "{manifest}");
        assert!(manifest.contains("status: \"fault: "), "{manifest}");
        std::fs::remove_dir_all(&out).unwrap();
    }
}

#[test]
fn ctrl_c_keeps_the_signals_and_leaves_no_partial_file() {
    let out = std::env::temp_dir().join(format!("fpiac-interrupt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let child = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(["run", "tests/bad_inputs/long_run.ron", "--out"])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    // (after the warning that the log of this long run will be big)
    assert!(
        stderr
            .lines()
            .any(|l| l.starts_with("interrupted at cycle ")),
        "{stderr}"
    );
    assert!(
        stderr.contains("  note: the signals of cycles 0.."),
        "{stderr}"
    );
    let csv = std::fs::read_to_string(out.join("signals.csv")).unwrap();
    assert!(csv.lines().count() > 2);
    assert!(csv.ends_with('\n'));
    let mut names: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    assert_eq!(names, ["signals.csv", "signals.manifest.ron"]);
    let manifest = std::fs::read_to_string(out.join("signals.manifest.ron")).unwrap();
    assert!(
        manifest.contains("status: \"interrupted by SIGINT\"") && manifest.contains("Some(130)"),
        "{manifest}"
    );
    std::fs::remove_dir_all(&out).unwrap();
}
