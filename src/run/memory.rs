//! [`run_in_memory`]: one run whose signals stay in memory, for a host
//! program that wants them as values rather than as files (the Python
//! package, a notebook, a test). It is [`super::run`] without the output
//! folder: the same loading of the times, the same key and manifest, the
//! same build, stability warnings and [`run_until_stop`] on the stepper
//! given, and the log kept as `--log-every` would keep it, but in a
//! [`SignalLog`](crate::engine::SignalLog) ([`EveryLog`]) instead of a CSV.
//! Nothing is written and no process is started.

use super::manifest::{self, Manifest};
use super::{EXIT_FAULT, LogChoice, RunError, RunOptions, Stepper, Stop, StopFlag};
use super::{run_until_stop, signal_exit_code};
use crate::engine::{EveryLog, Graph, Simulation, run_summary};
use std::time::Instant;

/// What [`run_in_memory`] did: the simulation after the run (its
/// [`Simulation::log`] holds the recorded rows, one cycle in `log_every`),
/// the manifest `fpiac run` would have written (finished), the warnings
/// given before the run, the summary line and how it ended.
#[derive(Debug)]
pub struct MemoryRun {
    /// The simulation, stopped at [`Simulation::cycle`].
    pub sim: Simulation,
    /// The manifest, finished: cycles done, wall time, status, exit code.
    pub manifest: Manifest,
    /// The warnings of the run's start (a block unstable at its period).
    pub warnings: Vec<String>,
    /// The summary line: `NAME: N cycles, T s simulated, W s wall, R cycles/s`.
    pub summary: String,
    /// `Ok` when every cycle ran; the fault or the stop otherwise (the
    /// rows up to it are in the log).
    pub outcome: Result<(), Stop>,
}

/// Runs `graph` (loaded, with the overrides `options.set` already applied
/// to it: [`Graph::load_with`], or [`Graph::set`] one by one; they are
/// named in the manifest) for `options`' duration and cycle time, each
/// cycle taken by `stepper`, until its end, a fault or a stop requested
/// through `stop`. The signals are those of `options.log` (the graph's own,
/// all, or none), one cycle in `options.log_every`. `options.out` and
/// `options.overwrite` do not apply (nothing is written); `options.plots`
/// is refused. An error is one found before the first cycle; a fault or a
/// stop is the [`MemoryRun::outcome`], with the rows recorded up to it.
pub fn run_in_memory<S: Stepper + ?Sized>(
    graph: &Graph,
    options: &RunOptions,
    stepper: &mut S,
    stop: &StopFlag,
) -> Result<MemoryRun, RunError> {
    if options.plots {
        return Err(RunError::Options(
            "`plots` draws files: a run in memory draws none",
        ));
    }
    if let Some(m) = options.problem() {
        return Err(RunError::Options(m));
    }
    let mut graph = graph.clone();
    graph.set_times(options.duration, options.dt)?;
    if options.log == Some(LogChoice::All) {
        graph.log = None;
    }
    let key = manifest::run_key(&graph, options.log, options.log_every);
    let mut sim = graph.build()?;
    let recording = options.recording();
    sim.set_recording(recording);
    if recording && options.log_every > 1 {
        let columns = sim.recorder().columns().to_vec();
        let every = EveryLog::new(columns, options.log_every, sim.cycles());
        drop(sim.set_recorder(Box::new(every)));
    }
    let mut manifest = Manifest::start(
        "run",
        &graph,
        key,
        manifest::overrides(&options.set, options.duration, options.dt),
    );
    manifest.dt = sim.dt();
    manifest.cycles = sim.cycles();
    let warnings = sim.stability_warnings();
    let start = Instant::now();
    let outcome = run_until_stop(&mut sim, stepper, stop, |_| {});
    let wall = start.elapsed().as_secs_f64();
    let (status, code) = match &outcome {
        Ok(()) => ("ok".to_string(), 0),
        Err(s @ Stop::Fault(_)) => (s.status(), EXIT_FAULT),
        Err(s @ Stop::Interrupted(sig)) => (s.status(), signal_exit_code(*sig)),
    };
    manifest.done = sim.cycle();
    manifest.wall_s = wall;
    manifest.status = status;
    manifest.exit_code = Some(code);
    let summary = format!(
        "{}: {}",
        sim.name(),
        run_summary(sim.cycle(), sim.dt(), wall)
    );
    Ok(MemoryRun {
        sim,
        manifest,
        warnings,
        summary,
        outcome,
    })
}
