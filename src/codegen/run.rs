//! The command line of a compiled binary: `run`'s options, the engine's
//! CSV through the compiled schedule, `run`'s panels (`--plots`), its
//! manifest and guard of earlier outputs, its warning before a big log,
//! its progress bar and its stop on SIGINT, SIGTERM and SIGHUP.

use crate::engine::interrupt::{self, Stop};
use crate::engine::manifest::{Manifest, guard, manifest_path, overrides, run_key};
use crate::engine::{Graph, Kernel, LoadError, Simulation, StreamLog, run_summary};
use crate::plot::{FORMATS, PlotSpec, prepare_panels};
use std::path::PathBuf;
use std::time::Instant;

/// Exit code of invalid input (as `fpiac run`).
const EXIT_INPUT: i32 = 2;
/// Exit code of a run-time fault.
const EXIT_FAULT: i32 = 3;
/// Exit code of output that cannot be written.
const EXIT_OUTPUT: i32 = 4;

/// Options of a compiled binary: those of `fpiac run` that decide the
/// signals.
#[derive(clap::Parser, Debug)]
#[command(about = "Run the compiled graph (fpiac compile): the options of `fpiac run`")]
struct Args {
    /// Load the parameters from this graph file instead of the one compiled
    /// (it must have the same structure).
    #[arg(long)]
    graph: Option<PathBuf>,
    /// Set a parameter: BLOCK.PARAM=RON_VALUE (repeatable).
    #[arg(long = "set", value_name = "BLOCK.PARAM=VALUE")]
    set: Vec<String>,
    /// Override the simulated duration (s).
    #[arg(long)]
    duration: Option<f64>,
    /// Override the cycle time (s).
    #[arg(long)]
    dt: Option<f64>,
    /// Output folder (default `out/<graph name>`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Which signals to record (default: the graph's `log`, or all).
    #[arg(long, value_parser = ["none", "all"])]
    log: Option<String>,
    /// Keep one row in N of the log (cycles 0, N, 2N, ...).
    #[arg(long, value_name = "N", default_value_t = 1)]
    log_every: usize,
    /// Replace an earlier run's output made with other settings.
    #[arg(long)]
    overwrite: bool,
    /// Also draw the graph's `plots` panels (PNG and SVG) in the output folder.
    #[arg(long)]
    plots: bool,
}

/// The `main` of a compiled binary: parses the command line (`args`
/// without the program name), runs the graph compiled into `make`'s kernel
/// and returns the exit code (0, 2 invalid input, 3 run-time fault, 4
/// output not writable, 128 + the signal after SIGINT, SIGTERM or SIGHUP,
/// as `fpiac run`: the run stops at a cycle boundary and keeps its rows).
/// `graph` is the compiled graph's file.
pub fn main<K: Kernel>(
    program: &str,
    args: impl IntoIterator<Item = String>,
    graph: &str,
    make: fn(&Simulation) -> Result<K, String>,
) -> i32 {
    let parsed = match <Args as clap::Parser>::try_parse_from(
        std::iter::once(program.to_string()).chain(args),
    ) {
        Ok(a) => a,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { EXIT_INPUT } else { 0 };
        }
    };
    match run_compiled(&parsed, graph, make) {
        Ok(code) => code,
        Err((code, message)) => {
            crate::errln!("{message}");
            code
        }
    }
}

/// What [`load`] gives: the simulation, the run's key ([`run_key`], the
/// same as `fpiac run`'s: the rows are) and the panels of `--plots`.
type Loaded = (Simulation, String, Vec<PlotSpec>);

/// Loads the graph, applies the overrides (and `--plots`' signals to
/// record) and builds it with the engine.
fn load(args: &Args, file: &std::path::Path) -> Result<Loaded, LoadError> {
    let mut g = Graph::load_with(file, &args.set, args.duration, args.dt)?;
    let log = match args.log.as_deref() {
        Some("none") => Some(0),
        Some("all") => Some(1),
        _ => None,
    };
    if log == Some(1) {
        g.log = None;
    }
    let panels = if args.plots {
        prepare_panels(&mut g)?
    } else {
        Vec::new()
    };
    let key = run_key(file, &g, log, args.log_every);
    Ok((g.build()?, key, panels))
}

/// Runs the compiled graph: the exit code, or an exit code and the message.
fn run_compiled<K: Kernel>(
    args: &Args,
    graph: &str,
    make: fn(&Simulation) -> Result<K, String>,
) -> Result<i32, (i32, String)> {
    let log_none = args.log.as_deref() == Some("none");
    if let Some(m) = interrupt::log_options_problem(log_none, args.log_every, args.plots) {
        return Err((EXIT_INPUT, format!("error: {m}")));
    }
    let file = args.graph.clone().unwrap_or_else(|| PathBuf::from(graph));
    let (mut sim, key, panels) =
        load(args, &file).map_err(|e| (EXIT_INPUT, e.to_string().trim_end().to_string()))?;
    let mut kernel =
        make(&sim).map_err(|e| (EXIT_INPUT, format!("error: {}: {e}", file.display())))?;
    let recording = args.log.as_deref() != Some("none");
    sim.set_recording(recording);
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(sim.name()));
    let csv = dir.join("signals.csv");
    let output = |what: &str, e: std::io::Error| {
        (
            EXIT_OUTPUT,
            format!("error: cannot {what} `{}`: {e}", dir.display()),
        )
    };
    let mpath = manifest_path(&csv);
    let mut manifest = Manifest::start(
        "run (compiled)",
        &file,
        key,
        overrides(&args.set, args.duration, args.dt),
    );
    manifest.dt = sim.dt();
    manifest.cycles = sim.cycles();
    if recording {
        std::fs::create_dir_all(&dir).map_err(|e| output("create the output folder", e))?;
        guard(&csv, &manifest.key, args.overwrite)
            .map_err(|e| (EXIT_INPUT, format!("error: {e}")))?;
        manifest
            .write(&mpath)
            .map_err(|e| output("write into", e))?;
    }
    if recording && !args.plots {
        if let Some(w) = interrupt::big_log_warning(&sim, args.log_every) {
            crate::errln!("{w}");
        }
        // streamed; with `--plots` the signals stay in memory for the panels
        let columns = sim.recorder().columns().to_vec();
        let stream = StreamLog::create(&csv, columns, args.log_every)
            .map_err(|e| output("write into", e))?;
        drop(sim.set_recorder(Box::new(stream)));
    }
    let start = Instant::now();
    // stops at a cycle boundary on SIGINT, SIGTERM or SIGHUP, as `fpiac run`,
    // with its progress bar on a terminal
    let mut progress = crate::progress::RunProgress::new(sim.cycles(), sim.dt());
    let result = interrupt::run_with(
        &mut sim,
        |k| progress.tick(k),
        |s| s.step_kernel(&mut kernel),
    );
    progress.finish();
    let wall = start.elapsed().as_secs_f64();
    if recording {
        if args.plots {
            sim.log().write_csv(&csv)
        } else {
            sim.recorder_mut().finish()
        }
        .map_err(|e| output("write into", e))?;
    }
    let drawn = if args.plots {
        let files = crate::plot::write_panels(&panels, sim.log(), &dir, &FORMATS, None)
            .map_err(|e| (EXIT_OUTPUT, format!("error: {}: {e}", file.display())))?;
        Some(format!("plots: {} files in {}", files.len(), dir.display()))
    } else {
        None
    };
    let cycles = sim.cycle();
    let summary = format!(
        "{} (compiled): {}",
        sim.name(),
        run_summary(cycles, sim.dt(), wall)
    );
    let width = sim.recorder().columns().len() + 1;
    let rows = sim.recorder().rows();
    let (outcome, status) = match result {
        Ok(()) => {
            crate::outln!("{summary}");
            if recording {
                crate::outln!("signals: {} ({width} columns, {rows} rows)", csv.display());
            }
            (Ok(0), "ok".to_string())
        }
        Err(stop) => {
            crate::outln!("{summary} (stopped)");
            let written = recording.then(|| csv.display().to_string());
            let note = interrupt::written_note(written.as_deref(), rows, args.log_every, sim.dt());
            let status = stop.status();
            let e = match stop {
                Stop::Fault(fault) => (EXIT_FAULT, format!("error: {fault}{note}")),
                Stop::Interrupted(sig) => (
                    interrupt::exit_code(sig),
                    interrupt::interrupted_message(sig, cycles, sim.dt(), &note),
                ),
            };
            (Err(e), status)
        }
    };
    if let Some(d) = drawn {
        crate::outln!("{d}");
    }
    if recording {
        // as `fpiac run`: what was done, and how it ended
        let (Ok(code) | Err((code, _))) = &outcome;
        if let Err(e) = manifest.finish(&mpath, cycles, wall, status, *code) {
            // the run's own error first; then this one
            if let Err((_, first)) = &outcome {
                crate::errln!("{first}");
            }
            return Err(output("write into", e));
        }
        crate::outln!("manifest: {}", mpath.display());
    }
    outcome
}
