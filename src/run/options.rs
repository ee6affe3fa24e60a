//! [`RunOptions`]: what a run is asked to do besides its graph file. The
//! command lines derive their arguments from it (feature `cli`), so
//! `fpiac run` and a compiled binary take the same options with the same
//! help.

use crate::engine::Simulation;
use std::path::PathBuf;

/// Which signals a run records.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum LogChoice {
    /// Record nothing (fastest).
    None,
    /// Record every output of every block.
    All,
}

impl LogChoice {
    /// The choice as the run's key hashes it (`None` 0, `All` 1; see
    /// [`super::manifest::run_key`]).
    pub fn key_code(self) -> u8 {
        match self {
            LogChoice::None => 0,
            LogChoice::All => 1,
        }
    }
}

/// The options of a run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "cli", derive(clap::Args))]
pub struct RunOptions {
    /// Set a parameter: BLOCK.PARAM=RON_VALUE (repeatable), e.g.
    /// `--set deformation.adaptive=false` or `--set desired.a=5.0`.
    #[cfg_attr(feature = "cli", arg(long = "set", value_name = "BLOCK.PARAM=VALUE"))]
    pub set: Vec<String>,
    /// Override the simulated duration (s).
    #[cfg_attr(feature = "cli", arg(long, allow_negative_numbers = true))]
    pub duration: Option<f64>,
    /// Override the cycle time (s).
    #[cfg_attr(feature = "cli", arg(long, allow_negative_numbers = true))]
    pub dt: Option<f64>,
    /// Output folder (default `out/<graph name>`).
    #[cfg_attr(feature = "cli", arg(long))]
    pub out: Option<PathBuf>,
    /// Which signals to record (default: the graph's `log`, or all).
    #[cfg_attr(feature = "cli", arg(long, value_enum))]
    pub log: Option<LogChoice>,
    /// Keep one row in N of the log (cycles 0, N, 2N, ...).
    #[cfg_attr(
        feature = "cli",
        arg(
            long,
            value_name = "N",
            default_value_t = 1,
            allow_negative_numbers = true
        )
    )]
    pub log_every: usize,
    /// Also draw the graph's `plots` panels (PNG and SVG) in the output folder.
    #[cfg_attr(feature = "cli", arg(long))]
    pub plots: bool,
    /// Replace an earlier run in the output folder. Without it, a folder
    /// whose `signals.csv` came from another run (other graph, overrides or
    /// fpiac version, per its `signals.manifest.ron`) is refused (exit 2);
    /// the same run again replaces it (runs are deterministic).
    #[cfg_attr(feature = "cli", arg(long))]
    pub overwrite: bool,
}

impl Default for RunOptions {
    /// The graph's own settings: its log, every row, `out/<name>`.
    fn default() -> RunOptions {
        RunOptions {
            set: Vec::new(),
            duration: None,
            dt: None,
            out: None,
            log: None,
            log_every: 1,
            plots: false,
            overwrite: false,
        }
    }
}

impl RunOptions {
    /// Whether the run records signals (not `--log none`).
    pub fn recording(&self) -> bool {
        self.log != Some(LogChoice::None)
    }

    /// What is wrong with the log options, if anything: `log_every` (one
    /// row in N) must be at least 1, and `plots` needs recorded signals and
    /// every cycle.
    pub fn problem(&self) -> Option<&'static str> {
        if self.log_every == 0 {
            Some("--log-every 0: keep one row in N needs N >= 1")
        } else if self.plots && !self.recording() {
            Some("`--plots` needs recorded signals: drop `--log none`")
        } else if self.plots && self.log_every != 1 {
            Some("`--plots` draws every cycle: drop `--log-every`")
        } else {
            None
        }
    }
}

/// A log larger than this (estimated) is announced before the run.
pub const BIG_LOG_BYTES: f64 = 1e9;
/// Estimated bytes of one value in the CSV (digits, sign, exponent, comma).
const BYTES_PER_VALUE: f64 = 20.0;

/// The warning a run prints before it starts when its log, one row in
/// `every`, would exceed [`BIG_LOG_BYTES`] (estimated), with how to keep it
/// smaller; `None` otherwise.
pub fn big_log_warning(sim: &Simulation, every: usize) -> Option<String> {
    let rows = sim.cycles().div_ceil(every.max(1));
    let width = sim.recorder().columns().len() + 1;
    let bytes = rows as f64 * width as f64 * BYTES_PER_VALUE;
    (bytes > BIG_LOG_BYTES).then(|| {
        let keep = (bytes / BIG_LOG_BYTES).ceil() as usize * every;
        format!(
            "warning: the log will be about {:.1} GB ({rows} rows of {width} columns, ~{BYTES_PER_VALUE} bytes a value)\n  help: keep one row in N with `--log-every {keep}` (or more), record fewer signals with the graph's `log` list, or none with `--log none`",
            bytes / 1e9
        )
    })
}
