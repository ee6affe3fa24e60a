//! [`Journal`]: the rows of a sweep appended, one flushed write each, to a
//! file next to the output (`sweep.csv.journal`), so that a sweep stopped
//! by a signal, a time limit or a dead node can continue where it was
//! (`--resume`).
//!
//! The first line is `# fpiac sweep journal <key>`, where the key is a hash
//! of everything that decides the rows (graph, grid, overrides, shard,
//! settings); then the header of `sweep.csv` and the rows, in the order
//! they finished. A row cut by a kill is dropped when the journal is
//! reopened.

use super::table::{SweepTable, TableError, complete_prefix, push_record};
use std::fs::{File, OpenOptions};
use std::io::Write as _;
use std::path::{Path, PathBuf};

const MAGIC: &str = "# fpiac sweep journal ";

/// The journal of the sweep whose output is `output`: `<output>.journal`.
pub fn journal_path(output: &Path) -> PathBuf {
    let mut name = output.as_os_str().to_owned();
    name.push(".journal");
    PathBuf::from(name)
}

/// Why a journal cannot be continued. Each message is a whole sentence
/// naming the file.
#[derive(Debug, thiserror::Error)]
pub enum JournalError {
    /// Reading, opening or truncating it failed.
    #[error("{path}: cannot {action}: {source}")]
    Io {
        /// `read`, `open` or `truncate`.
        action: &'static str,
        /// The journal.
        path: String,
        /// The system's error.
        source: std::io::Error,
    },
    /// A file without the journal's first line.
    #[error("{0}: not a sweep journal")]
    NotAJournal(String),
    /// The journal of another sweep.
    #[error(
        "{path}: this journal belongs to another sweep (its key is {found}, this sweep's is {key}): the graph file, the --grid, --set, --duration, --dt, --settle or --shard options differ. Run the same command as the first time to resume it, or delete the journal to start over"
    )]
    OtherSweep {
        /// The journal.
        path: String,
        /// Its key.
        found: String,
        /// This sweep's.
        key: String,
    },
    /// Rows that are not a sweep table.
    #[error("{0}")]
    Table(#[from] TableError),
    /// Columns of another version.
    #[error(
        "{0}: its columns differ from this sweep's (a journal of another version?): delete it to start over"
    )]
    Columns(String),
}

/// An open journal, appending.
#[derive(Debug)]
pub struct Journal {
    file: File,
    path: PathBuf,
    buf: String,
}

impl Journal {
    /// Starts a new journal at `path` (replacing any) for the sweep `key`
    /// with the columns `header`. Its first two lines are written through a
    /// temporary file and a rename, so a kill at any moment leaves either no
    /// journal or one that `--resume` reads (never an empty or torn header).
    pub fn create(path: &Path, key: &str, header: &[String]) -> std::io::Result<Journal> {
        let mut text = format!("{MAGIC}{key}\n");
        push_record(header, &mut text);
        crate::engine::write_atomically(path, text.as_bytes())?;
        let file = OpenOptions::new().append(true).open(path)?;
        Ok(Journal {
            file,
            path: path.to_path_buf(),
            buf: String::new(),
        })
    }

    /// Reopens the journal at `path` to continue the sweep `key`: checks
    /// the key and the header, drops a row cut by a kill, and returns the
    /// rows already done. Errors are whole sentences naming the file.
    pub fn resume(
        path: &Path,
        key: &str,
        header: &[String],
    ) -> Result<(Journal, Vec<Vec<String>>), JournalError> {
        let name = path.display().to_string();
        let io = |action| {
            let path = name.clone();
            move |source| JournalError::Io {
                action,
                path,
                source,
            }
        };
        let text = std::fs::read_to_string(path).map_err(io("read"))?;
        let Some(rest) = text.strip_prefix(MAGIC) else {
            return Err(JournalError::NotAJournal(name));
        };
        let (found, body) = rest.split_once('\n').unwrap_or((rest, ""));
        if found.trim() != key {
            return Err(JournalError::OtherSweep {
                path: name,
                found: found.trim().to_string(),
                key: key.to_string(),
            });
        }
        let valid = complete_prefix(body);
        let table = SweepTable::from_csv(&body[..valid], &name)?;
        if table.header != header {
            return Err(JournalError::Columns(name));
        }
        let keep = (text.len() - rest.len()) + (found.len() + 1) + valid;
        let file = OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(io("open"))?;
        // drop a torn last row, then append after the complete ones
        file.set_len(keep as u64).map_err(io("truncate"))?;
        drop(file);
        let file = OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(io("open"))?;
        Ok((
            Journal {
                file,
                path: path.to_path_buf(),
                buf: String::new(),
            },
            table.rows,
        ))
    }

    /// Appends one finished row, in a single write.
    pub fn append(&mut self, row: &[String]) -> std::io::Result<()> {
        self.buf.clear();
        push_record(row, &mut self.buf);
        self.file.write_all(self.buf.as_bytes())
    }

    /// Where the journal is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Every row of the journal (for the final, sorted file).
    pub fn rows(&mut self) -> Result<Vec<Vec<String>>, JournalError> {
        let name = self.path.display().to_string();
        let text = std::fs::read_to_string(&self.path).map_err(|source| JournalError::Io {
            action: "read",
            path: name.clone(),
            source,
        })?;
        let body = text
            .strip_prefix(MAGIC)
            .and_then(|r| r.split_once('\n'))
            .map_or("", |r| r.1);
        Ok(SweepTable::from_csv(&body[..complete_prefix(body)], &name)?.rows)
    }
}
