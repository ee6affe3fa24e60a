//! `fpiac run`: the library's one run ([`fpiac::run::run`]) on the
//! engine's schedule, with the terminal's hooks and the signal handlers'
//! stop flag.
//!
//! The rows go to `<out>/signals.csv.partial` as the run goes (a
//! [`fpiac::engine::StreamLog`]: memory does not grow with the duration),
//! and the file is renamed to `signals.csv` at the end, after a fault, or
//! after SIGINT / SIGTERM / SIGHUP (exit 130 / 143 / 129). Killed outright,
//! the `.partial` file holds every complete row up to the last flush (at
//! most about a second old). With `--plots` the signals are kept in memory
//! instead (the panels need them), and written at the end.

use super::error::{CliError, finish};
use fpiac::run::{EngineStep, Front, RunOptions, Terminal, signals};
use std::path::PathBuf;

/// `fpiac run` arguments.
#[derive(clap::Args)]
pub struct RunArgs {
    /// The RON graph file.
    graph: PathBuf,
    #[command(flatten)]
    options: RunOptions,
}

/// Runs the graph; returns the exit code.
pub fn run(args: &RunArgs) -> i32 {
    signals::install();
    finish(
        fpiac::run::run(
            &args.graph,
            &args.options,
            Front::Engine,
            |_| Ok(EngineStep),
            &signals::FLAG,
            &mut Terminal::default(),
        )
        .map(drop)
        .map_err(CliError::Run),
    )
}
