//! Running a sweep: one [`Simulation`](crate::engine::Simulation) per grid
//! point, in parallel with rayon, recording only the metric signals; one row
//! per run, sorted by grid index, so that the table does not depend on the
//! number of threads or the order in which runs finish.

use super::grid::{Grid, Shard};
use super::metrics::{METRIC_NAMES, MetricSignals, MetricsSpec};
use super::table::SweepTable;
use crate::engine::{Graph, LoadError, round_time, write_number};
use indicatif::{ParallelProgressIterator, ProgressBar};
use rayon::prelude::*;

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
    MetricSignals::resolve(&spec, columns, strict)
        .map_err(|m| LoadError::single(graph.source.at_line(graph.source.field_line("metrics"), m)))
}

/// Runs the grid points of `grid` (those of `opts.shard`) on `graph`, in
/// the current rayon pool, ticking `progress` once per finished run.
///
/// Invalid overrides (unknown parameter, value of the wrong type) are
/// errors before anything runs; a point whose graph fails its checks gets
/// the status `invalid`; a run-time fault gives `stopped`, with its cycle,
/// time and reason, and metrics over the cycles recorded before it.
pub fn run(
    graph: &Graph,
    grid: &Grid,
    opts: &SweepOptions,
    progress: &ProgressBar,
) -> Result<SweepTable, LoadError> {
    let signals = metric_signals(graph)?;
    let indices: Vec<usize> = (0..grid.len())
        .filter(|&i| opts.shard.is_none_or(|s| s.contains(i)))
        .collect();
    let mut graphs = Vec::with_capacity(indices.len());
    for &i in &indices {
        // the first point whose overrides fail stops the sweep before any run
        let mut g = grid.apply(graph, i)?;
        g.log = Some(signals.record.clone());
        graphs.push((i, g));
    }
    progress.set_length(graphs.len() as u64);
    let mut rows: Vec<(usize, Vec<String>)> = graphs
        .into_par_iter()
        .progress_with(progress.clone())
        .map(|(i, g)| (i, row(grid, i, &g, &signals, opts.settle)))
        .collect();
    rows.sort_by_key(|r| r.0);
    Ok(SweepTable {
        header: header(grid),
        rows: rows.into_iter().map(|r| r.1).collect(),
    })
}

fn number(v: Option<f64>) -> String {
    let mut s = String::new();
    if let Some(v) = v {
        write_number(&mut s, v);
    }
    s
}

/// The row of one run.
fn row(grid: &Grid, i: usize, g: &Graph, signals: &MetricSignals, settle: f64) -> Vec<String> {
    let mut r = vec![i.to_string()];
    r.extend(grid.point(i).into_iter().map(String::from));
    let mut sim = match g.build() {
        Ok(s) => s,
        Err(e) => {
            let reason = e
                .problems
                .iter()
                .map(|p| p.message.clone())
                .collect::<Vec<_>>()
                .join("; ");
            r.extend(["invalid".into(), String::new(), String::new(), reason]);
            r.extend(METRIC_NAMES.map(|_| String::new()));
            return r;
        }
    };
    match sim.run() {
        Ok(()) => r.extend(["ok", "", "", ""].map(String::from)),
        Err(f) => r.extend([
            "stopped".into(),
            f.cycle.to_string(),
            number(Some(round_time(f.time))),
            format!("block `{}` ({}): {}", f.block, f.block_type, f.message),
        ]),
    }
    let m = signals.compute(sim.log(), settle);
    r.extend(m.values().map(number));
    r
}
