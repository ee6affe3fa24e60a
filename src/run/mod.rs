//! One run, from options to finished manifest, for every front end:
//! `fpiac run`, a compiled graph's binary (`fpiac compile`), and any
//! program that embeds the library.
//!
//! [`run`] loads the graph with the [`RunOptions`], builds it, makes the
//! [`Stepper`] (the engine's schedule, or a compiled kernel), creates the
//! output folder, writes the manifest after checking that no earlier run
//! with other settings is in the way ([`manifest::guard`]), streams the log
//! to disk (or keeps it in memory for the panels of `plots`), runs until
//! the end, a fault or a stop requested through a [`StopFlag`], writes the
//! CSV and the panels, and finishes the manifest. What it has to say goes
//! through [`RunHooks`]: the lines of the report, a warning before a big
//! graph is built ([`big_graph_warning`]), before a big
//! log or for a block unstable at its period
//! ([`Simulation::stability_warnings`]), the progress of the run. Every error is a [`RunError`], whose
//! [`RunError::exit_code`] is the one table of exit codes. [`run_in_memory`]
//! is the same run with the signals kept in memory and nothing written.
//!
//! The library never installs a signal handler: a command-line binary
//! calls [`signals::install`] and passes [`signals::FLAG`]; a host program
//! passes a flag of its own.
//!
//! ```no_run
//! use fpiac::run::{EngineStep, Quiet, RunOptions, StopFlag, run};
//!
//! let options = RunOptions { duration: Some(1.0), ..RunOptions::default() };
//! let stop = StopFlag::new();
//! let report = run(
//!     "graphs/fig13_springs_affine.ron".as_ref(),
//!     &options,
//!     fpiac::run::Front::Engine,
//!     |_| Ok(EngineStep),
//!     &stop,
//!     &mut Quiet,
//! )
//! .map_err(|e| e.to_string())?;
//! assert_eq!(report.cycles, 1000);
//! # Ok::<(), String>(())
//! ```

mod error;
pub mod manifest;
mod memory;
mod options;
#[cfg(unix)]
pub mod signals;
mod size;
mod stop;
#[cfg(feature = "cli")]
mod terminal;

pub use error::{EXIT_FAULT, EXIT_INPUT, EXIT_IO, RunError};
pub use memory::{MemoryRun, run_in_memory};
pub use options::{BIG_LOG_BYTES, LogChoice, RunOptions, big_log_warning};
pub use size::{BIG_GRAPH_BLOCKS, big_graph_warning, flat_blocks, size_warnings};
pub use stop::{
    EngineStep, KernelStep, Stepper, Stop, StopFlag, TICK_EVERY, interrupted_message,
    run_until_stop, signal_exit_code, signal_name, written_note,
};
#[cfg(feature = "cli")]
pub use terminal::Terminal;

use crate::engine::{Graph, Simulation, StreamLog, run_summary};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Which front end runs: it names the run in the summary line and in the
/// manifest's `command` (the rows, and so the manifest's key, are the same).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Front {
    /// The engine's schedule (`fpiac run`).
    Engine,
    /// A compiled schedule (a binary of `fpiac compile`).
    Compiled,
}

impl Front {
    /// The manifest's `command`: `run` or `run (compiled)`.
    pub fn command(self) -> &'static str {
        match self {
            Front::Engine => "run",
            Front::Compiled => "run (compiled)",
        }
    }

    /// What follows the graph's name in the summary line.
    fn label(self) -> &'static str {
        match self {
            Front::Engine => "",
            Front::Compiled => " (compiled)",
        }
    }
}

/// What a run says while it goes: every method does nothing unless a front
/// end makes it ([`Quiet`] is such a silent one; the command line's prints
/// and draws a progress bar).
pub trait RunHooks {
    /// A line of the run's report (for standard output): the summary, the
    /// file written, the overrides, the panels, the manifest.
    fn line(&mut self, _line: &str) {}
    /// A warning given before the run starts (for standard error).
    fn warning(&mut self, _warning: &str) {}
    /// The run of `cycles` cycles of `dt` starts.
    fn start(&mut self, _cycles: usize, _dt: f64) {}
    /// `cycle` cycles are done (every [`TICK_EVERY`]).
    fn tick(&mut self, _cycle: usize) {}
    /// The run has stopped (before its output is written).
    fn stop(&mut self) {}
}

/// Hooks that say nothing.
#[derive(Debug, Default, Clone, Copy)]
pub struct Quiet;

impl RunHooks for Quiet {}

/// What a finished run did.
#[derive(Debug)]
pub struct RunReport {
    /// The graph's name.
    pub name: String,
    /// Cycles run.
    pub cycles: usize,
    /// Cycle time (s).
    pub dt: f64,
    /// Wall time of the cycles (s).
    pub wall_s: f64,
    /// The CSV written, if the run recorded.
    pub csv: Option<PathBuf>,
    /// The manifest written, if the run recorded.
    pub manifest: Option<PathBuf>,
    /// The panels' files (`plots`).
    pub panels: Vec<PathBuf>,
    /// The lines of the report, as [`RunHooks::line`] got them.
    pub lines: Vec<String>,
}

/// Runs the graph in `file` with `options`, each cycle taken by the
/// stepper `make` gives for the built simulation, until its end, a fault
/// or a stop requested through `stop`; see the module's docs for the
/// steps. An error of `make` (a compiled module made for another
/// structure) is a [`RunError::Structure`]. The signals of a run that
/// stopped early are written all the same, and the error says which
/// cycles they hold.
pub fn run<S: Stepper>(
    file: &Path,
    options: &RunOptions,
    front: Front,
    make: impl FnOnce(&Simulation) -> Result<S, Box<dyn std::error::Error + Send + Sync>>,
    stop: &StopFlag,
    hooks: &mut dyn RunHooks,
) -> Result<RunReport, RunError> {
    if let Some(m) = options.problem() {
        return Err(RunError::Options(m));
    }
    let mut graph = Graph::load_with(file, &options.set, options.duration, options.dt)?;
    if options.log == Some(LogChoice::All) {
        graph.log = None;
    }
    let panels = panels_of(&mut graph, options.plots)?;
    let key = manifest::run_key(&graph, options.log, options.log_every);
    for w in big_graph_warning(&graph)
        .into_iter()
        .chain(size_warnings(&graph))
    {
        hooks.warning(&w);
    }
    let mut sim = graph.build()?;
    let mut stepper = make(&sim).map_err(|error| RunError::Structure {
        file: file.to_path_buf(),
        error,
    })?;
    let recording = options.recording();
    sim.set_recording(recording);
    let dir = options
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(sim.name()));
    if recording && let Err(source) = std::fs::create_dir_all(&dir) {
        return Err(RunError::Io {
            action: "create the output folder",
            path: dir,
            source,
            help: "\n  help: choose another with `--out DIR`".into(),
        });
    }
    let csv = dir.join("signals.csv");
    let mpath = manifest::manifest_path(&csv);
    let mut manifest = manifest::Manifest::start(
        front.command(),
        &graph,
        key,
        manifest::overrides(&options.set, options.duration, options.dt),
    );
    manifest.dt = sim.dt();
    manifest.cycles = sim.cycles();
    if recording {
        manifest::guard(&csv, &manifest.key, options.overwrite).map_err(RunError::EarlierOutput)?;
        manifest
            .write(&mpath)
            .map_err(|e| RunError::write(&mpath, e))?;
    }
    for w in sim.stability_warnings() {
        hooks.warning(&w);
    }
    if recording && !options.plots {
        if let Some(w) = big_log_warning(&sim, options.log_every) {
            hooks.warning(&w);
        }
        // streamed; with `plots` the signals stay in memory for the panels
        let columns = sim.recorder().columns().to_vec();
        let stream = StreamLog::create(&csv, columns, options.log_every)
            .map_err(|e| RunError::write(&csv, e))?;
        drop(sim.set_recorder(Box::new(stream)));
    }
    let (tapped, settle) = tap_metrics(&mut sim, &graph, recording);
    let start = Instant::now();
    hooks.start(sim.cycles(), sim.dt());
    let result = run_until_stop(&mut sim, &mut stepper, stop, |k| hooks.tick(k));
    hooks.stop();
    let wall = start.elapsed().as_secs_f64();
    let cycles = sim.cycle();
    let written = if recording {
        if options.plots {
            sim.log().write_csv(&csv)
        } else {
            sim.recorder_mut().finish()
        }
        .map_err(|e| RunError::write(&csv, e))?;
        Some(csv.clone())
    } else {
        None
    };
    let drawn = draw(&panels, &sim, &dir, file)?;
    let mut lines = Vec::new();
    let mut say = |line: String| {
        hooks.line(&line);
        lines.push(line);
    };
    let summary = format!(
        "{}{}: {}{}",
        sim.name(),
        front.label(),
        run_summary(cycles, sim.dt(), wall),
        metrics_text(tapped.as_ref(), settle)
    );
    let rows = sim.recorder().rows();
    let width = sim.recorder().columns().len() + 1;
    let (outcome, status) = match result {
        Ok(()) => {
            say(summary);
            if let Some(p) = &written {
                say(format!(
                    "signals: {} ({width} columns, {rows} rows)",
                    p.display()
                ));
            }
            (Ok(()), "ok".to_string())
        }
        Err(stop) => {
            say(format!("{summary} (stopped)"));
            let shown = written.as_ref().map(|p| p.display().to_string());
            let note = written_note(shown.as_deref(), rows, options.log_every, sim.dt());
            let status = stop.status();
            let e = match stop {
                Stop::Fault(fault) => RunError::Fault { fault, note },
                Stop::Interrupted(signal) => RunError::Interrupted {
                    message: interrupted_message(signal, cycles, sim.dt(), &note),
                    signal,
                },
            };
            (Err(e), status)
        }
    };
    if !manifest.overrides.is_empty() {
        say(format!("overrides: {}", manifest.overrides.join(" ")));
    }
    if !drawn.is_empty() {
        say(format!("plots: {} files in {}", drawn.len(), dir.display()));
    }
    if recording {
        let code = outcome.as_ref().map_or_else(RunError::exit_code, |_| 0);
        if let Err(e) = manifest.finish(&mpath, cycles, wall, status, code) {
            let write = Box::new(RunError::write(&mpath, e));
            return Err(match outcome {
                Err(first) => RunError::Finish {
                    run: Box::new(first),
                    write,
                },
                Ok(()) => *write,
            });
        }
        say(format!("manifest: {}", mpath.display()));
    }
    outcome.map(|()| RunReport {
        name: sim.name().to_string(),
        cycles,
        dt: sim.dt(),
        wall_s: wall,
        csv: written,
        manifest: recording.then_some(mpath),
        panels: drawn,
        lines,
    })
}

/// When the run records: its recorder behind a [`MetricsTap`] measuring
/// the graph's metrics for the summary line (the tracking error from
/// `min(3 s, duration / 2)`, the default `--settle` of a sweep), the handle
/// that reads them and that time.
#[cfg(feature = "sweep")]
fn tap_metrics(
    sim: &mut Simulation,
    graph: &Graph,
    recording: bool,
) -> (
    Option<std::sync::Arc<std::sync::Mutex<crate::sweep::Tapped>>>,
    f64,
) {
    let settle = 3.0f64.min(sim.cycles() as f64 * sim.dt() / 2.0);
    if !recording {
        return (None, settle);
    }
    let inner = sim.set_recorder(Box::new(crate::engine::SignalLog::with_capacity(
        Vec::new(),
        0,
    )));
    match crate::sweep::MetricsTap::new(inner, graph, settle) {
        Ok((tap, tapped)) => {
            drop(sim.set_recorder(Box::new(tap)));
            (Some(tapped), settle)
        }
        Err(inner) => {
            drop(sim.set_recorder(inner));
            (None, settle)
        }
    }
}

/// Without the `sweep` feature the summary has no metrics.
#[cfg(not(feature = "sweep"))]
fn tap_metrics(_: &mut Simulation, _: &Graph, _: bool) -> (Option<()>, f64) {
    (None, 0.0)
}

/// The metrics part of the summary line (empty when none were measured).
#[cfg(feature = "sweep")]
fn metrics_text(tapped: Option<&crate::sweep::TapHandle>, settle: f64) -> String {
    tapped.map_or_else(String::new, |t| {
        let m = *t.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        crate::sweep::summary_metrics(&m, crate::engine::round_time(settle))
    })
}

/// Without the `sweep` feature the summary has no metrics.
#[cfg(not(feature = "sweep"))]
fn metrics_text(_: Option<&()>, _: f64) -> String {
    String::new()
}

/// The panels `plots` draws (none without it).
#[cfg(feature = "plot")]
type Panels = Vec<crate::plot::PlotSpec>;
/// Without the `plot` feature there are no panels.
#[cfg(not(feature = "plot"))]
struct Panels;

/// The graph's panels, and their signals added to its log, when `plots`.
#[cfg(feature = "plot")]
fn panels_of(graph: &mut Graph, plots: bool) -> Result<Panels, RunError> {
    if plots {
        Ok(crate::plot::prepare_panels(graph)?)
    } else {
        Ok(Vec::new())
    }
}

/// Without the `plot` feature, `plots` is refused.
#[cfg(not(feature = "plot"))]
fn panels_of(_graph: &mut Graph, plots: bool) -> Result<Panels, RunError> {
    if plots {
        Err(RunError::NoPlots)
    } else {
        Ok(Panels)
    }
}

/// Draws the panels into `dir`: the files written.
#[cfg(feature = "plot")]
fn draw(
    panels: &Panels,
    sim: &Simulation,
    dir: &Path,
    file: &Path,
) -> Result<Vec<PathBuf>, RunError> {
    if panels.is_empty() {
        return Ok(Vec::new());
    }
    crate::plot::write_panels(panels, sim.log(), dir, &crate::plot::FORMATS, None).map_err(
        |source| RunError::Plot {
            file: file.to_path_buf(),
            source,
        },
    )
}

/// Without the `plot` feature nothing is drawn.
#[cfg(not(feature = "plot"))]
fn draw(_: &Panels, _: &Simulation, _: &Path, _: &Path) -> Result<Vec<PathBuf>, RunError> {
    Ok(Vec::new())
}
