//! The command line's errors: one type per layer, one mapping to exit
//! codes ([`CliError::exit_code`]), and one place that prints them
//! ([`finish`]).
//!
//! | layer | variant | exit |
//! |---|---|---|
//! | loading a graph (file, syntax, parameters, wiring) | [`CliError::Load`] | 2 |
//! | checking the command line (flags, map, earlier output) | [`CliError::Input`] | 2 |
//! | reading `--grid` and `--shard` | [`CliError::Grid`] | 2 |
//! | continuing a sweep's journal, merging sweep tables | [`CliError::Journal`], [`CliError::Table`] | 2 |
//! | a run-time fault | [`RunError::Fault`] (in [`CliError::Run`]) | 3 |
//! | writing or reading the output (not the user's input) | [`CliError::Plot`], [`CliError::Map`], [`RunError::Io`], a journal that cannot be read or written | 4 |
//! | SIGINT / SIGTERM / SIGHUP | [`RunError::Interrupted`] (in [`CliError::Run`]) | 130 / 143 / 129 |
//! | a run | [`CliError::Run`] | [`fpiac::run::RunError::exit_code`] |
//!
//! The codes themselves are the library's one table ([`fpiac::run`]).

use fpiac::engine::LoadError;
use fpiac::run::RunError;
pub use fpiac::run::{EXIT_INPUT, EXIT_IO};
use std::path::Path;

/// An error of the command line.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The graph does not load or fails its checks (every problem listed).
    #[error("{0}")]
    Load(#[from] LoadError),
    /// A flag, grid or option that cannot work, found before any run.
    #[error("error: {0}")]
    Input(String),
    /// A `--grid` or `--shard` that cannot be read.
    #[error("error: {0}")]
    Grid(#[from] fpiac::sweep::GridError),
    /// A sweep journal that cannot be continued (`--resume`).
    #[error("error: {0}")]
    Journal(#[from] fpiac::sweep::JournalError),
    /// Sweep tables that cannot be read or merged (`fpiac sweep --merge`).
    #[error("error: {0}")]
    Table(#[from] fpiac::sweep::TableError),
    /// The panels could not be drawn or written (`fpiac figures`).
    #[error("error: {0}")]
    Plot(#[from] fpiac::plot::PlotError),
    /// A sweep's map could not be drawn or written.
    #[error("error: {0}")]
    Map(#[from] fpiac::sweep::MapError),
    /// `fpiac compile` failed: a graph that does not load (the problems,
    /// exit 2) or a project that cannot be written (exit 4).
    #[error("{0}")]
    Compile(fpiac::codegen::ProjectError),
    /// A run ([`fpiac::run::run`]) did not finish: its own exit code.
    #[error("{0}")]
    Run(RunError),
}

impl CliError {
    /// The exit code of the error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Journal(fpiac::sweep::JournalError::Io { .. }) => EXIT_IO,
            CliError::Load(_)
            | CliError::Input(_)
            | CliError::Grid(_)
            | CliError::Journal(_)
            | CliError::Table(_)
            | CliError::Map(fpiac::sweep::MapError::Scale(_)) => EXIT_INPUT,
            CliError::Plot(_) | CliError::Map(_) => EXIT_IO,
            CliError::Compile(fpiac::codegen::ProjectError::Graph(_)) => EXIT_INPUT,
            CliError::Compile(fpiac::codegen::ProjectError::Io(_)) => EXIT_IO,
            CliError::Run(e) => e.exit_code(),
        }
    }

    /// A failure to write `path`.
    pub fn write(path: &Path, source: std::io::Error) -> CliError {
        CliError::Run(RunError::write(path, source))
    }

    /// A failure to `action` (`read`, `create the output folder`) `path`:
    /// the run's [`RunError::Io`], exit 4.
    pub fn io(action: &'static str, path: &Path, source: std::io::Error) -> CliError {
        CliError::Run(RunError::Io {
            action,
            path: path.to_path_buf(),
            source,
            help: String::new(),
        })
    }
}

/// Prints the error (if any) on stderr; returns the exit code.
pub fn finish(result: Result<(), CliError>) -> i32 {
    match result {
        Ok(()) => 0,
        Err(e) => {
            errln!("{e}");
            e.exit_code()
        }
    }
}
