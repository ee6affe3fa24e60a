//! `fpiac run`: run a graph, stream its signals to disk, print a summary.
//!
//! The rows go to `<out>/signals.csv.partial` as the run goes (a
//! [`StreamLog`]: memory does not grow with the duration), and the file is
//! renamed to `signals.csv` at the end, after a fault, or after SIGINT /
//! SIGTERM / SIGHUP (exit 130 / 143 / 129). Killed outright, the `.partial`
//! file holds every complete row up to the last flush (at most about a
//! second old). With `--plots` the signals are kept in memory instead (the
//! panels need them), and written at the end.

use super::error::{CliError, finish};
use super::{GraphArgs, LogChoice, load};
use fpiac::engine::interrupt::{self, Stop};
use fpiac::engine::manifest::{Manifest, guard, manifest_path, overrides, run_key};
use fpiac::engine::{StreamLog, run_summary};
use fpiac::progress::RunProgress;
use std::path::PathBuf;
use std::time::Instant;

/// `fpiac run` arguments.
#[derive(clap::Args)]
pub struct RunArgs {
    #[command(flatten)]
    graph: GraphArgs,
    /// Output folder (default `out/<graph name>`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Which signals to record (default: the graph's `log`, or all).
    #[arg(long, value_enum)]
    log: Option<LogChoice>,
    /// Keep one row in N of the log (cycles 0, N, 2N, ...).
    #[arg(long, value_name = "N", default_value_t = 1)]
    log_every: usize,
    /// Also draw the graph's `plots` panels (PNG and SVG) in the output folder.
    #[arg(long)]
    plots: bool,
    /// Replace an earlier run in the output folder. Without it, a folder
    /// whose `signals.csv` came from another run (other graph, overrides or
    /// fpiac version, per its `signals.manifest.ron`) is refused (exit 2);
    /// the same run again replaces it (runs are deterministic).
    #[arg(long)]
    overwrite: bool,
}

/// Runs the graph; returns the exit code.
pub fn run(args: &RunArgs) -> i32 {
    finish(run_graph(args))
}

/// Runs the graph: Ok when every cycle ran.
fn run_graph(args: &RunArgs) -> Result<(), CliError> {
    let log = args.log;
    let plots = args.plots;
    let log_none = matches!(log, Some(LogChoice::None));
    if let Some(m) = interrupt::log_options_problem(log_none, args.log_every, plots) {
        return Err(input(m));
    }
    let mut graph = load(&args.graph)?;
    if matches!(log, Some(LogChoice::All)) {
        graph.log = None;
    }
    let mut panels = Vec::new();
    if plots {
        panels = fpiac::plot::prepare_panels(&mut graph)?;
    }
    let mut sim = graph.build()?;
    let recording = !matches!(log, Some(LogChoice::None));
    sim.set_recording(recording);
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&graph.name));
    if recording && let Err(source) = std::fs::create_dir_all(&dir) {
        return Err(CliError::Io {
            action: "create the output folder",
            path: dir,
            source,
            help: "\n  help: choose another with `--out DIR`".into(),
        });
    }
    let csv = dir.join("signals.csv");
    let mpath = manifest_path(&csv);
    let mut manifest = Manifest::start(
        "run",
        &args.graph.graph,
        run_key(
            &args.graph.graph,
            &graph,
            args.log.map(|l| l as u8),
            args.log_every,
        ),
        overrides(&args.graph.set, args.graph.duration, args.graph.dt),
    );
    manifest.dt = sim.dt();
    manifest.cycles = sim.cycles();
    if recording {
        guard(&csv, &manifest.key, args.overwrite)?;
        manifest
            .write(&mpath)
            .map_err(|e| CliError::write(&mpath, e))?;
    }
    if recording && !plots {
        if let Some(w) = interrupt::big_log_warning(&sim, args.log_every) {
            errln!("{w}");
        }
        let columns = sim.recorder().columns().to_vec();
        let stream = StreamLog::create(&csv, columns, args.log_every)
            .map_err(|e| CliError::write(&csv, e))?;
        drop(sim.set_recorder(Box::new(stream)));
    }
    let start = Instant::now();
    let mut progress = RunProgress::new(sim.cycles(), sim.dt());
    let result = interrupt::run(&mut sim, |k| progress.tick(k));
    progress.finish();
    let wall = start.elapsed().as_secs_f64();
    let cycles = sim.cycle();
    let written = if recording {
        if plots {
            sim.log().write_csv(&csv)
        } else {
            sim.recorder_mut().finish()
        }
        .map_err(|e| CliError::write(&csv, e))?;
        Some(csv.display().to_string())
    } else {
        None
    };
    let mut drawn = None;
    if plots {
        let files =
            fpiac::plot::write_panels(&panels, sim.log(), &dir, &fpiac::plot::FORMATS, None)
                .map_err(|e| CliError::Output(format!("{}: {e}", graph.source.file)))?;
        drawn = Some(format!("plots: {} files in {}", files.len(), dir.display()));
    }
    let summary = format!("{}: {}", sim.name(), run_summary(cycles, sim.dt(), wall));
    let rows = sim.recorder().rows();
    let width = sim.recorder().columns().len() + 1;
    let (outcome, status) = match result {
        Ok(()) => {
            outln!("{summary}");
            if let Some(p) = &written {
                outln!("signals: {p} ({width} columns, {rows} rows)");
            }
            (Ok(()), "ok".to_string())
        }
        Err(stop) => {
            outln!("{summary} (stopped)");
            let note = interrupt::written_note(written.as_deref(), rows, args.log_every, sim.dt());
            let status = stop.status();
            let e = match stop {
                Stop::Fault(fault) => CliError::Fault {
                    message: fault.to_string(),
                    note,
                },
                Stop::Interrupted(sig) => CliError::Interrupted {
                    message: interrupt::interrupted_message(sig, cycles, sim.dt(), &note),
                    code: interrupt::exit_code(sig),
                },
            };
            (Err(e), status)
        }
    };
    if !manifest.overrides.is_empty() {
        outln!("overrides: {}", manifest.overrides.join(" "));
    }
    if let Some(d) = drawn {
        outln!("{d}");
    }
    if recording {
        let code = outcome.as_ref().map_or_else(CliError::exit_code, |_| 0);
        if let Err(e) = manifest.finish(&mpath, cycles, wall, status, code) {
            // the run's own error first; then this one
            if let Err(first) = outcome {
                errln!("{first}");
            }
            return Err(CliError::write(&mpath, e));
        }
        outln!("manifest: {}", mpath.display());
    }
    outcome
}

fn input(m: &str) -> CliError {
    CliError::Input(m.to_string())
}
