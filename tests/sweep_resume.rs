//! Sweeps that survive: killed with SIGKILL at random moments and resumed
//! from their journal, a sweep ends with the same `sweep.csv`, byte for
//! byte, as an uninterrupted one; SIGTERM stops it within a second and
//! says how to resume; a journal of another sweep is refused.

use fpiac::sweep::{SweepTable, complete_prefix, journal_path};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const GRAPH: &str = "graphs/fig13_springs_affine.ron";
const GRID: [&str; 4] = [
    "--grid",
    "desired.a=1:7:30",
    "--grid",
    "deformation.lambda_a=0.1:1:30",
];

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fpiac-resume-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn sweep_command(out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_fpiac"));
    c.args(["sweep", GRAPH])
        .args(GRID)
        .args(["--duration", "10", "--threads", "2", "--out"])
        .arg(out)
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

fn run(out: &Path, extra: &[&str]) -> Output {
    sweep_command(out, extra).output().unwrap()
}

#[path = "common/moments.rs"]
mod moments;
use moments::Moments;

/// The rows of a journal (complete records only) are rows of `reference`.
fn assert_journal_is_a_subset(journal: &Path, reference: &SweepTable) -> usize {
    let text = std::fs::read_to_string(journal).unwrap();
    let (first, body) = text.split_once('\n').unwrap();
    assert!(first.starts_with("# fpiac sweep journal "), "{first}");
    let t = SweepTable::from_csv(&body[..complete_prefix(body)], "journal").unwrap();
    assert_eq!(t.header, reference.header);
    for r in &t.rows {
        let i: usize = r[0].parse().unwrap();
        assert_eq!(r, &reference.rows[i], "row {i} of the journal");
    }
    t.rows.len()
}

#[test]
fn sigkill_at_random_moments_then_resume_gives_the_same_file() {
    let reference_dir = temp_dir("ref");
    let o = run(&reference_dir, &[]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let reference = std::fs::read_to_string(reference_dir.join("sweep.csv")).unwrap();
    let table = SweepTable::from_csv(&reference, "reference").unwrap();
    assert_eq!(table.rows.len(), 900);
    assert!(!journal_path(&reference_dir.join("sweep.csv")).exists());

    let out = temp_dir("killed");
    let journal = journal_path(&out.join("sweep.csv"));
    let mut moments = Moments(0x9e37_79b9_7f4a_7c15);
    let (mut kills, mut completed) = (0, 0);
    let mut done_before = 0;
    while kills < 10 {
        let resume = journal.exists();
        let mut child = sweep_command(&out, if resume { &["--resume"] } else { &[] })
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(moments.next_ms(100, 700)));
        if child.try_wait().unwrap().is_some() {
            // it finished before the kill: the file must be the reference;
            // start over to get more kills
            let o = child.wait_with_output().unwrap();
            assert_eq!(o.status.code(), Some(0));
            let got = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
            assert!(got == reference, "completed run {completed} differs");
            completed += 1;
            std::fs::remove_dir_all(&out).unwrap();
            done_before = 0;
            continue;
        }
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        kills += 1;
        assert!(!out.join("sweep.csv").exists());
        let done = assert_journal_is_a_subset(&journal, &table);
        assert!(done >= done_before, "a resume lost rows");
        eprintln!("kill {kills}: {done} of 900 rows journaled");
        done_before = done;
    }
    let o = run(&out, &["--resume"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(stderr.starts_with("resuming: "), "{stderr}");
    let got = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert!(
        got == reference,
        "the resumed sweep differs from the reference"
    );
    assert!(!journal.exists(), "the journal is removed at the end");
    eprintln!("{kills} kills, {completed} runs completed before their kill");
    std::fs::remove_dir_all(&out).unwrap();
    std::fs::remove_dir_all(&reference_dir).unwrap();
}

#[test]
fn sigterm_stops_within_a_second_and_says_how_to_resume() {
    let out = temp_dir("term");
    let child = sweep_command(&out, &[]).spawn().unwrap();
    std::thread::sleep(Duration::from_millis(800));
    let sent = Instant::now();
    let ok = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let o = child.wait_with_output().unwrap();
    let elapsed = sent.elapsed();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(143), "{stderr}");
    assert!(elapsed < Duration::from_secs(1), "{elapsed:?}");
    assert!(
        stderr.starts_with("interrupted by SIGTERM after "),
        "{stderr}"
    );
    assert!(stderr.contains("  resume with: "), "{stderr}");
    assert!(stderr.trim_end().ends_with(" --resume"), "{stderr}");
    let journal = journal_path(&out.join("sweep.csv"));
    assert!(journal.exists());
    // the manifest says what happened, and the refusals below leave it so
    let manifest = out.join("sweep.manifest.ron");
    let interrupted = std::fs::read_to_string(&manifest).unwrap();
    assert!(
        interrupted.contains("status: \"interrupted by SIGTERM\"")
            && interrupted.contains("exit_code: Some(143)"),
        "{interrupted}"
    );
    // without --resume: refused, the journal kept
    let o = run(&out, &[]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr.contains("holds the finished runs of an interrupted sweep")
            && stderr.contains("add `--resume`"),
        "{stderr}"
    );
    // another grid: refused
    let o = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args([
            "sweep",
            GRAPH,
            "--grid",
            "desired.a=1:7:31",
            "--duration",
            "10",
        ])
        .args(["--grid", "deformation.lambda_a=0.1:1:30", "--threads", "2"])
        .arg("--out")
        .arg(&out)
        .arg("--resume")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr.contains("this journal belongs to another sweep"),
        "{stderr}"
    );
    assert!(journal.exists());
    assert_eq!(std::fs::read_to_string(&manifest).unwrap(), interrupted);
    std::fs::remove_dir_all(&out).unwrap();
}

/// The defect of issue 13: Ctrl-C on `--grid desired.a=1:7:2000` was ignored.
#[test]
fn ctrl_c_stops_a_sweep_within_a_second() {
    let out = temp_dir("int");
    let child = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(["sweep", GRAPH, "--grid", "desired.a=1:7:2000", "--out"])
        .arg(&out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1000));
    let sent = Instant::now();
    let ok = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let o = child.wait_with_output().unwrap();
    let elapsed = sent.elapsed();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(elapsed < Duration::from_secs(1), "{elapsed:?}");
    assert!(
        stderr.starts_with("interrupted by SIGINT after "),
        "{stderr}"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

proptest::proptest! {
    /// A journal cut at any byte (a kill in the middle of a write) reads
    /// back as exactly the rows written whole before the cut, whatever the
    /// fields hold (commas, quotes, newlines).
    #[test]
    fn a_cut_journal_reads_back_as_its_complete_rows(
        rows in proptest::collection::vec(
            proptest::collection::vec("[a-z0-9,\"\n ]{0,6}", 3),
            0..6,
        ),
        cut in 0.0f64..1.0,
    ) {
        let header: Vec<String> = ["index", "x", "status"].map(String::from).to_vec();
        let rows: Vec<Vec<String>> = rows
            .into_iter()
            .enumerate()
            .map(|(i, mut r)| {
                r[0] = i.to_string();
                r
            })
            .collect();
        let mut text = String::new();
        fpiac::sweep::push_record(&header, &mut text);
        let mut ends = vec![text.len()];
        for r in &rows {
            fpiac::sweep::push_record(r, &mut text);
            ends.push(text.len());
        }
        let n = ((text.len() as f64) * cut) as usize;
        let n = n.max(ends[0]);
        let cut_text = &text[..n];
        let t = SweepTable::from_csv(&cut_text[..complete_prefix(cut_text)], "j").unwrap();
        let whole = ends.iter().skip(1).filter(|&&e| e <= n).count();
        proptest::prop_assert_eq!(&t.rows[..], &rows[..whole]);
    }
}
