//! The entry points of the fuzz targets, one file each, shared by the
//! targets (`fuzz/fuzz_targets/*.rs`, on the nightly features of
//! cargo-fuzz) and by `tests/fuzz_corpora.rs`, which replays every corpus
//! file through them on the stable toolchain. Each takes any byte string
//! and may return early on input it does not use; nothing may panic, hang
//! or exhaust memory.

// each user includes the entries it needs
#![allow(dead_code)]

pub mod expression;
pub mod load_run;
pub mod overrides;
pub mod scratch;
pub mod subsystems;
pub mod urdf;
