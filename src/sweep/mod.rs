//! Parameter sweeps: a grid of overrides ([`Grid`], [`Axis`]) run in
//! parallel ([`run`]), one row of metrics per run ([`MetricsSpec`],
//! [`Metrics`]) in `sweep.csv` ([`SweepTable`]), shards and their merge
//! ([`Shard`], [`SweepTable::merge`]), stability maps ([`render_map`]), and
//! the check of grid points before the first run ([`check_points`]).

mod grid;
mod journal;
mod map;
mod metrics;
mod precheck;
mod row;
mod run;
mod scale;
mod squares;
mod table;
mod tap;
mod ticks;

pub use crate::run::manifest::fingerprint;
pub use grid::{Axis, Grid, GridError, ListProblem, RangeProblem, Shard, Values, format_number};
pub use journal::{Journal, JournalError, journal_path};
pub use map::{MapError, MapSpec, map_title, render_map};
pub use metrics::{
    METRIC_NAMES, MetricSignals, Metrics, MetricsSpec, UnknownMetricSignal, metric_label,
    metrics_of,
};
pub use precheck::{
    AXIS_SAMPLE, Checked, EXHAUSTIVE_POINTS, InvalidPoint, check_points, points_to_check,
};
pub use row::{Outcome, Status, SweepRow};
#[cfg(feature = "cli")]
pub use run::run;
pub use run::{Ended, SweepOptions, header, metric_signals, run_points, run_table, shard_len};
pub use scale::{ColourScale, LogScaleError, ScaleKind, number};
pub use squares::Squares;
pub use table::{SweepTable, TableError, complete_prefix, push_record};
pub use tap::{MetricsTap, TapHandle, Tapped, summary_metrics};
pub use ticks::axis_ticks;
