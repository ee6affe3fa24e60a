//! Checking a sweep's grid points before the first run: each checked
//! point's overrides are applied and its graph built (every block's
//! `check_parameters`, the wiring and the dimensions), so that a grid that
//! leaves a parameter's valid range is refused before any work is done.
//!
//! The rule, so that a grid of 1e9 lazily enumerated points is checked in
//! bounded time:
//!
//! - a grid of at most [`EXHAUSTIVE_POINTS`] points (of the shard, if one
//!   is given) has every point checked;
//! - a larger grid has each axis checked on its own, every other axis at
//!   its first value: every value of a list axis, every value of a range
//!   axis of at most [`AXIS_SAMPLE`] values, and otherwise the two ends of
//!   the range and evenly spaced values between them ([`AXIS_SAMPLE`] in
//!   all); plus the grid's last point (every axis at its last value).
//!
//! A parameter whose valid values form an interval (`lambda_a` in
//! `[0, 1]`, `r_a > 0`) is therefore caught whenever a range axis leaves
//! the interval at one of its ends; what the sample of a large grid can
//! miss is a combination of values of several axes that is invalid only
//! together, or an isolated invalid value between two sampled ones. Such
//! points still get the status `invalid` in `sweep.csv` when they run.

use super::grid::{Grid, Shard, Values};
use super::run::shard_len;
use crate::engine::Graph;

/// A grid of at most this many points has every point checked.
pub const EXHAUSTIVE_POINTS: usize = 2048;
/// Values checked of one range axis of a large grid (both ends included).
pub const AXIS_SAMPLE: usize = 256;

/// An invalid grid point found by [`check_points`].
#[derive(Debug, Clone, PartialEq)]
pub struct InvalidPoint {
    /// Its grid index.
    pub index: usize,
    /// `NAME=VALUE` for each axis.
    pub values: Vec<String>,
    /// Why: the problems of its graph, joined by `; `.
    pub reason: String,
}

/// What [`check_points`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Checked {
    /// Points checked.
    pub checked: usize,
    /// Whether every point (of the shard) was checked.
    pub exhaustive: bool,
    /// The invalid ones, by grid index.
    pub invalid: Vec<InvalidPoint>,
}

/// The grid indices [`check_points`] checks, sorted, without repeats (see
/// the module's rule).
pub fn points_to_check(grid: &Grid, shard: Option<Shard>) -> (Vec<usize>, bool) {
    let len = grid.len();
    if len == 0 {
        return (Vec::new(), true);
    }
    if shard_len(len, shard) <= EXHAUSTIVE_POINTS {
        let all = (0..len).filter(|i| shard.is_none_or(|s| s.contains(*i)));
        return (all.collect(), true);
    }
    let mut out = vec![0, len - 1];
    for (k, a) in grid.axes.iter().enumerate() {
        let n = a.values.len();
        let values: Vec<usize> = match &a.values {
            Values::Range { .. } if n > AXIS_SAMPLE => (0..AXIS_SAMPLE)
                .map(|j| j * (n - 1) / (AXIS_SAMPLE - 1))
                .collect(),
            _ => (0..n).collect(),
        };
        out.extend(values.into_iter().map(|v| grid.index_of_value(k, v)));
    }
    out.sort_unstable();
    out.dedup();
    (out, false)
}

/// Builds the graph of each point [`points_to_check`] gives (`graph` with
/// the point's overrides), collecting those that fail.
///
/// An override that cannot be applied at all (unknown parameter, value of
/// the wrong type) is an error of the grid, not of a point:
/// [`Grid::check`] reports it before this is called.
pub fn check_points(graph: &Graph, grid: &Grid, shard: Option<Shard>) -> Checked {
    let (points, exhaustive) = points_to_check(grid, shard);
    let mut invalid = Vec::new();
    for &i in &points {
        let built = grid.apply(graph, i).and_then(|g| g.build().map(drop));
        if let Err(e) = built {
            let values = grid
                .axes
                .iter()
                .zip(grid.point(i))
                .map(|(a, v)| format!("{}={v}", a.name))
                .collect();
            let reason = e
                .problems
                .iter()
                .map(|p| p.message.clone())
                .collect::<Vec<_>>()
                .join("; ");
            invalid.push(InvalidPoint {
                index: i,
                values,
                reason,
            });
        }
    }
    Checked {
        checked: points.len(),
        exhaustive,
        invalid,
    }
}

/// Invalid points named in [`Checked::refusal`].
const SHOWN_INVALID: usize = 10;

impl Checked {
    /// The message of a sweep of `total` points refused for its invalid
    /// points: how many, the first few with their values and reason, and
    /// the help, which names the way to run them anyway (`allow`:
    /// `` `--allow-invalid` `` on the command line).
    pub fn refusal(&self, total: usize, allow: &str) -> String {
        let how = if self.exhaustive {
            format!(
                "{} of {} grid points are invalid",
                self.invalid.len(),
                self.checked
            )
        } else {
            format!(
                "{} of the {} grid points checked (a sample of {total}) are invalid",
                self.invalid.len(),
                self.checked
            )
        };
        let mut s = format!("{how}; nothing was run");
        for p in self.invalid.iter().take(SHOWN_INVALID) {
            s.push_str(&format!(
                "\n  point {} ({}): {}",
                p.index,
                p.values.join(", "),
                p.reason
            ));
        }
        if self.invalid.len() > SHOWN_INVALID {
            s.push_str(&format!(
                "\n  ... and {} more",
                self.invalid.len() - SHOWN_INVALID
            ));
        }
        s.push_str(&format!("\n  help: narrow the grid to valid values, or add {allow} to run them anyway (status `invalid` in sweep.csv)"));
        s
    }
}
