//! Compiled graphs: a graph's structure as straight Rust (issue 16).
//!
//! [`module_source`] turns a graph file into a Rust module: one struct
//! `Compiled` with a field per block, of the block's concrete type, and an
//! implementation of [`Kernel`](crate::engine::Kernel) that calls each
//! block's own `output` in schedule order and `update` after it, over
//! constant port ranges of the signal buffer, with no dynamic dispatch in
//! the schedule. The blocks are the engine's: the module only instantiates
//! them and calls their methods, so no block's equations exist twice.
//! Parameters stay run-time values: a compiled binary loads the graph file
//! when it starts (with `--set`, `--duration`, `--dt` applied), builds it
//! with the engine (every check, every block prepared), checks that its
//! structure is the one compiled ([`check_layout`]) and takes the prepared
//! blocks over by type ([`take`]). The cycle, the check of the outputs,
//! the record and the faults are the engine's
//! ([`Simulation::step_kernel`](crate::engine::Simulation::step_kernel)),
//! so the compiled binary writes the engine's CSV byte for byte.
//!
//! A block says how a compiled graph holds it through
//! [`Block::compiled_form`](crate::engine::Block::compiled_form): the generic
//! arguments of its type as data ([`RustType`](crate::engine::RustType)),
//! to which the generator adds the module's structure type before it
//! prints the type. Every error of the generator and of a module when it
//! starts is a [`CompileError`].
//!
//! Two routes use it:
//!
//! - `fpiac compile GRAPH... --out DIR` writes a Cargo project
//!   ([`write_project`]) whose binary takes `run`'s options ([`main`]);
//! - a crate of one's own embeds a controller from its `build.rs`:
//!
//! ```
//! # fn build_rs() -> Result<(), Box<dyn std::error::Error>> {
//! // the body of `fn main` in build.rs, in a crate with `fpiac` in both
//! // [dependencies] and [build-dependencies]
//! # let _ = std::env::var("OUT_DIR");
//! # let out_dir = std::env::temp_dir().join(format!("fpiac-doc-{}", std::process::id()));
//! # std::fs::create_dir_all(&out_dir)?;
//! # /*
//! let out_dir = std::path::PathBuf::from(std::env::var("OUT_DIR")?);
//! # */
//! let graph = "graphs/fig13_springs_affine.ron";
//! println!("cargo::rerun-if-changed={graph}");
//! let code = fpiac::codegen::module_source(graph.as_ref())?;
//! std::fs::write(out_dir.join("fig13.rs"), code)?;
//! # assert!(std::fs::read_to_string(out_dir.join("fig13.rs"))?.contains("pub struct Compiled"));
//! # std::fs::remove_dir_all(&out_dir)?;
//! # Ok(())
//! # }
//! # build_rs().unwrap();
//! ```
//!
//! and in the crate, `mod fig13 { include!(concat!(env!("OUT_DIR"), "/fig13.rs")); }`,
//! then `fig13::Compiled::new(&sim)` on the simulation built from the
//! graph, and `sim.run_kernel(&mut kernel)` (or `step_kernel` once per
//! control cycle). `examples/build_rs/` is such a crate (built and run by
//! `cargo test --test compiled -- --ignored build_rs`); `examples/compiled.rs`
//! does the same on a module generated the same way and checked in
//! (`tests/compiled_modules.rs` checks it is up to date).

mod error;
mod generate;
mod layout;
mod project;
#[cfg(feature = "cli")]
mod run;
pub(crate) mod structure_text;

pub use error::CompileError;
pub use generate::{Codegen, module_source};
pub use layout::{check_layout, take, take_fixed, wrong_length};
pub use project::{ProjectError, ProjectOptions, write_project};
#[cfg(feature = "cli")]
pub use run::main;
