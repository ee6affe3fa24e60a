//! The `load_run` entry (`fuzz/entries/load_run.rs`): any byte string as a
//! graph file, parsed, checked, run for 100 cycles; `tests/fuzz_corpora.rs`
//! replays its corpus.
#![no_main]

#[path = "../entries/mod.rs"]
mod entries;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    entries::load_run::run(data);
});
