//! The colour scale of a stability map ([`ColourScale`]): how a metric's
//! value becomes a colour (linear, logarithmic, or by its percentile rank
//! among the map's values), and the labelled ticks of its colour bar.

use std::fmt;

/// How the values of a map are spread over the colours (`--scale`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum ScaleKind {
    /// Linear from the smallest to the largest value.
    Linear,
    /// Logarithmic from the smallest to the largest value (every value > 0).
    Log,
    /// By rank: a value's colour is its percentile among the map's values
    /// (interpolated between neighbours, ties share a colour), so that each
    /// distinct level gets its own colour and an unstable column does not
    /// take the whole scale; the colour bar is labelled with the values at
    /// the 0th, 20th, ..., 100th percentiles.
    #[default]
    Percentile,
}

impl fmt::Display for ScaleKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ScaleKind::Linear => "linear",
            ScaleKind::Log => "log",
            ScaleKind::Percentile => "percentile",
        })
    }
}

/// A log scale asked for values that are not all positive.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--scale log: {metric} has a value <= 0 ({min}); use --scale linear or --scale percentile")]
pub struct LogScaleError {
    /// The metric mapped.
    pub metric: String,
    /// Its smallest value.
    pub min: f64,
}

/// A colour scale: value to a fraction 0..=1 of the colour range, and back.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourScale {
    kind: ScaleKind,
    lo: f64,
    hi: f64,
    /// The finite values, sorted (for the percentile scale).
    sorted: Vec<f64>,
}

/// The `p`-th percentile (0..=100) of sorted values, interpolated linearly.
fn percentile(sorted: &[f64], p: f64) -> f64 {
    let pos = p / 100.0 * (sorted.len() - 1) as f64;
    let i = pos.floor() as usize;
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] + (sorted[j] - sorted[i]) * (pos - i as f64)
}

/// The rank of `v` among sorted values as a fraction 0..=1: the mean rank
/// of its equals, interpolated between its neighbours otherwise.
fn rank(sorted: &[f64], v: f64) -> f64 {
    let n = sorted.len();
    let below = sorted.partition_point(|x| *x < v);
    let upto = sorted.partition_point(|x| *x <= v);
    let r = if upto > below {
        (below + upto - 1) as f64 / 2.0
    } else if below == 0 {
        0.0
    } else if below == n {
        (n - 1) as f64
    } else {
        let (a, b) = (sorted[below - 1], sorted[below]);
        (below - 1) as f64 + (v - a) / (b - a)
    };
    r / (n - 1) as f64
}

impl ColourScale {
    /// The scale of `kind` for the finite `values` of `metric`.
    pub fn new(kind: ScaleKind, values: &[f64], metric: &str) -> Result<Self, LogScaleError> {
        let mut sorted: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        sorted.sort_by(f64::total_cmp);
        let (min, max) = match (sorted.first(), sorted.last()) {
            (Some(&a), Some(&b)) => (a, b),
            _ => (0.0, 1.0),
        };
        if kind == ScaleKind::Log && min <= 0.0 && !sorted.is_empty() {
            return Err(LogScaleError {
                metric: metric.to_string(),
                min,
            });
        }
        // one value or none (every run stopped): a linear scale around it
        let kind = if sorted.is_empty()
            || (kind == ScaleKind::Percentile && !(sorted.len() >= 2 && max > min))
        {
            ScaleKind::Linear
        } else {
            kind
        };
        let (lo, hi) = if max > min {
            (min, max)
        } else if kind == ScaleKind::Log {
            (min / 2.0, max * 2.0)
        } else {
            (min - 0.5, max + 0.5)
        };
        Ok(ColourScale {
            kind,
            lo,
            hi,
            sorted,
        })
    }

    /// Where `v` falls on the colour range, clamped to 0..=1.
    pub fn frac(&self, v: f64) -> f64 {
        let f = match self.kind {
            ScaleKind::Log => (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln()),
            ScaleKind::Linear => (v - self.lo) / (self.hi - self.lo),
            ScaleKind::Percentile => rank(&self.sorted, v),
        };
        f.clamp(0.0, 1.0)
    }

    /// The value at the fraction `f` of the colour range.
    pub fn value(&self, f: f64) -> f64 {
        match self.kind {
            ScaleKind::Log => (self.lo.ln() + f * (self.hi.ln() - self.lo.ln())).exp(),
            ScaleKind::Linear => self.lo + f * (self.hi - self.lo),
            ScaleKind::Percentile => percentile(&self.sorted, 100.0 * f),
        }
    }

    /// The colour bar's ticks: six, evenly spaced along the bar (`k/5`),
    /// each labelled with its value to 3 significant digits.
    pub fn ticks(&self) -> Vec<(f64, String)> {
        (0..=5)
            .map(|k| {
                let f = k as f64 / 5.0;
                (f, number(self.value(f)))
            })
            .collect()
    }
}

/// A number to 3 significant digits: `0.0123`, `4.56`, `1.2e-5`, `3.4e6`.
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let e = v.abs().log10().floor() as i32;
    if (-3..4).contains(&e) {
        let digits = (2 - e).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.2e}");
        let (m, x) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        format!("{m}e{x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_colours_by_rank_so_an_outlier_takes_one_step() {
        // 19 values 1..=19 and one unstable outlier 1000
        let mut v: Vec<f64> = (1..=19).map(f64::from).collect();
        v.push(1000.0);
        let p = ColourScale::new(ScaleKind::Percentile, &v, "rms_error").unwrap();
        assert_eq!(p.frac(1.0), 0.0);
        assert_eq!(p.frac(1000.0), 1.0);
        // 10 is the 10th of 20 values: rank 9 of 0..19
        assert!((p.frac(10.0) - 9.0 / 19.0).abs() < 1e-12);
        // 19 is the second highest, whatever the outlier
        assert!((p.frac(19.0) - 18.0 / 19.0).abs() < 1e-12);
        // between two values: interpolated; ties share the mean rank
        assert!((p.frac(10.5) - 9.5 / 19.0).abs() < 1e-12);
        let t = ColourScale::new(ScaleKind::Percentile, &[1.0, 2.0, 2.0, 3.0], "x").unwrap();
        assert!((t.frac(2.0) - 0.5).abs() < 1e-12);
        // the linear scale gives the outlier the whole range: 19 is near the bottom
        let l = ColourScale::new(ScaleKind::Linear, &v, "rms_error").unwrap();
        assert_eq!((l.lo, l.hi), (1.0, 1000.0));
        assert!(l.frac(19.0) < 0.02);
        assert!((l.frac(500.5) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn log_scale_is_geometric_and_refuses_non_positive_values() {
        let s = ColourScale::new(ScaleKind::Log, &[1e-4, 1e-3, 1e-2], "rms_error").unwrap();
        assert!((s.frac(1e-3) - 0.5).abs() < 1e-12);
        assert!((s.value(0.5) - 1e-3).abs() < 1e-15);
        let e = ColourScale::new(ScaleKind::Log, &[0.0, 1.0], "max_force").unwrap_err();
        assert_eq!(
            e.to_string(),
            "--scale log: max_force has a value <= 0 (0); use --scale linear or --scale percentile"
        );
    }

    #[test]
    fn the_colour_bar_has_six_labelled_ticks() {
        let s = ColourScale::new(ScaleKind::Linear, &[0.0, 0.01], "rms_error").unwrap();
        let t: Vec<String> = s.ticks().into_iter().map(|(_, l)| l).collect();
        assert_eq!(t, ["0", "0.002", "0.004", "0.006", "0.008", "0.01"]);
        // percentile: the values at the 0th, 20th, ... 100th percentiles
        let v: Vec<f64> = (0..=10).map(|k| f64::from(k * k)).collect();
        let p = ColourScale::new(ScaleKind::Percentile, &v, "rms_error").unwrap();
        let t: Vec<String> = p.ticks().into_iter().map(|(_, l)| l).collect();
        assert_eq!(t, ["0", "4", "16", "36", "64", "100"]);
    }

    #[test]
    fn a_single_value_gets_a_range_around_it() {
        let s = ColourScale::new(ScaleKind::Percentile, &[2.0], "rms_error").unwrap();
        assert_eq!((s.lo, s.hi), (1.5, 2.5));
        assert_eq!(s.frac(2.0), 0.5);
        let same = ColourScale::new(ScaleKind::Percentile, &[2.0, 2.0], "rms_error").unwrap();
        assert_eq!(same.frac(2.0), 0.5);
        assert_eq!(same.ticks()[5].1, "2.5");
    }

    #[test]
    fn no_value_at_all_still_gives_a_scale_and_ticks() {
        // every run stopped: nothing to colour, but the colour bar is drawn
        for kind in [ScaleKind::Percentile, ScaleKind::Linear, ScaleKind::Log] {
            let s = ColourScale::new(kind, &[], "rms_error").unwrap();
            assert_eq!(s.ticks().len(), 6);
            assert_eq!(s.ticks()[5].1, "1");
        }
    }

    #[test]
    fn numbers_have_three_significant_digits() {
        assert_eq!(number(0.004294), "0.00429");
        assert_eq!(number(1.0), "1");
        assert_eq!(number(13.456), "13.5");
        assert_eq!(number(1.23e-5), "1.23e-5");
        assert_eq!(number(2.0e6), "2e6");
        assert_eq!(number(-0.5), "-0.5");
    }
}
