//! Every file of the fuzzers' corpora (`fuzz/corpus/TARGET/`), replayed
//! through the same entry points as the fuzz targets (`fuzz/entries/`) on
//! the stable toolchain, so that what the fuzzers found and kept stays
//! checked without nightly features: no input may panic. Hangs and
//! exhausted memory would show as a test that does not finish. Each
//! corpus must also reach the end of its entry (a graph run, a model
//! evaluated) for some of its files, or the replay would check nothing but
//! the first refusal. See docs/FUZZING.md.

#[path = "../fuzz/entries/mod.rs"]
mod entries;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

/// Runs `entry` on every file of `fuzz/corpus/{target}`, naming the files
/// that panicked; returns how many were replayed and how many reached the
/// end of the entry.
fn replay(target: &str, entry: fn(&[u8]) -> bool) -> (usize, usize) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    let (mut panicked, mut ran) = (Vec::new(), 0);
    for f in &files {
        let data = std::fs::read(f).unwrap();
        match catch_unwind(AssertUnwindSafe(|| entry(&data))) {
            Ok(reached) => ran += usize::from(reached),
            Err(_) => panicked.push(f.display().to_string()),
        }
    }
    assert!(panicked.is_empty(), "{target}: panicked on {panicked:?}");
    assert!(
        files.len() >= 10,
        "{target}: only {} corpus files",
        files.len()
    );
    eprintln!("{target}: {} files, {ran} ran to the end", files.len());
    (files.len(), ran)
}

/// At least ten files of the corpus of `target` reached the end of its
/// entry (on 2026-12-18: 17 of 151 for `load_run`, 66 of 741 for `urdf`,
/// 28 of 2,083 for `subsystems`, 99 of 677 for `overrides`, 165 of 1,031
/// for `expression`; most corpus files are refusals, as they should be).
fn assert_reached(target: &str, (files, ran): (usize, usize)) {
    assert!(
        ran >= 10,
        "{target}: only {ran} of {files} files ran to the end"
    );
}

#[test]
fn load_run_corpus_replays() {
    assert_reached("load_run", replay("load_run", entries::load_run::run));
}

#[test]
fn urdf_corpus_replays() {
    assert_reached("urdf", replay("urdf", entries::urdf::run));
}

#[test]
fn subsystems_corpus_replays() {
    assert_reached("subsystems", replay("subsystems", entries::subsystems::run));
}

#[test]
fn overrides_corpus_replays() {
    assert_reached("overrides", replay("overrides", entries::overrides::run));
}

#[test]
fn expression_corpus_replays() {
    assert_reached("expression", replay("expression", entries::expression::run));
}
