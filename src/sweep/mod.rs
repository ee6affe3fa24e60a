//! Parameter sweeps: a grid of overrides ([`Grid`], [`Axis`]) run in
//! parallel ([`run`]), one row of metrics per run ([`MetricsSpec`],
//! [`Metrics`]) in `sweep.csv` ([`SweepTable`]), shards and their merge
//! ([`Shard`], [`SweepTable::merge`]), and stability maps ([`render_map`]).

mod grid;
mod map;
mod metrics;
mod run;
mod table;

pub use grid::{Axis, Grid, Shard, format_number};
pub use map::{MapSpec, render_map};
pub use metrics::{METRIC_NAMES, MetricSignals, Metrics, MetricsSpec, metrics_of};
pub use run::{SweepOptions, header, metric_signals, run};
pub use table::SweepTable;
