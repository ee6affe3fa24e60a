//! Every output but the streamed `signals.csv` (tests/durable_run.rs) and
//! the sweep's journal rows (tests/sweep_resume.rs), killed with SIGKILL at
//! pseudo-random moments: a run's panels and its in-memory `signals.csv`
//! (`--plots`), a sweep's `sweep.csv` and map, `fpiac sweep merge`'s table
//! and map, and `fpiac figures`. After each kill every file under its final
//! name is whole (a PNG decodes, an SVG is closed, a CSV has every row, a
//! manifest is closed, a journal has its key and header); after the last
//! one a rerun (`--resume` for a sweep that left a journal) writes the
//! same bytes as an uninterrupted run. Manifests are compared without
//! their start time, wall time and command line. A last test checks for
//! certain what a kill catches only by chance: that no output is rewritten
//! under its final name (each is replaced by a rename).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fpiac-durable-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[path = "common/moments.rs"]
mod moments;
use moments::Moments;

/// The files under `dir` by their final names (relative, sorted): not the
/// temporaries that an atomic write renames (`.name.tmp-PID`).
fn final_files(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else if !p.file_name().unwrap().to_string_lossy().starts_with('.') {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

fn decodes_as_png(bytes: &[u8]) -> Result<(), String> {
    let decoder = png::Decoder::new(bytes);
    let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
    let mut buf = vec![0; reader.output_buffer_size()];
    reader.next_frame(&mut buf).map_err(|e| e.to_string())?;
    if !bytes.ends_with(&[0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xAE, 0x42, 0x60, 0x82]) {
        return Err("does not end with IEND".into());
    }
    Ok(())
}

/// The number of records of a CSV, each with the header's number of
/// fields: a sweep table read as `fpiac sweep merge` reads it (a `reason`
/// may be quoted), a signal log by its commas.
fn csv_rows(text: &str) -> Result<usize, String> {
    if !text.ends_with('\n') {
        return Err("does not end with a newline".into());
    }
    if text.starts_with("index,") {
        let t = fpiac::sweep::SweepTable::from_csv(text, "csv").map_err(|e| e.to_string())?;
        return Ok(t.rows.len());
    }
    let mut lines = text.lines();
    let width = lines.next().map_or(0, |h| h.split(',').count());
    let mut n = 0;
    for l in lines {
        if l.split(',').count() != width {
            return Err(format!("row {n} has another number of fields: {l}"));
        }
        n += 1;
    }
    Ok(n)
}

/// Checks that the file `rel` under `dir` is whole; `reference` is the
/// uninterrupted run's folder (a CSV has as many rows as its file there).
fn assert_whole(dir: &Path, rel: &Path, reference: &Path, what: &str) {
    let path = dir.join(rel);
    let bytes = std::fs::read(&path).unwrap();
    let name = rel.to_string_lossy();
    let text = || String::from_utf8(bytes.clone()).unwrap();
    let verdict = match rel.extension().and_then(|e| e.to_str()) {
        Some("png") => decodes_as_png(&bytes),
        Some("svg") => {
            let t = text();
            (t.starts_with("<svg") && t.trim_end().ends_with("</svg>"))
                .then_some(())
                .ok_or_else(|| "not a closed SVG document".to_string())
        }
        Some("csv") => {
            let rows = csv_rows(&text());
            let expected = csv_rows(&std::fs::read_to_string(reference.join(rel)).unwrap());
            if rows == expected {
                Ok(())
            } else {
                Err(format!("{rows:?} rows, the reference has {expected:?}"))
            }
        }
        Some("ron") => {
            let t = text();
            (t.starts_with('(') && t.ends_with(")\n") && t.contains("exit_code:"))
                .then_some(())
                .ok_or_else(|| "not a closed manifest".to_string())
        }
        Some("journal") => {
            let t = text();
            let mut lines = t.split_inclusive('\n');
            let key = lines.next().unwrap_or("");
            let header = lines.next().unwrap_or("");
            (key.starts_with("# fpiac sweep journal ")
                && key.ends_with('\n')
                && header.starts_with("index,")
                && header.ends_with('\n'))
            .then_some(())
            .ok_or_else(|| format!("no whole key and header: {key:?} {header:?}"))
        }
        _ => Err("an unexpected file".to_string()),
    };
    if let Err(e) = verdict {
        panic!("{what}: `{name}` is torn: {e}");
    }
}

/// A manifest without what differs between two runs of the same settings.
fn comparable(rel: &Path, bytes: Vec<u8>) -> Vec<u8> {
    if rel.extension().and_then(|e| e.to_str()) != Some("ron") {
        return bytes;
    }
    let text = String::from_utf8(bytes).unwrap();
    let mut out = String::new();
    let mut in_command_line = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("command_line: [") {
            in_command_line = true;
        }
        let skip = in_command_line || t.starts_with("started_unix_s:") || t.starts_with("wall_s:");
        if in_command_line && t.starts_with(']') {
            in_command_line = false;
        }
        if !skip {
            out.push_str(line);
            out.push('\n');
        }
    }
    out.into_bytes()
}

fn assert_same_outputs(reference: &Path, dir: &Path, what: &str) {
    let (a, b) = (final_files(reference), final_files(dir));
    assert_eq!(a, b, "{what}: other files than the uninterrupted run's");
    for rel in &a {
        let x = comparable(rel, std::fs::read(reference.join(rel)).unwrap());
        let y = comparable(rel, std::fs::read(dir.join(rel)).unwrap());
        assert!(
            x == y,
            "{what}: `{}` differs from the uninterrupted run's",
            rel.display()
        );
    }
}

/// Runs `command(dir, resume)` to the end, checks it succeeds and returns
/// its wall time in ms.
fn run_to_end(command: &dyn Fn(&Path, bool) -> Command, dir: &Path, resume: bool) -> u64 {
    let start = std::time::Instant::now();
    let o = command(dir, resume)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    start.elapsed().as_millis() as u64
}

/// The kill moments: from `lo` ms to the uninterrupted run's wall time
/// (`wall` ms; so they fall within a run on a loaded machine as on an idle
/// one).
fn window(lo: u64, wall: u64) -> (u64, u64) {
    (lo, wall.max(lo + 10))
}

/// Whether `dir` holds a sweep's journal (the next run must `--resume`).
fn has_journal(dir: &Path) -> bool {
    final_files(dir)
        .iter()
        .any(|f| f.extension().is_some_and(|e| e == "journal"))
}

/// Kills `command` `kills` times at moments in `window` (ms), each time in
/// the folder the previous one left, checks that every file is whole after
/// each, then runs it to the end and compares with `reference`. Returns how
/// many runs finished before their kill and how many files each kill left.
fn kill_and_rerun(
    what: &str,
    command: &dyn Fn(&Path, bool) -> Command,
    reference: &Path,
    dir: &Path,
    kills: usize,
    window: (u64, u64),
    seed: u64,
) -> (usize, Vec<usize>) {
    let mut moments = Moments(seed);
    let (mut killed, mut finished) = (0, 0);
    let mut left = Vec::new();
    while killed < kills {
        let mut child = command(dir, has_journal(dir))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let ms = moments.next_ms(window.0, window.1);
        std::thread::sleep(Duration::from_millis(ms));
        if let Some(status) = child.try_wait().unwrap() {
            assert_eq!(status.code(), Some(0), "{what}: a run before its kill");
            assert_same_outputs(reference, dir, what);
            finished += 1;
            killed += 1; // a moment past the end counts: it is one of the moments
            continue;
        }
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        killed += 1;
        let files = final_files(dir);
        for rel in &files {
            assert_whole(dir, rel, reference, &format!("{what}, kill at {ms} ms"));
        }
        left.push(files.len());
    }
    run_to_end(command, dir, has_journal(dir));
    assert_same_outputs(reference, dir, what);
    assert!(
        !has_journal(dir),
        "{what}: the journal is removed at the end"
    );
    (finished, left)
}

fn fpiac() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fpiac"))
}

#[test]
fn a_run_with_plots_killed_at_any_moment_leaves_whole_files() {
    let command = |dir: &Path, _: bool| {
        let mut c = fpiac();
        c.args([
            "run",
            "graphs/fig13_springs_affine.ron",
            "--plots",
            "--duration",
            "4",
        ])
        .arg("--out")
        .arg(dir);
        c
    };
    let reference = temp_dir("plots-ref");
    let wall = run_to_end(&command, &reference, false);
    assert!(final_files(&reference).len() > 20);
    let dir = temp_dir("plots");
    let (finished, left) = kill_and_rerun(
        "run --plots",
        &command,
        &reference,
        &dir,
        8,
        window(20, wall),
        0x2545_f491_4f6c_dd1d,
    );
    eprintln!(
        "run --plots: 8 moments up to {wall} ms, {finished} after the run had finished; files left: {left:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&reference).unwrap();
}

fn sweep_command(dir: &Path, resume: bool) -> Command {
    let mut c = fpiac();
    c.args(["sweep", "graphs/fig13_springs_affine.ron"])
        .args([
            "--grid",
            "desired.a=1:7:20",
            "--grid",
            "deformation.lambda_a=0.1:1:10",
        ])
        .args(["--duration", "3", "--threads", "2"])
        .args(["--map", "desired.a,deformation.lambda_a", "--out"])
        .arg(dir);
    if resume {
        c.arg("--resume");
    }
    c
}

#[test]
fn a_sweep_and_its_map_killed_at_any_moment_leave_whole_files() {
    let reference = temp_dir("sweep-ref");
    let wall = run_to_end(&sweep_command, &reference, false);
    let names: Vec<String> = final_files(&reference)
        .iter()
        .map(|f| f.display().to_string())
        .collect();
    assert_eq!(
        names,
        [
            "map_rms_error.png",
            "map_rms_error.svg",
            "sweep.csv",
            "sweep.manifest.ron"
        ]
    );
    let dir = temp_dir("sweep");
    let (finished, left) = kill_and_rerun(
        "sweep --map",
        &sweep_command,
        &reference,
        &dir,
        8,
        window(20, wall),
        0x9e37_79b9_7f4a_7c15,
    );
    eprintln!(
        "sweep --map: 8 moments up to {wall} ms, {finished} after the sweep had finished; files left: {left:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&reference).unwrap();
}

#[test]
fn a_merge_killed_at_any_moment_leaves_whole_files() {
    let shards = temp_dir("merge-shards");
    for i in 0..2 {
        let shard = format!("{i}/2");
        let o = fpiac()
            .args(["sweep", "graphs/fig13_springs_affine.ron"])
            .args([
                "--grid",
                "desired.a=1:7:20",
                "--grid",
                "deformation.lambda_a=0.1:1:10",
            ])
            .args([
                "--duration",
                "1",
                "--threads",
                "2",
                "--shard",
                &shard,
                "--out",
            ])
            .arg(&shards)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let command = |dir: &Path, _: bool| {
        let mut c = fpiac();
        c.args(["sweep", "merge"])
            .arg(shards.join("sweep-shard-0-of-2.csv"))
            .arg(shards.join("sweep-shard-1-of-2.csv"))
            .arg("--out")
            .arg(dir.join("sweep.csv"))
            .args(["--map", "desired.a,deformation.lambda_a"]);
        c
    };
    let reference = temp_dir("merge-ref");
    std::fs::create_dir_all(&reference).unwrap();
    let wall = run_to_end(&command, &reference, false);
    assert_eq!(
        final_files(&reference).len(),
        3,
        "the table and the map's PNG and SVG"
    );
    let dir = temp_dir("merge");
    std::fs::create_dir_all(&dir).unwrap();
    let (finished, left) = kill_and_rerun(
        "sweep merge",
        &command,
        &reference,
        &dir,
        12,
        window(5, wall),
        0xd1b5_4a32_d192_ed03,
    );
    eprintln!(
        "sweep merge: 12 moments up to {wall} ms, {finished} after the merge had finished; files left: {left:?}"
    );
    for d in [&dir, &reference, &shards] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn figures_killed_at_any_moment_leave_whole_files() {
    // two configurations' panels and a stability map (its sweep, journal,
    // table and PNG): the writers of every folder of `fpiac figures`
    let command = |dir: &Path, _: bool| {
        let mut c = fpiac();
        c.args([
            "figures",
            "--only",
            "fig13_a7,control/pid_dc_motor,map_fig13_a_lambda_a",
        ])
        .arg("--out")
        .arg(dir);
        c
    };
    let reference = temp_dir("figures-ref");
    let wall = run_to_end(&command, &reference, false);
    let names: Vec<String> = final_files(&reference)
        .iter()
        .map(|f| f.display().to_string())
        .collect();
    assert!(
        names.contains(&"map_fig13_a_lambda_a/map_rms_error.png".to_string()),
        "{names:?}"
    );
    assert!(
        names.contains(&"map_fig13_a_lambda_a/sweep.csv".to_string()),
        "{names:?}"
    );
    assert!(
        names.iter().any(|n| n.starts_with("fig13_a7/")),
        "{names:?}"
    );
    assert!(
        names.iter().any(|n| n.starts_with("control/pid_dc_motor/")),
        "{names:?}"
    );
    let dir = temp_dir("figures");
    let (finished, left) = kill_and_rerun(
        "figures",
        &command,
        &reference,
        &dir,
        8,
        window(20, wall),
        0x6a09_e667_f3bc_c909,
    );
    eprintln!(
        "figures: 8 moments up to {wall} ms, {finished} after the run had finished; files left: {left:?} of {}",
        names.len()
    );
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&reference).unwrap();
}

/// Replaces the contents of every file under `dir` by a sentinel, in place
/// (the same inode), and keeps a second name for each in `keep`: a writer
/// that writes under the final name truncates that inode, and the second
/// name then shows it; one that writes a temporary file and renames it
/// leaves the sentinel intact.
fn plant_sentinels(dir: &Path, keep: &Path) -> Vec<(PathBuf, PathBuf)> {
    std::fs::create_dir_all(keep).unwrap();
    final_files(dir)
        .into_iter()
        .enumerate()
        .map(|(i, rel)| {
            std::fs::write(dir.join(&rel), b"sentinel").unwrap();
            let k = keep.join(i.to_string());
            std::fs::hard_link(dir.join(&rel), &k).unwrap();
            (rel, k)
        })
        .collect()
}

fn assert_replaced_not_rewritten(what: &str, mut command: Command, dir: &Path) {
    let keep = dir.with_extension("keep");
    let planted = plant_sentinels(dir, &keep);
    assert!(!planted.is_empty(), "{what}: nothing written");
    let o = command.output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{what}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    for (rel, k) in &planted {
        let kept = std::fs::read(k).unwrap();
        assert!(
            kept == b"sentinel",
            "{what}: `{}` was written in place",
            rel.display()
        );
        let now = std::fs::read(dir.join(rel)).unwrap();
        assert!(
            now != b"sentinel",
            "{what}: `{}` was not written again",
            rel.display()
        );
    }
    std::fs::remove_dir_all(&keep).unwrap();
}

/// Every output is replaced by a rename, never rewritten under its name:
/// what each kill above could only catch by chance, checked for certain.
#[test]
fn no_output_is_rewritten_in_place() {
    let root = temp_dir("in-place");
    let graph = "graphs/fig13_springs_affine.ron";
    let cases: Vec<(&str, Vec<String>, PathBuf)> = vec![
        (
            "run (streamed)",
            vec!["run", graph, "--duration", "1", "--overwrite"],
            root.join("run"),
        ),
        (
            "run --plots",
            vec!["run", graph, "--duration", "1", "--plots", "--overwrite"],
            root.join("plots"),
        ),
        (
            "sweep --map",
            vec![
                "sweep",
                graph,
                "--grid",
                "desired.a=1:7:4",
                "--grid",
                "deformation.lambda_a=0.1:1:3",
                "--duration",
                "1",
                "--map",
                "desired.a,deformation.lambda_a",
                "--overwrite",
            ],
            root.join("sweep"),
        ),
        (
            "figures",
            vec![
                "figures",
                "--only",
                "control/pid_dc_motor,map_fig13_a_lambda_a",
            ],
            root.join("figures"),
        ),
        ("compile", vec!["compile", graph], root.join("compiled")),
    ]
    .into_iter()
    .map(|(w, a, d)| (w, a.into_iter().map(String::from).collect(), d))
    .collect();
    for (what, args, dir) in &cases {
        let command = || {
            let mut c = fpiac();
            c.args(args).arg("--out").arg(dir);
            c
        };
        let o = command().output().unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{what}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_replaced_not_rewritten(what, command(), dir);
    }
    // the merge of the sweep's table into another folder, with its map
    let merged = root.join("merged");
    std::fs::create_dir_all(&merged).unwrap();
    let merge = || {
        let mut c = fpiac();
        c.args(["sweep", "merge"])
            .arg(root.join("sweep/sweep.csv"))
            .arg("--out")
            .arg(merged.join("sweep.csv"))
            .args(["--map", "desired.a,deformation.lambda_a"]);
        c
    };
    assert_eq!(merge().output().unwrap().status.code(), Some(0));
    assert_replaced_not_rewritten("sweep merge", merge(), &merged);
    // `fpiac new --force` over its earlier graph
    let new = root.join("new");
    std::fs::create_dir_all(&new).unwrap();
    let template = || {
        let mut c = fpiac();
        c.args(["new", "pid", "--force", "--out"])
            .arg(new.join("pid.ron"));
        c
    };
    assert_eq!(template().output().unwrap().status.code(), Some(0));
    assert_replaced_not_rewritten("new --force", template(), &new);
    std::fs::remove_dir_all(&root).unwrap();
}
