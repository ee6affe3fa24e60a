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
fn unwritable_output_folder_exits_4() {
    let dir = temp_dir("blocked");
    std::fs::write(&dir, "a file, not a folder").unwrap();
    let (code, _, err) = fpiac(&[
        "run",
        "graphs/demo_filtered_sine.ron",
        "--out",
        dir.join("sub").to_str().unwrap(),
    ]);
    assert_eq!(code, 4, "{err}");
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
    // an output's own kind is shown even where its dimension follows the
    // inputs; Gain's example states its kind
    assert!(out.contains("  inputs:  desired: any[n]\n  outputs: u: force[n]\n"));
    assert!(out.contains(
        "  example: (k: 2.0, kind: Force)\n  inputs:  u: any[n]\n  outputs: y: force[n]\n"
    ));
    assert!(out.contains("  outputs: y: (as inputs)\n"));
}

#[test]
fn a_run_writes_its_manifest_and_echoes_its_overrides() {
    let dir = temp_dir("manifest");
    let d = dir.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["run", "graphs/demo_filtered_sine.ron", "--out", d];
        args.extend(extra);
        fpiac(&args)
    };
    let (code, out, err) = run(&["--set", "gain.k=0.5", "--duration", "0.071"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.lines()
            .any(|l| l == "overrides: --set gain.k=0.5 --duration 0.071"),
        "{out}"
    );
    let manifest_line = format!("manifest: {d}/signals.manifest.ron");
    assert_eq!(out.lines().last(), Some(manifest_line.as_str()), "{out}");
    let m = std::fs::read_to_string(dir.join("signals.manifest.ron")).unwrap();
    for field in [
        "fpiac: \"0.1.0\"",
        "command: \"run\"",
        "graph: \"graphs/demo_filtered_sine.ron\"",
        "graph_hash: \"",
        "\"--set gain.k=0.5\"",
        "\"--duration 0.071\"",
        "dt: 0.001",
        "cycles: 71",
        "done: 71",
        "wall_s: ",
        "status: \"ok\"",
        "exit_code: Some(0)",
    ] {
        assert!(m.contains(field), "{field} not in\n{m}");
    }
    // the same run again replaces it (nothing is lost: runs are deterministic)
    let before = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
    let (code, _, err) = run(&["--set", "gain.k=0.5", "--duration", "0.071"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("signals.csv")).unwrap(),
        before
    );
    // another run is refused before it runs, the earlier one kept
    let (code, out, err) = run(&["--duration", "0.071"]);
    assert_eq!(code, 2);
    assert_eq!(out, "");
    assert_eq!(
        err,
        format!(
            "error: `{d}/signals.csv` holds an earlier run with other settings (see `{d}/signals.manifest.ron`); nothing was run\n  help: add `--overwrite` to replace it, or choose another folder with `--out DIR`\n"
        )
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("signals.csv")).unwrap(),
        before
    );
    // a CSV with no manifest (an older fpiac) is kept as well
    std::fs::remove_file(dir.join("signals.manifest.ron")).unwrap();
    let (code, _, err) = run(&["--set", "gain.k=0.5", "--duration", "0.071"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("holds an earlier run with no manifest"),
        "{err}"
    );
    // --overwrite replaces it
    let (code, _, err) = run(&["--duration", "0.071", "--overwrite"]);
    assert_eq!(code, 0, "{err}");
    let m = std::fs::read_to_string(dir.join("signals.manifest.ron")).unwrap();
    assert!(!m.contains("gain.k"), "{m}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_sweep_writes_its_manifest_and_refuses_to_replace_another_sweep() {
    let dir = temp_dir("sweep-manifest");
    let d = dir.to_str().unwrap();
    let sweep = |extra: &[&str]| {
        let mut args = vec![
            "sweep",
            "graphs/demo_filtered_sine.ron",
            "--duration",
            "0.1",
            "--grid",
            "gain.k=[0.5,1.0]",
            "--out",
            d,
        ];
        args.extend(extra);
        fpiac(&args)
    };
    let (code, out, err) = sweep(&[]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("overrides (every run): --duration 0.1"),
        "{out}"
    );
    let m = std::fs::read_to_string(dir.join("sweep.manifest.ron")).unwrap();
    for field in [
        "command: \"sweep\"",
        "\"--grid gain.k=[0.5,1.0]\"",
        "cycles: 2",
        "done: 2",
        "status: \"ok\"",
    ] {
        assert!(m.contains(field), "{field} not in\n{m}");
    }
    assert_eq!(sweep(&[]).0, 0, "the same sweep again");
    let (code, _, err) = sweep(&["--settle", "0.05"]);
    assert_eq!(code, 2);
    assert!(err.contains("sweep.csv` holds an earlier run"), "{err}");
    assert_eq!(sweep(&["--settle", "0.05", "--overwrite"]).0, 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn summaries_read_well() {
    // one run on one thread, in the singular
    let dir = temp_dir("singular");
    let (code, out, err) = fpiac(&[
        "sweep",
        "graphs/demo_filtered_sine.ron",
        "--duration",
        "0.1",
        "--grid",
        "gain.k=[0.5]",
        "--threads",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let first = out.lines().next().unwrap();
    assert!(
        first.starts_with("demo_filtered_sine: 1 run (1 ok, 0 stopped or invalid) in "),
        "{first}"
    );
    assert!(first.ends_with(" s wall on 1 thread"), "{first}");
    std::fs::remove_dir_all(&dir).unwrap();
    // 71 cycles of 1 ms: 0.071 s, not 0.07100000000000001 s; the plots
    // line after the summary and the signals line
    let dir = temp_dir("plots-order");
    let fig13 = [
        "run",
        "graphs/fig13_springs_affine.ron",
        "--duration",
        "0.071",
        "--out",
        dir.to_str().unwrap(),
    ];
    assert_eq!(fpiac(&fig13).0, 0);
    let before = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
    // the same run with its panels: the same signals, so not refused
    let (code, out, err) = fpiac(&[
        "run",
        "graphs/fig13_springs_affine.ron",
        "--duration",
        "0.071",
        "--plots",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[0].starts_with("fig13_springs_affine: 71 cycles, 0.071 s simulated, "),
        "{out}"
    );
    assert!(lines[1].starts_with("signals: "), "{out}");
    assert_eq!(lines[2], "overrides: --duration 0.071", "{out}");
    assert!(lines[3].starts_with("plots: "), "{out}");
    assert!(lines[4].starts_with("manifest: "), "{out}");
    assert_eq!(
        std::fs::read_to_string(dir.join("signals.csv")).unwrap(),
        before
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn each_layer_has_its_exit_code() {
    let blocked = temp_dir("io-layer");
    std::fs::write(&blocked, "a file, not a folder").unwrap();
    let out = blocked.join("sub");
    let out = out.to_str().unwrap();
    // I/O: the output folder cannot be created (run and sweep alike)
    let (code, _, err) = fpiac(&["run", "graphs/demo_filtered_sine.ron", "--out", out]);
    assert_eq!(code, 4, "{err}");
    let (code, _, err) = fpiac(&[
        "sweep",
        "graphs/demo_filtered_sine.ron",
        "--grid",
        "gain.k=[1.0]",
        "--out",
        out,
    ]);
    assert_eq!(code, 4, "{err}");
    assert_eq!(
        err,
        format!("error: cannot create the output folder `{out}`: Not a directory (os error 20)\n")
    );
    std::fs::remove_file(&blocked).unwrap();
    // input: a graph that does not load, a flag that cannot work, a
    // shard file that does not exist
    let (code, _, err) = fpiac(&["check", "no/such.ron"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = fpiac(&[
        "sweep",
        "graphs/demo_filtered_sine.ron",
        "--grid",
        "gain.k=[1.0]",
        "--settle=-1",
    ]);
    assert_eq!(
        (code, err.as_str()),
        (2, "error: --settle -1: must be a time >= 0 (s)\n")
    );
    let (code, _, err) = fpiac(&["sweep", "merge", "no/such.csv", "--out", "/tmp/x.csv"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.starts_with("error: no/such.csv: cannot read: "),
        "{err}"
    );
}

/// `fpiac blocks | head -1`, `fpiac run ... 2>&1 | head -1`: a reader that
/// leaves early is no error (exit 0, no panic), and the run's files are
/// written all the same.
#[test]
fn a_reader_that_leaves_early_is_no_error() {
    use std::process::Stdio;
    let dir = temp_dir("closed");
    let cases: [(&[&str], bool); 3] = [
        (&["blocks"], true),
        (&["dot", "graphs/fig13_springs_affine.ron"], true),
        (
            &[
                "run",
                "graphs/demo_filtered_sine.ron",
                "--out",
                dir.to_str().unwrap(),
            ],
            false,
        ),
    ];
    for (args, on_stdout) in cases {
        // the pipe is closed before the program writes to it
        let mut c = Command::new(env!("CARGO_BIN_EXE_fpiac"));
        c.args(args);
        if on_stdout {
            c.stdout(Stdio::piped()).stderr(Stdio::null());
        } else {
            c.stderr(Stdio::piped()).stdout(Stdio::null());
        }
        let mut child = c.spawn().unwrap();
        drop(child.stdout.take());
        drop(child.stderr.take());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(0), "{args:?}");
    }
    assert!(dir.join("signals.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The README's main command prints its metrics in the summary line: the
/// RMS and maximum of the graph's tracking error from `min(3 s, duration /
/// 2)` and its largest control force, the numbers that the written CSV
/// gives; without adaptivity the error is larger (the method's benefit is
/// in the first line a newcomer sees).
#[test]
fn the_summary_line_gives_the_graphs_metrics() {
    let mut rms = Vec::new();
    for adaptive in ["true", "false"] {
        let dir = temp_dir(&format!("metrics-{adaptive}"));
        let (code, out, err) = fpiac(&[
            "run",
            "graphs/ur5_fpiac.ron",
            "--out",
            dir.to_str().unwrap(),
            "--duration",
            "4",
            "--set",
            &format!("deformation.adaptive={adaptive}"),
        ]);
        assert_eq!(code, 0, "{err}");
        let line = out.lines().next().unwrap();
        let csv = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        let cols = |prefix: &str| -> Vec<usize> {
            (0..header.len())
                .filter(|&i| header[i].starts_with(prefix))
                .collect()
        };
        let (errors, forces) = (cols("tracking_error.y["), cols("model.u["));
        let settled: Vec<f64> = rows
            .iter()
            .filter(|r| r[0] >= 2.0 - 1e-9)
            .flat_map(|r| errors.iter().map(|&i| r[i]).collect::<Vec<_>>())
            .collect();
        let r = (settled.iter().map(|e| e * e).sum::<f64>() / settled.len() as f64).sqrt();
        let max = settled.iter().fold(0.0f64, |m, e| m.max(e.abs()));
        let force = rows
            .iter()
            .flat_map(|r| forces.iter().map(|&i| r[i]).collect::<Vec<_>>())
            .fold(0.0f64, |m, f| m.max(f.abs()));
        let want = format!(
            " cycles/s; tracking error RMS {r:.3e}, max {max:.3e} for t >= 2 s; max force {force:.1}"
        );
        assert!(
            line.starts_with("ur5_fpiac: 4000 cycles, 4 s simulated, "),
            "{line}"
        );
        assert!(line.ends_with(&want), "{line}\nwanted the end {want}");
        rms.push(r);
    }
    assert!(
        rms[1] > 3.0 * rms[0],
        "adaptive {:.3e}, not {:.3e}",
        rms[0],
        rms[1]
    );
}

/// `fpiac check`'s standard error for `args`, after checking it succeeds.
fn check_warnings(args: &[&str]) -> String {
    let mut all = vec!["check"];
    all.extend_from_slice(args);
    let (code, _, stderr) = fpiac(&all);
    assert_eq!(code, 0, "{stderr}");
    stderr
}

#[test]
fn check_warns_of_discretisations_unstable_at_their_period() {
    let fig13 = "graphs/fig13_springs_affine.ron";
    assert_eq!(check_warnings(&[fig13]), "");
    assert_eq!(
        check_warnings(&[fig13, "--dt", "0.3"]),
        "warning: block `filter` (ChainFilter), parameter `lambda`: lambda T = 1000 * 0.3 = 300 >= 2: the Euler step is unstable (its pole 1 - lambda T = -299 is on or outside the unit circle)\n  help: lambda T <= 1 settles without overshoot: `lambda` <= 3.33333 (1/s) or a period <= 0.001 s\n"
    );
    // the limit is lambda T = 2 itself, at the block's own period
    assert_eq!(check_warnings(&[fig13, "--dt", "0.00199"]), "");
    assert!(check_warnings(&[fig13, "--dt", "0.002"]).contains("lambda T = 1000 * 0.002 = 2 >= 2"));
    // poles -0.4 +- 1.96i: forward Euler is stable for T < 2 * 0.4 / 4 = 0.2
    let pid = ["graphs/demo_pid.ron", "--set", "plant.method=ForwardEuler"];
    assert_eq!(check_warnings(&[&pid[..], &["--dt", "0.19"]].concat()), "");
    assert_eq!(
        check_warnings(&[&pid[..], &["--dt", "0.5"]].concat()),
        "warning: block `plant` (TransferFunction), parameter `method`: ForwardEuler at the period T = 0.5 s puts the stable pole s = -0.4 + 1.95959i at z = 1 + T s, |z| = 1.26491 >= 1: the discretisation is unstable\n  help: forward Euler needs T < 0.2 s for this system; Zoh, Foh, Tustin and BackwardEuler are stable at every period for a stable system\n"
    );
    // the other methods are A-stable
    assert_eq!(check_warnings(&["graphs/demo_pid.ron", "--dt", "0.5"]), "");
    let motor = "graphs/control/pid_dc_motor.ron";
    let warned = check_warnings(&[
        motor,
        "--set",
        "motor_none.method=ForwardEuler",
        "--dt",
        "0.25",
    ]);
    assert!(
        warned.starts_with("warning: block `motor_none` (StateSpace), parameter `method`: ForwardEuler at the period T = 0.25 s puts the stable pole s = -9.9975 at z = 1 + T s, |z| = 1.49937 >= 1: the discretisation is unstable\n  help: forward Euler needs T < 0.20005 s"),
        "{warned}"
    );
    assert_eq!(
        warned.lines().filter(|l| l.starts_with("warning")).count(),
        1,
        "{warned}"
    );
}

#[test]
fn compile_says_to_build_in_fpiacs_own_target_folder() {
    let out = temp_dir("compile-target");
    let compile = |target: Option<&str>| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_fpiac"));
        c.args(["compile", "graphs/demo_pid.ron", "--out"])
            .arg(&out);
        match target {
            Some(t) => c.env("CARGO_TARGET_DIR", t),
            None => c.env_remove("CARGO_TARGET_DIR"),
        };
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let line = |target: &str| {
        format!(
            "build and run: CARGO_TARGET_DIR={target} cargo run --release --manifest-path {}/Cargo.toml -- ",
            out.display()
        )
    };
    let said = compile(Some("/elsewhere/target"));
    assert!(said.contains(&line("/elsewhere/target")), "{said}");
    let own = std::fs::canonicalize(env!("CARGO_MANIFEST_DIR"))
        .unwrap()
        .join("target");
    let said = compile(None);
    assert!(said.contains(&line(&own.display().to_string())), "{said}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn figures_only_regenerates_the_folders_named_and_refuses_an_unknown_one() {
    let (code, _, stderr) = fpiac(&["figures", "--only", "fig13_a7,fig99"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.starts_with(
            "error: --only: no figure folder `fig99`; the folders are: fig01, fig03, "
        ),
        "{stderr}"
    );
    assert!(stderr.contains(", map_fig05_lambda_sigma"), "{stderr}");
    let out = temp_dir("figures_only");
    let (code, stdout, stderr) = fpiac(&[
        "figures",
        "--only",
        "control/pid_dc_motor",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.starts_with("2 panels in "), "{stdout}");
    let dirs: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(dirs, ["control"]);
    std::fs::remove_dir_all(&out).unwrap();
}
