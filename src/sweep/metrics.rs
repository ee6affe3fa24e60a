//! The `metrics` section of a graph file ([`MetricsSpec`]): which recorded
//! signals are the tracking error, the control force and the rotation angle,
//! and the numbers a sweep computes from them ([`Metrics`]).

use super::squares::Squares;
use crate::engine::SignalLog;
use crate::plot::matching_columns;
use serde::{Deserialize, Serialize};

/// Which signals the sweep metrics are computed from. Each entry is a column
/// `"block.port[i]"` or a whole output `"block.port"`.
///
/// ```ron
/// metrics: (
///     error: ["tracking_error.y"],      // nominal minus realised motion
///     force: ["deformation.deformed"],  // the applied control force
///     angle: "deformation.angle",       // the adaptive rotation angle
/// ),
/// ```
///
/// Without the section, the defaults are the docs/SPECIFICATION.md §8 names
/// `tracking_error.y`, `deformation.deformed` and `deformation.angle`, each
/// used only if the graph has it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsSpec {
    /// The tracking error signals (RMS and maximum over all their columns).
    #[serde(default)]
    pub error: Vec<String>,
    /// The control force signals (maximum absolute value).
    #[serde(default)]
    pub force: Vec<String>,
    /// The rotation angle (its final value; the first column if several).
    #[serde(default)]
    pub angle: Option<String>,
}

impl Default for MetricsSpec {
    fn default() -> Self {
        MetricsSpec {
            error: vec!["tracking_error.y".into()],
            force: vec!["deformation.deformed".into()],
            angle: Some("deformation.angle".into()),
        }
    }
}

/// The names of the metric columns of `sweep.csv`, in order.
pub const METRIC_NAMES: [&str; 5] = [
    "rms_error",
    "max_error",
    "max_force",
    "max_force_settled",
    "final_angle",
];

/// What a metric of [`METRIC_NAMES`] measures and its unit, for the title
/// and the colour bar of a map: `("RMS tracking error", "m or rad")`. The
/// unit is that of the graph's signals (a coordinate is in m or rad, a force
/// in N or N m); `None` for a name that is no metric.
pub fn metric_label(name: &str) -> Option<(&'static str, &'static str)> {
    Some(match name {
        "rms_error" => ("RMS tracking error", "m or rad"),
        "max_error" => ("max tracking error", "m or rad"),
        "max_force" => ("max |force|", "N or N m"),
        "max_force_settled" => ("max |force| after settling", "N or N m"),
        "final_angle" => ("final rotation angle", "rad"),
        _ => return None,
    })
}

/// The metrics of one run; `None` where there is nothing to measure (no
/// such signal, or no recorded cycle after the settling time).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Metrics {
    /// RMS of the tracking error over all its columns, for `t >= settle`.
    pub rms_error: Option<f64>,
    /// Maximum absolute tracking error for `t >= settle`.
    pub max_error: Option<f64>,
    /// Maximum absolute control force over the whole run.
    pub max_force: Option<f64>,
    /// Maximum absolute control force for `t >= settle`.
    pub max_force_settled: Option<f64>,
    /// The rotation angle at the last recorded cycle.
    pub final_angle: Option<f64>,
}

impl Metrics {
    /// The values in the order of [`METRIC_NAMES`].
    pub fn values(&self) -> [Option<f64>; 5] {
        [
            self.rms_error,
            self.max_error,
            self.max_force,
            self.max_force_settled,
            self.final_angle,
        ]
    }
}

/// A [`MetricsSpec`] resolved against a graph's signals: what to record and
/// which columns of the recorded log to read.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricSignals {
    /// The signals to record (for the graph's `log`).
    pub record: Vec<String>,
    error: Vec<String>,
    force: Vec<String>,
    angle: Option<String>,
}

/// A signal of a graph's `metrics` section that the graph cannot record.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("metrics: unknown {what} signal `{signal}`; the graph's columns are: {}", columns.join(", "))]
pub struct UnknownMetricSignal {
    /// Which metric's list names it: `error`, `force` or `angle`.
    pub what: &'static str,
    /// The signal as written.
    pub signal: String,
    /// Every column the graph can record.
    pub columns: Vec<String>,
}

impl MetricSignals {
    /// Resolves `spec` against `columns` (every column the graph can
    /// record). With `strict`, an unknown signal is an error; otherwise it is
    /// left out (for the defaults).
    pub fn resolve(
        spec: &MetricsSpec,
        columns: &[String],
        strict: bool,
    ) -> Result<Self, UnknownMetricSignal> {
        let mut record = Vec::new();
        let mut pick = |what: &'static str, list: &[String]| {
            let mut out = Vec::new();
            for s in list {
                let found = matching_columns(s, columns);
                if found.is_empty() {
                    if strict {
                        return Err(UnknownMetricSignal {
                            what,
                            signal: s.clone(),
                            columns: columns.to_vec(),
                        });
                    }
                    continue;
                }
                record.push(s.clone());
                out.extend(found.into_iter().map(|c| columns[c].clone()));
            }
            Ok::<_, UnknownMetricSignal>(out)
        };
        let error = pick("error", &spec.error)?;
        let force = pick("force", &spec.force)?;
        let angle = pick("angle", spec.angle.as_slice())?;
        Ok(MetricSignals {
            record,
            error,
            force,
            angle: angle.into_iter().next(),
        })
    }

    /// The tracking error's columns.
    pub fn error_columns(&self) -> &[String] {
        &self.error
    }

    /// The control force's columns.
    pub fn force_columns(&self) -> &[String] {
        &self.force
    }

    /// The metrics of a (complete or stopped) run's log.
    pub fn compute(&self, log: &SignalLog, settle: f64) -> Metrics {
        let t = log.time();
        let first = t
            .iter()
            .position(|&x| x >= settle - 1e-9)
            .unwrap_or(t.len());
        let cols = |names: &[String]| -> Vec<Vec<f64>> {
            names.iter().filter_map(|n| log.column(n)).collect()
        };
        let errors = cols(&self.error);
        let forces = cols(&self.force);
        let settled = |c: &Vec<Vec<f64>>| -> Vec<f64> {
            c.iter().flat_map(|v| v[first..].iter().copied()).collect()
        };
        let e = settled(&errors);
        let max_abs = |v: &[f64]| v.iter().map(|x| x.abs()).reduce(f64::max);
        let mut squares = Squares::default();
        e.iter().for_each(|&x| squares.add(x));
        let all_forces: Vec<f64> = forces.iter().flatten().copied().collect();
        Metrics {
            rms_error: squares.rms(),
            max_error: max_abs(&e),
            max_force: max_abs(&all_forces),
            max_force_settled: max_abs(&settled(&forces)),
            final_angle: self
                .angle
                .as_ref()
                .and_then(|a| log.column(a))
                .and_then(|v| v.last().copied()),
        }
    }
}

/// The `metrics` section of `graph`, if it has one.
pub fn metrics_of(
    graph: &crate::engine::Graph,
) -> Result<Option<MetricsSpec>, crate::engine::LoadError> {
    crate::engine::parse_section(graph, "metrics")
}
