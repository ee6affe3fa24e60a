//! # fpiac: fixed-point-iteration adaptive control as typed block graphs
//!
//! Controllers are dataflow graphs of typed blocks (trajectory sources,
//! noise, filters, kinematic block, reference models, adaptive deformation,
//! delay, plant), evaluated once per digital control cycle, as in the block
//! diagrams of Atinga and Tar, *Tackling Modeling and Kinematic
//! Inconsistencies by Fixed Point Iteration-Based Adaptive Control*,
//! Machines 11(6), 585 (2023).
//!
//! - [`engine`]: loading, checking, ordering, running and logging graphs;
//!   it knows nothing about any particular block.
//! - [`blocks`]: the blocks, one file each, grouped by kind.
//! - [`models`]: mechanical models shared by plants and controller models.
//! - [`plot`]: figure panels (PNG, SVG) from recorded signals.
//! - [`sweep`]: parameter sweeps, their metrics, shards and stability maps.
//! - [`codegen`]: compiled graphs, the structure of a graph as Rust code.
#![deny(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod print;

pub mod blocks;
pub mod codegen;
pub mod dims;
pub mod engine;
pub mod linalg;
pub mod models;
pub mod plot;
pub mod progress;
pub mod rng;
pub mod sweep;

#[doc(hidden)]
pub use inventory;
