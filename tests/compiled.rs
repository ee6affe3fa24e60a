//! Compiled graphs (`fpiac compile`) write the engine's CSV byte for byte:
//! every graph under `graphs/` that runs, and every golden configuration
//! (the paper's and the robots'), run by `fpiac run` and by one compiled
//! binary holding all of them (one Cargo project, built once, in the
//! target folder of this build so that fpiac's dependencies are not
//! compiled again). Also the errors of `fpiac compile` and of a compiled
//! binary.

#[path = "paper/configs.rs"]
#[allow(dead_code)]
mod configs;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

#[path = "common/files.rs"]
mod files;
#[path = "robots/configs.rs"]
mod robot_configs;

fn fpiac() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fpiac"))
}

/// This build's target folder (`.../target`, above `debug/fpiac`).
fn target_dir() -> PathBuf {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_fpiac"));
    exe.parent()
        .and_then(Path::parent)
        .expect("the binary lies in <target>/<profile>/")
        .to_path_buf()
}

/// The graphs in `folder` that build (`fpiac check` passes).
fn runnable_in(folder: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(folder)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .filter(|p| {
            fpiac()
                .arg("check")
                .arg(p)
                .output()
                .unwrap()
                .status
                .success()
        })
        .collect();
    v.sort();
    v
}

/// The graphs under `graphs/`, `graphs/control/` and `graphs/comparison/`
/// that build.
fn runnable_graphs() -> Vec<PathBuf> {
    let mut v = runnable_in("graphs");
    v.extend(runnable_in("graphs/control"));
    v.extend(runnable_in("graphs/comparison"));
    v
}

/// More graphs: subsystems (nested, twice, with rates), a feedback delay,
/// a block that reads its own output and a slow block.
fn more_graphs() -> Vec<PathBuf> {
    let mut v = runnable_in("tests/engine/graphs/subsystems");
    v.extend(runnable_in("tests/engine/graphs"));
    v.extend(runnable_in("tests/compiled"));
    v
}

/// The compiled binary of every runnable graph, generated and built once.
fn binary() -> &'static PathBuf {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        let target = target_dir();
        let dir = target.join("compiled-graphs");
        let mut graphs = runnable_graphs();
        assert!(graphs.len() >= 15, "graphs found: {graphs:?}");
        graphs.extend(more_graphs());
        let out = fpiac()
            .arg("compile")
            .args(&graphs)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .arg("build")
            .arg("--quiet")
            .arg("--manifest-path")
            .arg(dir.join("Cargo.toml"))
            .env("CARGO_TARGET_DIR", &target)
            .status()
            .unwrap();
        assert!(status.success(), "the generated project does not build");
        let profile = PathBuf::from(env!("CARGO_BIN_EXE_fpiac"));
        profile.parent().unwrap().join("compiled-graphs")
    })
}

fn module(file: &Path) -> String {
    file.file_stem()
        .unwrap()
        .to_string_lossy()
        .replace(['-', '.'], "_")
}

/// Runs `graphs/<graph>.ron` with `set` both ways; panics unless the CSVs
/// are equal.
fn same_csv(graph: &str, set: &[&str], extra: &[&str]) {
    same_csv_of(&PathBuf::from(format!("graphs/{graph}.ron")), set, extra);
}

/// Runs `file` with `set` both ways; panics unless the CSVs are equal.
fn same_csv_of(file: &Path, set: &[&str], extra: &[&str]) {
    let graph = module(file);
    let base = std::env::temp_dir().join(format!(
        "fpiac-compiled-{}-{graph}-{}",
        std::process::id(),
        set.join(",")
            .replace(['/', '{', '}', '[', ']', '=', ','], "_")
    ));
    let (e, c) = (base.join("engine"), base.join("compiled"));
    let sets: Vec<String> = set
        .iter()
        .flat_map(|s| ["--set".to_string(), s.to_string()])
        .collect();
    let engine = fpiac()
        .arg("run")
        .arg(file)
        .args(&sets)
        .args(extra)
        .arg("--out")
        .arg(&e)
        .output()
        .unwrap();
    let compiled = Command::new(binary())
        .arg(&graph)
        .args(&sets)
        .args(extra)
        .arg("--out")
        .arg(&c)
        .output()
        .unwrap();
    assert_eq!(
        engine.status.code(),
        compiled.status.code(),
        "{graph} {set:?}: exit codes; engine: {}; compiled: {}",
        String::from_utf8_lossy(&engine.stderr),
        String::from_utf8_lossy(&compiled.stderr)
    );
    if !engine.status.success() {
        // the same fault, in the same words
        let first = |o: &std::process::Output| {
            String::from_utf8_lossy(&o.stderr)
                .lines()
                .next()
                .unwrap_or("")
                .to_string()
        };
        assert_eq!(first(&engine), first(&compiled), "{graph} {set:?}");
    }
    let a = std::fs::read(e.join("signals.csv")).unwrap();
    let b = std::fs::read(c.join("signals.csv")).unwrap();
    assert!(a.len() > 100, "{graph}: {} bytes", a.len());
    assert!(
        a == b,
        "{graph} {set:?}: the compiled CSV differs from the engine's"
    );
    std::fs::remove_dir_all(&base).unwrap();
}

#[test]
fn every_graph_compiled_writes_the_engines_csv() {
    for g in runnable_graphs() {
        same_csv_of(&g, &[], &[]);
    }
}

#[test]
fn subsystems_rates_and_self_reading_blocks_compiled_write_the_engines_csv() {
    let more = more_graphs();
    assert!(more.len() >= 7, "{more:?}");
    for g in more {
        same_csv_of(&g, &[], &[]);
    }
}

#[test]
fn every_golden_configuration_compiled_writes_the_engines_csv() {
    for c in configs::CONFIGS {
        same_csv(c.graph, c.set, &[]);
    }
    for c in robot_configs::CONFIGS {
        same_csv(c.graph, c.set, &[]);
    }
}

#[test]
fn run_options_work_compiled() {
    // --dt and --duration change the cycles, --log all every column
    same_csv(
        "fig13_springs_affine",
        &["desired.a=5.0"],
        &["--dt", "0.002", "--duration", "3"],
    );
    same_csv(
        "fig05_corrupted_arm",
        &[],
        &["--log", "all", "--duration", "2"],
    );
    // one row in N
    same_csv("fig13_springs_affine", &[], &["--log-every", "7"]);
    // a run-time fault: exit 3, the same message, the rows before it
    same_csv("fig13_springs_affine", &["desired.a=-1.0"], &[]);
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_graph_of_another_structure_is_refused_by_the_compiled_binary() {
    let out = Command::new(binary())
        .args([
            "fig13_springs_affine",
            "--graph",
            "graphs/fig26_springs_complex.ron",
            "--log",
            "none",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(
        e.starts_with("error: graphs/fig26_springs_complex.ron: the graph's structure differs from the one compiled from `"),
        "{e}"
    );
    assert!(e.contains("regenerate with `fpiac compile`"), "{e}");
    // a rate is structure too
    let e = refused_with("rates.filter=2");
    assert!(
        e.contains("compiled from `") && e.contains(": block `filter` (ChainFilter): its rate\n"),
        "{e}"
    );
    // and so are a structural parameter's (the plant's substeps), while a
    // parameter's value is not (`run_options_work_compiled` sets `desired.a`)
    let e = refused_with("plant.substeps=3");
    assert!(
        e.contains(": block `plant` (Plant): plant.substeps: compiled 1, given 3\n"),
        "{e}"
    );
}

/// The compiled Fig. 13 run with `--set set`: its standard error, after
/// checking that it exits 2 (a structure other than the compiled one).
fn refused_with(set: &str) -> String {
    let out = Command::new(binary())
        .args(["fig13_springs_affine", "--set", set, "--log", "none"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    stderr(&out)
}

#[test]
fn an_unknown_graph_name_is_refused_by_the_compiled_binary() {
    let out = Command::new(binary()).arg("fig99").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(
        e.starts_with("error: unknown graph `fig99`; the compiled graphs are: "),
        "{e}"
    );
    assert!(e.contains("fig13_springs_affine"), "{e}");
}

#[test]
fn compile_refuses_an_invalid_graph_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("fpiac-compile-bad-{}", std::process::id()));
    let bad = dir.join("bad.ron");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        &bad,
        r#"(name: "bad", dt: 0.001, duration: 1.0, blocks: {"g": {"Gain": (k: 2.0)}}, wires: [])"#,
    )
    .unwrap();
    let out = fpiac()
        .arg("compile")
        .arg(&bad)
        .arg("--out")
        .arg(dir.join("p"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.contains("bad.ron"), "{e}");
    assert!(e.contains("input `g.u` is not connected"), "{e}");
    assert!(!dir.join("p").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn compile_refuses_two_graphs_of_one_module_name() {
    let dir = std::env::temp_dir().join(format!("fpiac-compile-twice-{}", std::process::id()));
    let out = fpiac()
        .args([
            "compile",
            "graphs/fig13_springs_affine.ron",
            "graphs/fig13_springs_affine.ron",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).starts_with("error: two graphs compile to the module `fig13_springs_affine` (`graphs/fig13_springs_affine.ron`): give them other file names"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.exists());
}

#[test]
fn compile_into_a_folder_that_cannot_be_made_exits_4() {
    let dir = std::env::temp_dir().join(format!("fpiac-compile-file-{}", std::process::id()));
    std::fs::write(&dir, "a file, not a folder").unwrap();
    let out = fpiac()
        .args(["compile", "graphs/fig13_springs_affine.ron", "--out"])
        .arg(dir.join("p"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(4));
    assert!(
        stderr(&out).starts_with("error: cannot create the output folder `"),
        "{}",
        stderr(&out)
    );
    std::fs::remove_file(&dir).unwrap();
}

#[test]
fn compile_refuses_a_missing_graph_file() {
    let out = fpiac()
        .args(["compile", "graphs/no_such_graph.ron", "--out", "/tmp/never"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        stderr(&out),
        "error: cannot read `graphs/no_such_graph.ron`: No such file or directory (os error 2)\n"
    );
}

#[test]
fn the_compiled_binary_reports_bad_options_and_outputs() {
    // --set without `=`: the message of `fpiac run`
    let out = Command::new(binary())
        .args([
            "fig13_springs_affine",
            "--set",
            "desired.a",
            "--log",
            "none",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("--set desired.a: expected BLOCK.PARAM=VALUE"),
        "{}",
        stderr(&out)
    );
    // an output folder under a file: exit 4
    let file = std::env::temp_dir().join(format!("fpiac-compiled-file-{}", std::process::id()));
    std::fs::write(&file, "a file").unwrap();
    let out = Command::new(binary())
        .args(["fig13_springs_affine", "--duration", "0.01", "--out"])
        .arg(file.join("out"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(4));
    assert!(
        stderr(&out).starts_with(&format!(
            "error: cannot create the output folder `{}`: ",
            file.join("out").display()
        )),
        "{}",
        stderr(&out)
    );
    std::fs::remove_file(&file).unwrap();
    // --log takes none or all
    let out = Command::new(binary())
        .args(["fig13_springs_affine", "--log", "some"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    // --log-every 0: the message of `fpiac run`
    let out = Command::new(binary())
        .args(["fig13_springs_affine", "--log-every", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        stderr(&out).trim_end(),
        "error: --log-every 0: keep one row in N needs N >= 1"
    );
}

/// SIGINT, SIGTERM and SIGHUP stop a compiled run at a cycle boundary, as
/// they stop `fpiac run`: exit 128 + the signal, the note naming the last
/// cycle written, a complete `signals.csv` (no partial file left) whose rows
/// are the engine's.
#[test]
fn each_termination_signal_stops_a_compiled_run_and_keeps_its_rows() {
    let base = std::env::temp_dir().join(format!("fpiac-compiled-sig-{}", std::process::id()));
    let engine = base.join("engine");
    let out = fpiac()
        .args(["run", "graphs/fig13_springs_affine.ron", "--out"])
        .arg(&engine)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let reference = std::fs::read_to_string(engine.join("signals.csv")).unwrap();
    for (sig, code, name) in [
        ("-INT", 130, "SIGINT"),
        ("-TERM", 143, "SIGTERM"),
        ("-HUP", 129, "SIGHUP"),
    ] {
        let dir = base.join(name);
        // 1e8 cycles: far longer than the test waits
        let child = Command::new(binary())
            .args(["fig13_springs_affine", "--duration", "100000", "--out"])
            .arg(&dir)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(800));
        let sent = Command::new("kill")
            .args([sig, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let o = child.wait_with_output().unwrap();
        let all = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{name}: {all}");
        // first the warning of `fpiac run` before a big log (58 GB here)
        let (warning, err) = all
            .split_once("with `--log none`\n")
            .unwrap_or_else(|| panic!("{name}: no big-log warning: {all}"));
        assert!(
            warning.starts_with(
                "warning: the log will be about 58.0 GB (100000000 rows of 29 columns, ~20 bytes a value)\n  help: keep one row in N with `--log-every 58` (or more)"
            ),
            "{name}: {all}"
        );
        assert!(err.starts_with("interrupted at cycle "), "{name}: {err}");
        assert!(err.contains(&format!(") by {name}\n")), "{name}: {err}");
        let last: usize = err
            .split("cycles 0..")
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("{name}: {err}"));
        let csv = std::fs::read_to_string(dir.join("signals.csv")).unwrap();
        assert!(csv.ends_with('\n'), "{name}: a torn last row");
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(rows.len(), last + 2, "{name}: header and cycles 0..{last}");
        // the rows are the engine's (its run is 10 s: compare what both have)
        for (k, (a, b)) in rows.iter().zip(reference.lines()).enumerate() {
            assert_eq!(*a, b, "{name}: line {k}");
        }
        let names = files::file_names(&dir);
        assert_eq!(
            names,
            ["signals.csv", "signals.manifest.ron"],
            "{name}: no partial file left"
        );
        let manifest = std::fs::read_to_string(dir.join("signals.manifest.ron")).unwrap();
        assert!(
            manifest.contains(&format!("status: \"interrupted by {name}\"")),
            "{manifest}"
        );
        assert!(
            manifest.contains(&format!("exit_code: Some({code})")),
            "{manifest}"
        );
    }
    std::fs::remove_dir_all(&base).unwrap();
}

/// A compiled run writes `fpiac run`'s manifest, with the same key for the
/// same settings (the rows are the same), so it replaces an output of the
/// same run and refuses one of other settings unless `--overwrite`.
#[test]
fn a_compiled_run_writes_the_manifest_and_guards_earlier_outputs() {
    let dir = std::env::temp_dir().join(format!("fpiac-compiled-manifest-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let short = ["--duration", "0.5"];
    let out = fpiac()
        .args(["run", "graphs/fig13_springs_affine.ron"])
        .args(short)
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let key = |text: &str| {
        text.lines()
            .find(|l| l.trim_start().starts_with("key:"))
            .unwrap_or_else(|| panic!("no key in {text}"))
            .to_string()
    };
    let manifest = dir.join("signals.manifest.ron");
    let engine = std::fs::read_to_string(&manifest).unwrap();
    // the same run, compiled: the same key, so it may replace the output
    let compiled = |extra: &[&str]| {
        Command::new(binary())
            .arg("fig13_springs_affine")
            .args(short)
            .args(extra)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap()
    };
    let out = compiled(&[]);
    assert!(out.status.success(), "{}", stderr(&out));
    let again = std::fs::read_to_string(&manifest).unwrap();
    assert_eq!(key(&again), key(&engine));
    assert!(again.contains("command: \"run (compiled)\""), "{again}");
    assert!(again.contains("status: \"ok\""), "{again}");
    assert!(again.contains("exit_code: Some(0)"), "{again}");
    assert!(again.contains("done: 500"), "{again}");
    // other settings: refused before running, the output left as it was
    let csv = std::fs::read(dir.join("signals.csv")).unwrap();
    let out = compiled(&["--set", "desired.a=5.0"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("holds an earlier run with other settings"),
        "{}",
        stderr(&out)
    );
    assert!(stderr(&out).contains("--overwrite"), "{}", stderr(&out));
    assert_eq!(std::fs::read(dir.join("signals.csv")).unwrap(), csv);
    assert_eq!(std::fs::read_to_string(&manifest).unwrap(), again);
    // unless --overwrite
    let out = compiled(&["--set", "desired.a=5.0", "--overwrite"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let replaced = std::fs::read_to_string(&manifest).unwrap();
    assert_ne!(key(&replaced), key(&engine));
    assert!(replaced.contains("--set desired.a=5.0"), "{replaced}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--plots` compiled draws the panels of `fpiac run --plots`, file for
/// file and byte for byte, beside the same CSV, and refuses what `run`
/// refuses with it.
#[test]
fn plots_compiled_are_the_engines() {
    let base = std::env::temp_dir().join(format!("fpiac-compiled-plots-{}", std::process::id()));
    let (e, c) = (base.join("engine"), base.join("compiled"));
    let short = ["--duration", "2", "--plots"];
    let out = fpiac()
        .args(["run", "graphs/fig13_springs_affine.ron"])
        .args(short)
        .arg("--out")
        .arg(&e)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let out = Command::new(binary())
        .arg("fig13_springs_affine")
        .args(short)
        .arg("--out")
        .arg(&c)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("plots: "),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    // the outputs but the manifest (whose wall time and command differ)
    let outputs = |d: &Path| {
        let mut v = files::file_names(d);
        v.retain(|f| f != "signals.manifest.ron");
        v
    };
    let names = outputs(&e);
    assert!(names.iter().any(|f| f.ends_with(".png")), "{names:?}");
    assert!(names.iter().any(|f| f.ends_with(".svg")), "{names:?}");
    assert_eq!(outputs(&c), names);
    for f in &names {
        assert!(
            std::fs::read(e.join(f)).unwrap() == std::fs::read(c.join(f)).unwrap(),
            "{f} differs"
        );
    }
    // what `run` refuses with --plots
    for (extra, message) in [
        (
            ["--log", "none"],
            "error: `--plots` needs recorded signals: drop `--log none`",
        ),
        (
            ["--log-every", "2"],
            "error: `--plots` draws every cycle: drop `--log-every`",
        ),
    ] {
        let out = Command::new(binary())
            .args(["fig13_springs_affine", "--plots"])
            .args(extra)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        assert_eq!(stderr(&out).trim_end(), message);
    }
    std::fs::remove_dir_all(&base).unwrap();
}

/// The `build.rs` route: `examples/build_rs/` (a crate with fpiac as a
/// build dependency) builds and runs, and its compiled Fig. 13 ends where
/// the engine's does. Ignored by default: the build dependency compiles
/// fpiac and its dependencies once more for the build script (about 3.5
/// minutes on 2 cores). `cargo test --test compiled -- --ignored build_rs`.
#[test]
#[ignore]
fn build_rs_example_builds_and_runs() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let manifest = "examples/build_rs/Cargo.toml";
    let lock = "examples/build_rs/Cargo.lock";
    if !Path::new(lock).exists() {
        // fpiac's versions, so that the dependencies are shared
        std::fs::copy("Cargo.lock", lock).unwrap();
    }
    let out = Command::new(cargo)
        .args([
            "run",
            "--quiet",
            "--manifest-path",
            manifest,
            "--",
            "desired.a=5.0",
        ])
        .env("CARGO_TARGET_DIR", target_dir())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let mut g = fpiac::engine::Graph::load("graphs/fig13_springs_affine.ron").unwrap();
    g.set("desired.a", "5.0").unwrap();
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    let expected = format!(
        "10000 cycles compiled, plant.q = {:?}\n",
        sim.output("plant", "q").unwrap()
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout), expected);
}
