//! The `subsystems` entry (`fuzz/entries/subsystems.rs`), whose documentation says what
//! the input is; `tests/fuzz_corpora.rs` replays its corpus.
#![no_main]

#[path = "../entries/mod.rs"]
mod entries;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    entries::subsystems::run(data);
});
