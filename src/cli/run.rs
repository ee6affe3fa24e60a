//! `fpiac run`: run a graph, stream its signals to disk, print a summary.
//!
//! The rows go to `<out>/signals.csv.partial` as the run goes (a
//! [`StreamLog`]: memory does not grow with the duration), and the file is
//! renamed to `signals.csv` at the end, after a fault, or after SIGINT /
//! SIGTERM / SIGHUP (exit 130 / 143 / 129). Killed outright, the `.partial`
//! file holds every complete row up to the last flush (at most about a
//! second old). With `--plots` the signals are kept in memory instead (the
//! panels need them), and written at the end.

use super::interrupt::{self, Stop};
use super::manifest::{Manifest, guard, manifest_path, overrides};
use super::progress::RunProgress;
use super::{EXIT_FAULT, EXIT_INPUT, GraphArgs, LogChoice, load};
use fpiac::engine::{Simulation, StreamLog, round_time};
use fpiac::sweep::fingerprint;
use std::path::PathBuf;
use std::time::Instant;

/// A log larger than this (estimated) is announced before the run.
const BIG_LOG_BYTES: f64 = 1e9;
/// Estimated bytes of one value in the CSV (digits, sign, exponent, comma).
const BYTES_PER_VALUE: f64 = 20.0;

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
    let log = args.log;
    let plots = args.plots;
    if args.log_every == 0 {
        eprintln!("error: --log-every 0: keep one row in N needs N >= 1");
        return EXIT_INPUT;
    }
    let mut graph = match load(&args.graph) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("{e}");
            return EXIT_INPUT;
        }
    };
    if matches!(log, Some(LogChoice::All)) {
        graph.log = None;
    }
    let mut panels = Vec::new();
    if plots {
        if matches!(log, Some(LogChoice::None)) {
            eprintln!("error: `--plots` needs recorded signals: drop `--log none`");
            return EXIT_INPUT;
        }
        if args.log_every != 1 {
            eprintln!("error: `--plots` draws every cycle: drop `--log-every`");
            return EXIT_INPUT;
        }
        match super::plots::prepare(&mut graph) {
            Ok(p) => panels = p,
            Err(e) => {
                eprintln!("{e}");
                return EXIT_INPUT;
            }
        }
    }
    let mut sim = match graph.build() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return EXIT_INPUT;
        }
    };
    let recording = !matches!(log, Some(LogChoice::None));
    sim.set_recording(recording);
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&graph.name));
    if recording && let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!(
            "error: cannot create the output folder `{}`: {e}\n  help: choose another with `--out DIR`",
            dir.display()
        );
        return EXIT_INPUT;
    }
    let csv = dir.join("signals.csv");
    let mpath = manifest_path(&csv);
    let mut manifest = Manifest::start(
        "run",
        &args.graph.graph,
        run_key(args, &graph),
        overrides(&args.graph.set, args.graph.duration, args.graph.dt),
    );
    manifest.dt = sim.dt();
    manifest.cycles = sim.cycles();
    if recording {
        if let Err(m) = guard(&csv, &manifest.key, args.overwrite) {
            eprintln!("error: {m}");
            return EXIT_INPUT;
        }
        if let Err(e) = manifest.write(&mpath) {
            eprintln!("error: cannot write `{}`: {e}", mpath.display());
            return EXIT_INPUT;
        }
    }
    if recording && !plots {
        warn_if_big(&sim, args.log_every);
        let columns = sim.recorder().columns().to_vec();
        match StreamLog::create(&csv, columns, args.log_every) {
            Ok(s) => drop(sim.set_recorder(Box::new(s))),
            Err(e) => {
                eprintln!("error: cannot write `{}`: {e}", csv.display());
                return EXIT_INPUT;
            }
        }
    }
    let start = Instant::now();
    let mut progress = RunProgress::new(sim.cycles(), sim.dt());
    let result = interrupt::run(&mut sim, |k| progress.tick(k));
    progress.finish();
    let wall = start.elapsed().as_secs_f64();
    let cycles = sim.cycle();
    let written = if recording {
        let done = if plots {
            sim.log().write_csv(&csv)
        } else {
            sim.recorder_mut().finish()
        };
        match done {
            Ok(()) => Some(csv.display().to_string()),
            Err(e) => {
                eprintln!("error: cannot write `{}`: {e}", csv.display());
                return EXIT_INPUT;
            }
        }
    } else {
        None
    };
    let mut drawn = None;
    if plots {
        match fpiac::plot::write_panels(&panels, sim.log(), &dir, &super::plots::FORMATS, None) {
            Ok(files) => drawn = Some(format!("plots: {} files in {}", files.len(), dir.display())),
            Err(e) => {
                eprintln!("error: {}: {e}", graph.source.file);
                return EXIT_INPUT;
            }
        }
    }
    let rate = if wall > 0.0 {
        cycles as f64 / wall
    } else {
        f64::INFINITY
    };
    let summary = format!(
        "{}: {cycles} cycles, {} s simulated, {wall:.3} s wall, {rate:.0} cycles/s",
        sim.name(),
        round_time(cycles as f64 * sim.dt()),
    );
    let rows = sim.recorder().rows();
    let width = sim.recorder().columns().len() + 1;
    let (code, status) = match result {
        Ok(()) => {
            println!("{summary}");
            if let Some(p) = &written {
                println!("signals: {p} ({width} columns, {rows} rows)");
            }
            (0, "ok".to_string())
        }
        Err(stop) => {
            let (code, status) = match stop {
                Stop::Fault(fault) => {
                    eprintln!("error: {fault}");
                    (EXIT_FAULT, format!("fault: {fault}"))
                }
                Stop::Interrupted(sig) => {
                    eprintln!(
                        "interrupted at cycle {cycles} (t = {} s) by {}",
                        round_time(cycles as f64 * sim.dt()),
                        interrupt::name(sig)
                    );
                    let status = format!("interrupted by {}", interrupt::name(sig));
                    (interrupt::exit_code(sig), status)
                }
            };
            println!("{summary} (stopped)");
            note_written(written.as_deref(), rows, args.log_every, sim.dt());
            (code, status)
        }
    };
    if !manifest.overrides.is_empty() {
        println!("overrides: {}", manifest.overrides.join(" "));
    }
    if let Some(d) = drawn {
        println!("{d}");
    }
    if recording {
        manifest.done = cycles;
        manifest.wall_s = wall;
        manifest.status = status;
        manifest.exit_code = Some(code);
        if let Err(e) = manifest.write(&mpath) {
            eprintln!("error: cannot write `{}`: {e}", mpath.display());
            return EXIT_INPUT;
        }
        println!("manifest: {}", mpath.display());
    }
    code
}

/// The key of a run: what decides its rows (fpiac's version, the graph
/// file's bytes, the loaded graph with its overrides, the log options).
fn run_key(args: &RunArgs, graph: &fpiac::engine::Graph) -> String {
    let bytes = std::fs::read(&args.graph.graph).unwrap_or_default();
    let mut loaded = String::new();
    super::resume::describe(graph, &mut loaded);
    let options = format!(
        "log {:?} every {} plots {}",
        args.log.map(|l| l as u8),
        args.log_every,
        args.plots
    );
    fingerprint([
        env!("CARGO_PKG_VERSION").as_bytes(),
        &bytes,
        loaded.as_bytes(),
        options.as_bytes(),
    ])
}

/// The note after a stop: which cycles the file holds.
fn note_written(written: Option<&str>, rows: usize, every: usize, dt: f64) {
    match (written, rows) {
        (Some(p), 0) => eprintln!("  note: no cycle was recorded; `{p}` holds the header only"),
        (Some(p), k) => {
            let last = (k - 1) * every;
            let step = if every > 1 {
                format!(", one in {every}")
            } else {
                String::new()
            };
            eprintln!(
                "  note: the signals of cycles 0..{last}{step} (t <= {} s) were written to `{p}`",
                round_time(last as f64 * dt)
            )
        }
        (None, _) => eprintln!("  note: recording was off (`--log none`): no signals written"),
    }
}

/// Warns before a run whose log would exceed [`BIG_LOG_BYTES`].
fn warn_if_big(sim: &Simulation, every: usize) {
    let rows = sim.cycles().div_ceil(every);
    let width = sim.recorder().columns().len() + 1;
    let bytes = rows as f64 * width as f64 * BYTES_PER_VALUE;
    if bytes > BIG_LOG_BYTES {
        let keep = (bytes / BIG_LOG_BYTES).ceil() as usize * every;
        eprintln!(
            "warning: the log will be about {:.1} GB ({rows} rows of {width} columns, ~{BYTES_PER_VALUE} bytes a value)\n  help: keep one row in N with `--log-every {keep}` (or more), record fewer signals with the graph's `log` list, or none with `--log none`",
            bytes / 1e9
        );
    }
}
