//! [`SweepTable`]: the rows of `sweep.csv` as text, its CSV form (RFC 4180
//! quoting) and the merge of shard outputs.

use super::metrics::METRIC_NAMES;
use std::collections::BTreeMap;

/// Why a text is not a `sweep.csv`, or tables do not merge. Each message
/// names the file (and the line where there is one).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TableError {
    /// A quote opened and never closed.
    #[error("{0}: unterminated quoted field")]
    Unterminated(String),
    /// No header.
    #[error("{0}: empty file (no header)")]
    Empty(String),
    /// A first column other than `index`.
    #[error("{0}: not a sweep.csv (the first column must be `index`)")]
    NotASweep(String),
    /// A row with another number of fields than the header.
    #[error("{file}:{line}: {fields} fields, the header has {header}")]
    Fields {
        /// The file.
        file: String,
        /// The row's line.
        line: usize,
        /// Its number of fields.
        fields: usize,
        /// The header's.
        header: usize,
    },
    /// A grid index that is not a whole number.
    #[error("{file}:{line}: bad index `{index}`")]
    Index {
        /// The file.
        file: String,
        /// The row's line.
        line: usize,
        /// The index as written.
        index: String,
    },
    /// A metric or a time that is not a finite number (`NaN`, `inf`, a
    /// word): `sweep.csv` leaves a field empty when there is nothing to
    /// measure, and never holds such a token.
    #[error(
        "{file}:{line}: column `{column}`: `{value}` is not a finite number (a sweep writes a number or nothing)"
    )]
    NotFinite {
        /// The file.
        file: String,
        /// The row's line.
        line: usize,
        /// The column's name.
        column: String,
        /// The field as written.
        value: String,
    },
    /// Tables of other columns than the first one merged.
    #[error("{file}: its columns differ from those of {first} (not shards of the same sweep)")]
    Columns {
        /// The table that differs.
        file: String,
        /// The first table.
        first: String,
    },
    /// One grid index with two different rows.
    #[error(
        "{file}: grid index {index} differs from an earlier file (not shards of the same sweep)"
    )]
    Differs {
        /// The table of the second row.
        file: String,
        /// The grid index.
        index: usize,
    },
    /// Nothing to merge.
    #[error("no file to merge")]
    Nothing,
}

/// `sweep.csv`: a header and rows of text fields, the first column being
/// the grid index.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SweepTable {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, sorted by grid index.
    pub rows: Vec<Vec<String>>,
}

fn quote(field: &str, out: &mut String) {
    if field.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&field.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(field);
    }
}

/// Appends one CSV record (fields quoted as needed, then a newline).
pub fn push_record(row: &[String], out: &mut String) {
    for (i, f) in row.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        quote(f, out);
    }
    out.push('\n');
}

/// The length of the longest prefix of `text` made of complete records
/// (each ends with a newline outside quotes): a file cut in the middle of
/// a record is read up to the record before.
pub fn complete_prefix(text: &str) -> usize {
    let mut quoted = false;
    let mut end = 0;
    for (i, b) in text.bytes().enumerate() {
        match b {
            b'"' => quoted = !quoted,
            b'\n' if !quoted => end = i + 1,
            _ => {}
        }
    }
    end
}

impl SweepTable {
    /// The CSV text.
    pub fn to_csv(&self) -> String {
        let mut s = String::new();
        for row in std::iter::once(&self.header).chain(&self.rows) {
            push_record(row, &mut s);
        }
        s
    }

    /// Parses CSV text written by [`SweepTable::to_csv`]; `file` names it in
    /// errors.
    pub fn from_csv(text: &str, file: &str) -> Result<SweepTable, TableError> {
        let mut records = Vec::new();
        let mut field = String::new();
        let mut record = Vec::new();
        let mut chars = text.chars().peekable();
        let mut quoted = false;
        while let Some(c) = chars.next() {
            match (quoted, c) {
                (true, '"') if chars.peek() == Some(&'"') => {
                    chars.next();
                    field.push('"');
                }
                (true, '"') => quoted = false,
                (true, c) => field.push(c),
                (false, '"') if field.is_empty() => quoted = true,
                (false, ',') => record.push(std::mem::take(&mut field)),
                (false, '\n') => {
                    record.push(std::mem::take(&mut field));
                    records.push(std::mem::take(&mut record));
                }
                (false, '\r') => {}
                (false, c) => field.push(c),
            }
        }
        if quoted {
            return Err(TableError::Unterminated(file.to_string()));
        }
        if !field.is_empty() || !record.is_empty() {
            record.push(field);
            records.push(record);
        }
        let mut it = records.into_iter();
        let header = it
            .next()
            .ok_or_else(|| TableError::Empty(file.to_string()))?;
        if header.first().map(String::as_str) != Some("index") {
            return Err(TableError::NotASweep(file.to_string()));
        }
        // the columns of numbers that a run computes (not the axes: those
        // are the values as given, RON text)
        let numeric: Vec<usize> = header
            .iter()
            .enumerate()
            .filter(|(_, h)| h.as_str() == "time" || METRIC_NAMES.contains(&h.as_str()))
            .map(|(c, _)| c)
            .collect();
        let mut rows = Vec::new();
        for (n, r) in it.enumerate() {
            if r.len() != header.len() {
                return Err(TableError::Fields {
                    file: file.to_string(),
                    line: n + 2,
                    fields: r.len(),
                    header: header.len(),
                });
            }
            if r[0].parse::<usize>().is_err() {
                return Err(TableError::Index {
                    file: file.to_string(),
                    line: n + 2,
                    index: r[0].clone(),
                });
            }
            if let Some(c) = numeric
                .iter()
                .copied()
                .find(|&c| !r[c].is_empty() && !r[c].parse::<f64>().is_ok_and(f64::is_finite))
            {
                return Err(TableError::NotFinite {
                    file: file.to_string(),
                    line: n + 2,
                    column: header[c].clone(),
                    value: r[c].clone(),
                });
            }
            rows.push(r);
        }
        Ok(SweepTable { header, rows })
    }

    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// Joins shard tables (same header) into one, sorted by index. A grid
    /// index present twice must have the same row. Also returns the indices
    /// missing below the largest one (a shard not merged, or not finished).
    pub fn merge(
        tables: impl IntoIterator<Item = (String, SweepTable)>,
    ) -> Result<(SweepTable, Vec<usize>), TableError> {
        let mut header: Option<(String, Vec<String>)> = None;
        let mut rows: BTreeMap<usize, Vec<String>> = BTreeMap::new();
        for (file, t) in tables {
            match &header {
                None => header = Some((file.clone(), t.header.clone())),
                Some((first, h)) if *h != t.header => {
                    return Err(TableError::Columns {
                        file,
                        first: first.clone(),
                    });
                }
                Some(_) => {}
            }
            for r in t.rows {
                // a table's indices are checked when it is read
                let Ok(i) = r[0].parse::<usize>() else {
                    return Err(TableError::Index {
                        file,
                        line: 0,
                        index: r[0].clone(),
                    });
                };
                if let Some(old) = rows.get(&i)
                    && *old != r
                {
                    return Err(TableError::Differs { file, index: i });
                }
                rows.insert(i, r);
            }
        }
        let header = header.map(|h| h.1).ok_or(TableError::Nothing)?;
        let last = rows.keys().next_back().copied().unwrap_or(0);
        let missing = (0..last).filter(|i| !rows.contains_key(i)).collect();
        Ok((
            SweepTable {
                header,
                rows: rows.into_values().collect(),
            },
            missing,
        ))
    }
}
