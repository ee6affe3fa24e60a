//! The catalogue of bad inputs and run-time faults, each run through the
//! binary with its whole standard error pinned in `<case>.expected` (first
//! line `exit: N`; `cases/` exit 2, `faults/` 3, `io/` 4). A case is `<case>.ron` (run as `fpiac run <case>.ron`)
//! or `<case>.args` (the arguments of `fpiac run`, one per line; of
//! `fpiac sweep` when the first line is `sweep`).
//! `UPDATE_EXPECTED=1 cargo test --test bad_inputs` rewrites the expected
//! files; read the diff before committing.

#[path = "../common/files.rs"]
mod files;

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
    assert_eq!(done.len(), 8);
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
        let names = files::file_names(&out);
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
    let names = files::file_names(&out);
    assert_eq!(names, ["signals.csv", "signals.manifest.ron"]);
    let manifest = std::fs::read_to_string(out.join("signals.manifest.ron")).unwrap();
    assert!(
        manifest.contains("status: \"interrupted by SIGINT\"") && manifest.contains("Some(130)"),
        "{manifest}"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

/// The stderr lines that carry positions and messages (`error:`, `warning:`,
/// `included from`, the summary), with the variant's folder written as the
/// catalogue's and every `cases/NAME.ron:L` moved up by `shift` lines.
fn positions(stderr: &str, folder: &Path, shift: usize) -> Vec<String> {
    let root = folder.display().to_string();
    stderr
        .lines()
        .map(|l| l.replace(&root, "tests/bad_inputs"))
        .filter(|l| {
            l.contains("tests/bad_inputs/") || l.starts_with("error") || l.starts_with("warning")
        })
        .map(|l| {
            let mut out = String::new();
            let mut rest = l.as_str();
            // `cases/NAME.ron:L` -> `cases/NAME.ron:(L - shift)`
            while let Some(i) = rest.find(".ron:") {
                let (head, tail) = rest.split_at(i + 5);
                out.push_str(head);
                let digits: String = tail.chars().take_while(char::is_ascii_digit).collect();
                let in_case = head
                    .rsplit(' ')
                    .next()
                    .is_some_and(|p| p.contains("cases/"));
                match digits.parse::<usize>() {
                    Ok(line) if in_case => out.push_str(&moved(line, shift)),
                    _ => out.push_str(&digits),
                }
                rest = &tail[digits.len()..];
            }
            out.push_str(rest);
            shift_line_mentions(&out, shift)
        })
        .collect()
}

/// Line `line` of a variant as a line of the case (a line inside the
/// copied comment says so).
fn moved(line: usize, shift: usize) -> String {
    line.checked_sub(shift)
        .filter(|&l| l > 0)
        .map_or_else(|| format!("{line} (inside the copy)"), |l| l.to_string())
}

/// `(line L)` in a message (another place in the same file) moved up by
/// `shift`.
fn shift_line_mentions(l: &str, shift: usize) -> String {
    let mut out = String::new();
    let mut rest = l;
    while let Some(i) = rest.find("(line ") {
        let (head, tail) = rest.split_at(i + 6);
        out.push_str(head);
        let digits: String = tail.chars().take_while(char::is_ascii_digit).collect();
        match digits.parse::<usize>() {
            Ok(line) => out.push_str(&moved(line, shift)),
            Err(_) => out.push_str(&digits),
        }
        rest = &tail[digits.len()..];
    }
    out.push_str(rest);
    out
}

/// A held-out check of where errors point: every case of `cases/` is run
/// again with its whole text copied into comments, before it (every line
/// then moves by the copy's length) and after it. A position found by
/// searching the text would land in the copy, which holds every block,
/// parameter, wire and log entry of the case; positions from the parser do
/// not move, and no message changes.
#[test]
fn comments_that_look_like_the_graph_move_no_error() {
    let folder = std::env::temp_dir().join(format!("fpiac-held-out-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(folder.join("cases")).unwrap();
    // the subsystem and URDF files the cases name, at the same relative place
    for dir in ["subsystems", "urdf"] {
        let target = std::fs::canonicalize(format!("tests/bad_inputs/{dir}")).unwrap();
        std::os::unix::fs::symlink(target, folder.join(dir)).unwrap();
    }
    let mut failures = Vec::new();
    let mut checked = 0;
    for case in cases("cases") {
        if case.extension().is_none_or(|e| e != "ron") {
            continue;
        }
        let name = case.file_name().unwrap();
        // (the case that is not UTF-8 has no text to copy)
        let Ok(text) = std::fs::read_to_string(&case) else {
            continue;
        };
        let commented: String = text.lines().map(|l| format!("// {l}\n")).collect();
        let copy = folder.join("cases").join(name);
        let out = folder.join("out");
        let original = run_case(&case, &out);
        let want = positions(&original.stderr, &folder, 0);
        for (variant, shift) in [
            (format!("{commented}{text}"), text.lines().count()),
            (format!("{text}\n{commented}"), 0),
        ] {
            std::fs::write(&copy, variant).unwrap();
            let got = run_case(&copy, &out);
            let got_lines = positions(&got.stderr, &folder, shift);
            if got.code != original.code || got_lines != want {
                failures.push(format!(
                    "{} (copy {}): exit {} not {}\n--- expected\n{}\n--- actual\n{}",
                    case.display(),
                    if shift > 0 { "before" } else { "after" },
                    got.code,
                    original.code,
                    want.join("\n"),
                    got_lines.join("\n")
                ));
            }
        }
        checked += 1;
    }
    std::fs::remove_dir_all(&folder).unwrap();
    assert!(checked >= 40, "{checked} cases");
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// Every case whose error is caused by one parameter names it (`parameter
/// `k``, `missing parameter `g``, `unknown parameter `lambda_A``).
#[test]
fn an_error_caused_by_a_parameter_names_it() {
    let cases = [
        ("cases/delay_initial_length", "initial"),
        ("cases/filter_order_zero", "order"),
        ("cases/infinite_parameter", "amplitude"),
        ("cases/inverse_dynamics_non_square", "actuated"),
        ("cases/inverse_dynamics_singular", "actuated"),
        ("cases/lambda_a_out_of_range", "lambda_a"),
        ("cases/missing_parameter", "lambda"),
        ("cases/misspelt_parameter", "lambda_A"),
        ("cases/model_missing_parameter", "g"),
        ("cases/model_parameter_type", "model.masses"),
        ("cases/nan_parameter", "k"),
        ("cases/negative_sigma", "sigma"),
        ("cases/pid_back_calculation", "anti_windup"),
        ("cases/pid_filter_coefficient", "n"),
        ("cases/pid_limits", "lower"),
        ("cases/r_a_not_positive", "r_a"),
        ("cases/spring_rest_length", "model.l2"),
        ("cases/syntax_bad_number", "k"),
        ("cases/wrong_parameter_type", "lambda"),
        ("faults/r_a_exceeded", "r_a"),
    ];
    for (case, param) in cases {
        let expected =
            std::fs::read_to_string(format!("tests/bad_inputs/{case}.expected")).unwrap();
        let named = format!("parameter `{param}`");
        assert!(
            expected
                .lines()
                .any(|l| l.starts_with("error") && l.contains(&named)),
            "{case}: {expected}"
        );
    }
}
