//! `fpiac run`: run a graph, write its signals, print a summary.

use super::interrupt::{self, EXIT_INTERRUPTED, Stop};
use super::{EXIT_FAULT, EXIT_INPUT, GraphArgs, LogChoice, load};
use std::path::PathBuf;
use std::time::Instant;

/// Runs the graph; returns the exit code.
pub fn run(args: &GraphArgs, out: Option<PathBuf>, log: Option<LogChoice>, plots: bool) -> i32 {
    let mut graph = match load(args) {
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
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&graph.name));
    if recording && let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!(
            "error: cannot create the output folder `{}`: {e}\n  help: choose another with `--out DIR`",
            dir.display()
        );
        return EXIT_INPUT;
    }
    let start = Instant::now();
    let result = interrupt::run(&mut sim);
    let wall = start.elapsed().as_secs_f64();
    let cycles = sim.cycle();
    let csv = dir.join("signals.csv");
    let written = if recording {
        match sim.log().write_csv(&csv) {
            Ok(()) => Some(csv.display().to_string()),
            Err(e) => {
                eprintln!("error: cannot write `{}`: {e}", csv.display());
                return EXIT_INPUT;
            }
        }
    } else {
        None
    };
    if plots {
        match fpiac::plot::write_panels(&panels, sim.log(), &dir, &super::plots::FORMATS, None) {
            Ok(files) => println!("plots: {} files in {}", files.len(), dir.display()),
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
        cycles as f64 * sim.dt(),
    );
    match result {
        Ok(()) => {
            println!("{summary}");
            if let Some(p) = written {
                println!("signals: {p} ({} columns)", sim.log().columns().len() + 1);
            }
            0
        }
        Err(stop) => {
            let code = match stop {
                Stop::Fault(fault) => {
                    eprintln!("error: {fault}");
                    EXIT_FAULT
                }
                Stop::Interrupted => {
                    eprintln!(
                        "interrupted at cycle {cycles} (t = {} s)",
                        fpiac::engine::round_time(cycles as f64 * sim.dt())
                    );
                    EXIT_INTERRUPTED
                }
            };
            println!("{summary} (stopped)");
            match (written, sim.log().rows()) {
                (Some(p), 0) => {
                    eprintln!("  note: no cycle was recorded; `{p}` holds the header only")
                }
                (Some(p), k) => eprintln!(
                    "  note: the signals of cycles 0..{} (t <= {} s) were written to `{p}`",
                    k - 1,
                    fpiac::engine::round_time((k - 1) as f64 * sim.dt())
                ),
                (None, _) => {
                    eprintln!("  note: recording was off (`--log none`): no signals written")
                }
            }
            code
        }
    }
}
