//! [`SweepTable`]: the rows of `sweep.csv` as text, its CSV form (RFC 4180
//! quoting) and the merge of shard outputs.

use std::collections::BTreeMap;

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
    pub fn from_csv(text: &str, file: &str) -> Result<SweepTable, String> {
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
            return Err(format!("{file}: unterminated quoted field"));
        }
        if !field.is_empty() || !record.is_empty() {
            record.push(field);
            records.push(record);
        }
        let mut it = records.into_iter();
        let header = it
            .next()
            .ok_or_else(|| format!("{file}: empty file (no header)"))?;
        if header.first().map(String::as_str) != Some("index") {
            return Err(format!(
                "{file}: not a sweep.csv (the first column must be `index`)"
            ));
        }
        let mut rows = Vec::new();
        for (n, r) in it.enumerate() {
            if r.len() != header.len() {
                return Err(format!(
                    "{file}:{}: {} fields, the header has {}",
                    n + 2,
                    r.len(),
                    header.len()
                ));
            }
            if r[0].parse::<usize>().is_err() {
                return Err(format!("{file}:{}: bad index `{}`", n + 2, r[0]));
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
    ) -> Result<(SweepTable, Vec<usize>), String> {
        let mut header: Option<(String, Vec<String>)> = None;
        let mut rows: BTreeMap<usize, Vec<String>> = BTreeMap::new();
        for (file, t) in tables {
            match &header {
                None => header = Some((file.clone(), t.header.clone())),
                Some((first, h)) if *h != t.header => {
                    return Err(format!(
                        "{file}: its columns differ from those of {first} (not shards of the same sweep)"
                    ));
                }
                Some(_) => {}
            }
            for r in t.rows {
                let i: usize = r[0].parse().map_err(|_| format!("{file}: bad index"))?;
                if let Some(old) = rows.get(&i)
                    && *old != r
                {
                    return Err(format!(
                        "{file}: grid index {i} differs from an earlier file (not shards of the same sweep)"
                    ));
                }
                rows.insert(i, r);
            }
        }
        let header = header.map(|h| h.1).ok_or("no file to merge")?;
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
