//! Running a sweep: the graph is built and checked once per thread, and
//! each grid point sets its values on that [`Simulation`]
//! ([`Simulation::set`]; a point whose values change the structure, or
//! set a rate, is built from its own graph), recording only the metric
//! signals; one row per run, sorted by grid index, so that the table does
//! not depend on the number of threads or the order in which runs finish.

use super::grid::{Grid, Shard};
use super::metrics::{METRIC_NAMES, MetricSignals, MetricsSpec};
use super::row::{Outcome, SweepRow};
use super::table::SweepTable;
use crate::engine::{Graph, LoadError, ProblemKind, Simulation, round_time};
#[cfg(feature = "cli")]
use indicatif::ProgressBar;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

/// Sweep settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepOptions {
    /// Metrics of the tracking error ignore `t < settle` (s).
    pub settle: f64,
    /// Run only this slice of the grid.
    pub shard: Option<Shard>,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            settle: 3.0,
            shard: None,
        }
    }
}

/// The header of `sweep.csv` for a grid.
pub fn header(grid: &Grid) -> Vec<String> {
    let mut h = vec!["index".to_string()];
    h.extend(grid.axes.iter().map(|a| a.name.clone()));
    h.extend(["status", "cycle", "time", "reason"].map(String::from));
    h.extend(METRIC_NAMES.map(String::from));
    h
}

/// The metric signals of `graph`: its `metrics` section, or the defaults
/// that exist in it.
pub fn metric_signals(graph: &Graph) -> Result<MetricSignals, LoadError> {
    let mut all = graph.clone();
    all.log = None;
    let sim = all.build()?;
    let columns = sim.log().columns();
    let (spec, strict) = match super::metrics::metrics_of(graph)? {
        Some(m) => (m, true),
        None => (MetricsSpec::default(), false),
    };
    MetricSignals::resolve(&spec, columns, strict).map_err(|e| {
        let line = graph.source.field_line("metrics");
        LoadError::single(
            graph
                .source
                .at_line(ProblemKind::Section, line, e.to_string()),
        )
    })
}

/// Runs the grid points of `grid` (those of `opts.shard`) on `graph`, on
/// as many threads as the current rayon pool has, ticking `progress` once
/// per finished run; all rows in memory, sorted by grid index.
///
/// Invalid overrides (unknown parameter, value of the wrong type) are
/// errors before anything runs; a point whose graph fails its checks gets
/// the status `invalid`; a run-time fault gives `stopped`, with its cycle,
/// time and reason, and metrics over the cycles recorded before it.
/// (With the `cli` feature, which brings the progress bar; [`run_table`]
/// is the same without it.)
#[cfg(feature = "cli")]
pub fn run(
    graph: &Graph,
    grid: &Grid,
    opts: &SweepOptions,
    progress: &ProgressBar,
) -> Result<SweepTable, LoadError> {
    progress.set_length(shard_len(grid.len(), opts.shard) as u64);
    let threads = rayon::current_num_threads();
    let (table, _) = run_table(graph, grid, opts, threads, &|| false, || progress.inc(1))?;
    Ok(table)
}

/// [`run`] on `threads` threads, calling `tick` once per finished run (on
/// the calling thread) and stopping when `stop()` holds (see
/// [`run_points`]): the table of the runs that finished, sorted by grid
/// index (every point unless stopped), and how the sweep ended.
pub fn run_table(
    graph: &Graph,
    grid: &Grid,
    opts: &SweepOptions,
    threads: usize,
    stop: &(dyn Fn() -> bool + Sync),
    mut tick: impl FnMut(),
) -> Result<(SweepTable, Ended), LoadError> {
    let mut rows = Vec::new();
    let ended = run_points(graph, grid, opts, threads, &|_| false, stop, |i, r| {
        tick();
        rows.push((i, r));
    })?;
    rows.sort_by_key(|r| r.0);
    let table = SweepTable {
        header: header(grid),
        rows: rows.into_iter().map(|r| r.1.fields()).collect(),
    };
    Ok((table, ended))
}

/// Number of grid indices of a grid of `len` points in `shard`.
pub fn shard_len(len: usize, shard: Option<Shard>) -> usize {
    match shard {
        None => len,
        Some(s) if s.index < len => (len - s.index).div_ceil(s.count),
        Some(_) => 0,
    }
}

/// How [`run_points`] ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// Every point of the shard was run (or skipped).
    Complete,
    /// `stop` returned true: the runs in progress were discarded.
    Stopped,
}

/// Runs the points of `grid` (those of `opts.shard`, except those for
/// which `skip(index)` holds) on `threads` threads, handing `on_row` each
/// finished row (on the calling thread, in the order runs finish).
///
/// The grid is never enumerated: each thread takes the next grid index,
/// builds that point's graph, runs it and sends its row, so memory depends
/// on the number of threads, not on the grid. Indices are taken in
/// increasing order. When `stop()` holds (checked between runs and every
/// 64 cycles within one) the threads end and the runs in progress are
/// dropped. Overrides that fail are errors before anything runs
/// ([`Grid::check`]).
pub fn run_points(
    graph: &Graph,
    grid: &Grid,
    opts: &SweepOptions,
    threads: usize,
    skip: &(dyn Fn(usize) -> bool + Sync),
    stop: &(dyn Fn() -> bool + Sync),
    mut on_row: impl FnMut(usize, SweepRow),
) -> Result<Ended, LoadError> {
    let signals = metric_signals(graph)?;
    grid.check(graph)?;
    let mut base = graph.clone();
    base.log = Some(signals.record.clone());
    let positions = shard_len(grid.len(), opts.shard);
    let next = AtomicUsize::new(0);
    let stopped = AtomicBool::new(false);
    let threads = threads.max(1);
    let (tx, rx) = mpsc::sync_channel::<(usize, SweepRow)>(threads * 2);
    std::thread::scope(|s| {
        for _ in 0..threads {
            let tx = tx.clone();
            let (base, signals, next, stopped) = (&base, &signals, &next, &stopped);
            s.spawn(move || {
                // built and checked once; each point sets its values on it
                let mut built = base.build().ok();
                loop {
                    if stop() {
                        stopped.store(true, Ordering::Relaxed);
                        break;
                    }
                    let j = next.fetch_add(1, Ordering::Relaxed);
                    if j >= positions {
                        break;
                    }
                    let i = opts.shard.map_or(j, |s| j * s.count + s.index);
                    if skip(i) {
                        continue;
                    }
                    match row(grid, i, base, &mut built, signals, opts.settle, stop) {
                        Some(r) => {
                            if tx.send((i, r)).is_err() {
                                break;
                            }
                        }
                        None => {
                            stopped.store(true, Ordering::Relaxed);
                            break;
                        }
                    }
                }
            });
        }
        drop(tx);
        for (i, r) in rx {
            on_row(i, r);
        }
    });
    Ok(if stopped.load(Ordering::Relaxed) {
        Ended::Stopped
    } else {
        Ended::Complete
    })
}

/// The row of a point whose graph fails its checks.
fn invalid(index: usize, point: Vec<String>, e: &LoadError) -> SweepRow {
    let reason = e
        .problems
        .iter()
        .map(|p| p.message.clone())
        .collect::<Vec<_>>()
        .join("; ");
    SweepRow {
        index,
        point,
        outcome: Outcome::Invalid(reason),
        metrics: None,
    }
}

/// Sets the values of point `i` on `built` (the base graph, built once):
/// whether every one was taken ([`Simulation::set_each`]; not when a value is
/// invalid, changes the structure, or is no block parameter, such as a
/// rate: that point is then built from its graph, as before).
fn set_point(grid: &Grid, i: usize, built: &mut Simulation) -> bool {
    built.set_each(&grid.settings(i)).is_ok()
}

/// The row of one run (None: stopped by `stop`), on `built` when the
/// point's values can be set on it, else on the point's graph built anew.
fn row(
    grid: &Grid,
    i: usize,
    base: &Graph,
    built: &mut Option<Simulation>,
    signals: &MetricSignals,
    settle: f64,
    stop: &(dyn Fn() -> bool + Sync),
) -> Option<SweepRow> {
    let point: Vec<String> = grid.point(i).into_iter().map(String::from).collect();
    let mut anew;
    let fast = built.as_mut().is_some_and(|sim| set_point(grid, i, sim));
    let sim = match built {
        Some(sim) if fast => sim,
        _ => {
            let g = match grid.apply(base, i) {
                Ok(g) => g,
                Err(e) => return Some(invalid(i, point, &e)),
            };
            anew = match g.build() {
                Ok(s) => s,
                Err(e) => return Some(invalid(i, point, &e)),
            };
            &mut anew
        }
    };
    let mut result = Ok(());
    while sim.cycle() < sim.cycles() {
        if sim.cycle() % 64 == 0 && stop() {
            return None;
        }
        if let Err(f) = sim.step() {
            result = Err(f);
            break;
        }
    }
    let outcome = match result {
        Ok(()) => Outcome::Finished,
        Err(f) => Outcome::Stopped {
            cycle: f.cycle,
            time: round_time(f.time),
            reason: format!("block `{}` ({}): {}", f.block, f.block_type, f.message),
        },
    };
    Some(SweepRow {
        index: i,
        point,
        outcome,
        metrics: Some(signals.compute(sim.log(), settle)),
    })
}
