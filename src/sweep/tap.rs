//! The tracking error and control force of a run, measured while it
//! records ([`MetricsTap`]): the metrics of the one-line summary of
//! `fpiac run`, the same numbers as a sweep's row of the same run
//! ([`MetricSignals::compute`](super::MetricSignals::compute)) without
//! keeping the log in memory.

use super::{MetricSignals, Squares, metrics_of};
use crate::engine::{Graph, Recorder, SignalLog};
use std::sync::{Arc, Mutex, PoisonError};

/// What a [`MetricsTap`] has measured so far.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tapped {
    /// The squared tracking errors over their columns, for `t >= settle`.
    pub squares: Squares,
    /// The largest absolute tracking error for `t >= settle`.
    pub max_error: f64,
    /// The largest absolute control force over the whole run.
    pub max_force: f64,
    /// Whether the run records a tracking error signal.
    pub has_error: bool,
    /// Whether the run records a control force signal.
    pub has_force: bool,
}

impl Tapped {
    /// The RMS of the tracking error, if any value was measured.
    pub fn rms_error(&self) -> Option<f64> {
        self.squares.rms()
    }
}

/// The handle that reads what a [`MetricsTap`] has measured.
pub type TapHandle = Arc<Mutex<Tapped>>;

/// A recorder that passes every row to another one (the CSV stream, or
/// the log in memory) and measures the tracking error (its RMS and
/// maximum for `t >= settle`) and the largest control force (over the
/// whole run) of the graph's `metrics` section (or its defaults, see
/// [`MetricsSpec`](super::MetricsSpec)) on the way. Does not allocate while it records.
#[derive(Debug)]
pub struct MetricsTap {
    inner: Box<dyn Recorder>,
    settle: f64,
    /// Column indices (without `t`) of the error and force columns.
    error: Vec<usize>,
    force: Vec<usize>,
    /// Their positions in the signal buffer, found at the first row.
    error_at: Vec<usize>,
    force_at: Vec<usize>,
    located: bool,
    tapped: TapHandle,
}

/// The columns of `columns` that the graph's metrics name (its `metrics`
/// section, or the defaults), as indices: `(error, force)`. Signals the
/// run does not record are left out.
fn metric_columns(graph: &Graph, columns: &[String]) -> (Vec<usize>, Vec<usize>) {
    let spec = metrics_of(graph).ok().flatten().unwrap_or_default();
    let Ok(signals) = MetricSignals::resolve(&spec, columns, false) else {
        return (Vec::new(), Vec::new());
    };
    let index = |names: &[String]| -> Vec<usize> {
        names
            .iter()
            .filter_map(|n| columns.iter().position(|c| c == n))
            .collect()
    };
    (
        index(signals.error_columns()),
        index(signals.force_columns()),
    )
}

impl MetricsTap {
    /// A tap in front of `inner` for the metrics of `graph`, the tracking
    /// error counted from `settle` (s); `None` when the recorded columns
    /// hold none of the metrics' signals. The handle reads what it has
    /// measured.
    pub fn new(
        inner: Box<dyn Recorder>,
        graph: &Graph,
        settle: f64,
    ) -> Result<(Self, TapHandle), Box<dyn Recorder>> {
        let (error, force) = metric_columns(graph, inner.columns());
        if error.is_empty() && force.is_empty() {
            return Err(inner);
        }
        let tapped = Arc::new(Mutex::new(Tapped {
            has_error: !error.is_empty(),
            has_force: !force.is_empty(),
            ..Tapped::default()
        }));
        let tap = MetricsTap {
            inner,
            settle,
            error_at: vec![0; error.len()],
            force_at: vec![0; force.len()],
            error,
            force,
            located: false,
            tapped: Arc::clone(&tapped),
        };
        Ok((tap, tapped))
    }

    /// The positions in the signal buffer of the columns `columns`, given
    /// the buffer's `ranges` (one per recorded signal, in the order of the
    /// columns).
    fn locate(columns: &[usize], ranges: &[(usize, usize)], at: &mut [usize]) {
        for (&c, at) in columns.iter().zip(at.iter_mut()) {
            let mut seen = 0;
            for &(a, b) in ranges {
                if c < seen + (b - a) {
                    *at = a + (c - seen);
                    break;
                }
                seen += b - a;
            }
        }
    }
}

impl Recorder for MetricsTap {
    fn columns(&self) -> &[String] {
        self.inner.columns()
    }

    #[inline]
    fn record(&mut self, t: f64, signals: &[f64], ranges: &[(usize, usize)]) {
        self.inner.record(t, signals, ranges);
        if !self.located {
            Self::locate(&self.error, ranges, &mut self.error_at);
            Self::locate(&self.force, ranges, &mut self.force_at);
            self.located = true;
        }
        let mut m = self.tapped.lock().unwrap_or_else(PoisonError::into_inner);
        for &i in &self.force_at {
            m.max_force = m.max_force.max(signals[i].abs());
        }
        if t >= self.settle - 1e-9 {
            for &i in &self.error_at {
                let e = signals[i];
                m.squares.add(e);
                m.max_error = m.max_error.max(e.abs());
            }
        }
    }

    fn clear(&mut self) {
        self.inner.clear();
        let mut m = self.tapped.lock().unwrap_or_else(PoisonError::into_inner);
        *m = Tapped {
            has_error: m.has_error,
            has_force: m.has_force,
            ..Tapped::default()
        };
    }

    fn rows(&self) -> usize {
        self.inner.rows()
    }

    fn finish(&mut self) -> std::io::Result<()> {
        self.inner.finish()
    }

    fn memory(&self) -> Option<&SignalLog> {
        self.inner.memory()
    }
    fn take_memory(&mut self) -> Option<SignalLog> {
        self.inner.take_memory()
    }

    fn clone_box(&self) -> Box<dyn Recorder> {
        self.inner.clone_box()
    }
}

/// The metrics part of a run's summary line: `; tracking error RMS
/// 1.771e-3, max 4.324e-3 for t >= 3 s; max force 71.4`, or empty when
/// nothing was measured.
pub fn summary_metrics(m: &Tapped, settle: f64) -> String {
    let mut s = String::new();
    if m.has_error
        && let Some(rms) = m.rms_error()
    {
        s.push_str(&format!(
            "; tracking error RMS {rms:.3e}, max {:.3e} for t >= {settle} s",
            m.max_error
        ));
    }
    if m.has_force {
        s.push_str(&format!("; max force {:.1}", m.max_force));
    }
    s
}
