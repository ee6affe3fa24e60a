//! Recording the signals of a run: the [`Recorder`] interface, the
//! in-memory [`SignalLog`] (tests, examples, sweeps) and the CSV form of
//! both (docs/SPECIFICATION.md §8). [`StreamLog`](crate::engine::record::stream::StreamLog) writes the same CSV to
//! disk as the run goes.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

/// Where a [`Simulation`](crate::engine::run::simulation::Simulation) puts the recorded row of each
/// cycle: in memory ([`SignalLog`], the default) or streamed to a CSV file
/// ([`StreamLog`](crate::engine::record::stream::StreamLog)).
///
/// `record` is called once per cycle in the cycle loop and must not
/// allocate in steady state.
pub trait Recorder: std::fmt::Debug + Send {
    /// The column names, without `t`.
    fn columns(&self) -> &[String];
    /// Records one cycle: time `t` and the `ranges` of the signal buffer
    /// `signals`, in order.
    fn record(&mut self, t: f64, signals: &[f64], ranges: &[(usize, usize)]);
    /// Forgets every row (a [`Simulation::reset`](crate::engine::run::simulation::Simulation::reset)).
    fn clear(&mut self);
    /// Number of rows recorded.
    fn rows(&self) -> usize;
    /// Completes the record (a file: writes what is buffered and moves it
    /// to its final name). Nothing to do in memory.
    fn finish(&mut self) -> std::io::Result<()> {
        Ok(())
    }
    /// The rows in memory, if this recorder keeps them.
    fn memory(&self) -> Option<&SignalLog> {
        None
    }
    /// Moves the rows in memory out (leaving no rows), if this recorder
    /// keeps them: the log of a finished run without a copy.
    fn take_memory(&mut self) -> Option<SignalLog> {
        None
    }
    /// A recorder for a copy of the simulation. A recorder that cannot be
    /// copied (a file) gives an in-memory [`SignalLog`] with its columns.
    fn clone_box(&self) -> Box<dyn Recorder>;
}

impl Clone for Box<dyn Recorder> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

impl Recorder for SignalLog {
    fn columns(&self) -> &[String] {
        &self.columns
    }
    #[inline]
    fn record(&mut self, t: f64, signals: &[f64], ranges: &[(usize, usize)]) {
        self.push_row(t, signals, ranges);
    }
    fn clear(&mut self) {
        self.data.clear();
    }
    fn rows(&self) -> usize {
        SignalLog::rows(self)
    }
    fn memory(&self) -> Option<&SignalLog> {
        Some(self)
    }
    fn take_memory(&mut self) -> Option<SignalLog> {
        let columns = self.columns.clone();
        Some(std::mem::replace(
            self,
            SignalLog::with_capacity(columns, 0),
        ))
    }
    fn clone_box(&self) -> Box<dyn Recorder> {
        Box::new(self.clone())
    }
}

/// The empty log (no columns, no rows).
pub(crate) static EMPTY_LOG: SignalLog = SignalLog {
    columns: Vec::new(),
    data: Vec::new(),
};

/// Recorded signals: a time column `t` and one column per component of
/// each recorded output, named `block.port[i]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SignalLog {
    columns: Vec<String>,
    /// Row-major values; each row is `t` then the columns.
    data: Vec<f64>,
}

impl SignalLog {
    /// An empty log with room for `rows` rows (no allocation while they fit).
    pub fn with_capacity(columns: Vec<String>, rows: usize) -> Self {
        let width = columns.len() + 1;
        SignalLog {
            columns,
            data: Vec::with_capacity(rows.saturating_mul(width).min(1 << 26)),
        }
    }

    /// The column names, without `t`.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of recorded rows (cycles).
    pub fn rows(&self) -> usize {
        self.data.len() / (self.columns.len() + 1)
    }

    /// Removes every row.
    pub fn clear(&mut self) {
        self.data.clear();
    }

    /// Appends one row: `t`, then the `ranges` of `signals` in order.
    #[inline]
    pub fn push_row(&mut self, t: f64, signals: &[f64], ranges: &[(usize, usize)]) {
        self.data.push(t);
        for &(a, e) in ranges {
            self.data.extend_from_slice(&signals[a..e]);
        }
    }

    /// The time column.
    pub fn time(&self) -> Vec<f64> {
        self.data
            .chunks_exact(self.columns.len() + 1)
            .map(|r| r[0])
            .collect()
    }

    /// The values of column `name` (`block.port[i]`), one per row.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)? + 1;
        Some(
            self.data
                .chunks_exact(self.columns.len() + 1)
                .map(|r| r[i])
                .collect(),
        )
    }

    /// Every row, one after the other: `t` followed by every column (row
    /// major, [`SignalLog::rows`] rows of `columns().len() + 1` values).
    pub fn values(&self) -> &[f64] {
        &self.data
    }

    /// Row `r`: `t` followed by every column.
    pub fn row(&self, r: usize) -> &[f64] {
        let w = self.columns.len() + 1;
        &self.data[r * w..(r + 1) * w]
    }

    /// The log as CSV text: header `t,block.port[i],...`, one row per cycle.
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(self.data.len() * 12 + 64);
        csv_header(&mut s, &self.columns);
        for r in 0..self.rows() {
            csv_row(&mut s, self.row(r).iter().copied());
        }
        s
    }

    /// Writes the CSV to `path` atomically: into a temporary file beside it,
    /// then renamed, so an interrupted write never leaves a truncated file
    /// under the final name.
    pub fn write_csv(&self, path: &Path) -> std::io::Result<()> {
        write_atomically(path, self.to_csv().as_bytes())
    }
}

/// Appends the CSV header line `t,column,...` to `s`.
pub(crate) fn csv_header(s: &mut String, columns: &[String]) {
    s.push('t');
    for c in columns {
        s.push(',');
        s.push_str(c);
    }
    s.push('\n');
}

/// Appends one CSV row of `values` to `s`.
#[inline]
pub(crate) fn csv_row(s: &mut String, values: impl Iterator<Item = f64>) {
    for (i, v) in values.enumerate() {
        if i > 0 {
            s.push(',');
        }
        write_number(s, v);
    }
    s.push('\n');
}

/// Shortest text that reads back to the same `f64`; plain notation for
/// moderate magnitudes, exponent notation otherwise. A value that is not
/// finite writes nothing (an empty CSV field, as for a value that is
/// absent), never a `NaN` or `inf` token: the engine never records one (a
/// run stops at its first non-finite output, before recording that cycle),
/// so only a [`Recorder`] fed by hand can meet one.
pub fn write_number(s: &mut String, v: f64) {
    if !v.is_finite() {
        return;
    }
    let a = v.abs();
    if v == 0.0 || (1e-4..1e15).contains(&a) {
        let _ = write!(s, "{v}");
    } else {
        let _ = write!(s, "{v:e}");
    }
}

/// Writes `bytes` to `path` through a temporary file and a rename.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    let file = path
        .file_name()
        .ok_or_else(|| std::io::Error::other("the output path names no file"))?;
    let tmp_name = format!(".{}.tmp-{}", file.to_string_lossy(), std::process::id());
    let tmp = match dir {
        Some(d) => d.join(tmp_name),
        None => Path::new(&tmp_name).to_path_buf(),
    };
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_that_is_not_finite_is_an_empty_field_never_a_token() {
        let mut s = String::new();
        for v in [1.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e-20] {
            write_number(&mut s, v);
            s.push(',');
        }
        assert_eq!(s, "1.5,,,,1e-20,");
        // a log fed by hand (the engine never records such a value)
        let mut log = SignalLog::with_capacity(vec!["a".into(), "b".into()], 2);
        log.push_row(0.0, &[f64::NAN, 2.0], &[(0, 2)]);
        log.push_row(0.001, &[3.0, f64::INFINITY], &[(0, 2)]);
        assert_eq!(log.to_csv(), "t,a,b\n0,,2\n0.001,3,\n");
    }
}
