//! [`SignalLog`]: the recorded signals of a run, one column per component,
//! and their CSV form (SPEC §8), written atomically.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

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

    #[inline]
    pub(crate) fn push_row(&mut self, t: f64, signals: &[f64], ranges: &[(usize, usize)]) {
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

    /// Row `r`: `t` followed by every column.
    pub fn row(&self, r: usize) -> &[f64] {
        let w = self.columns.len() + 1;
        &self.data[r * w..(r + 1) * w]
    }

    /// The log as CSV text: header `t,block.port[i],...`, one row per cycle.
    pub fn to_csv(&self) -> String {
        let mut s = String::with_capacity(self.data.len() * 12 + 64);
        s.push('t');
        for c in &self.columns {
            s.push(',');
            s.push_str(c);
        }
        s.push('\n');
        for r in 0..self.rows() {
            for (i, v) in self.row(r).iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                write_number(&mut s, *v);
            }
            s.push('\n');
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

/// Shortest text that reads back to the same `f64`; plain notation for
/// moderate magnitudes, exponent notation otherwise.
pub fn write_number(s: &mut String, v: f64) {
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
