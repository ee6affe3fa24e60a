//! [`StreamLog`]: a [`Recorder`] that writes the CSV of a run to disk as
//! the run goes, so that memory does not grow with the duration and a
//! killed run leaves every row up to the last flush.
//!
//! Rows go into a text buffer that is sent whole (never a part of a row)
//! when it exceeds [`FLUSH_BYTES`] or when a second has passed since the
//! last write, to a [`RowWriter`] helper process that appends them to
//! `<final>.partial`; the helper writes only whole rows, even when the run
//! is killed while it sends them (see [`RowWriter`] for why a process).
//! [`Recorder::finish`] sends the rest, waits for the helper, syncs the file
//! and renames it to its final name.

use crate::engine::record::log::{Recorder, SignalLog, csv_header, csv_row};
use crate::engine::record::row_writer::RowWriter;
use std::fs::File;
use std::io::Seek as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The buffer is written to the file when it holds this many bytes.
pub const FLUSH_BYTES: usize = 1 << 20;
/// ... or when this long has passed since the last write.
pub const FLUSH_INTERVAL: Duration = Duration::from_secs(1);
/// The clock is read once every this many cycles, or every cycle when
/// cycles are slow (more than [`SLOW_STRIDE`] between two readings).
const CLOCK_EVERY: usize = 64;
/// See [`CLOCK_EVERY`].
const SLOW_STRIDE: Duration = Duration::from_millis(1);

/// A CSV log streamed to a file, keeping one cycle in `every`.
#[derive(Debug)]
pub struct StreamLog {
    columns: Vec<String>,
    file: Option<File>,
    writer: Option<RowWriter>,
    partial: PathBuf,
    path: PathBuf,
    buf: String,
    every: usize,
    /// Cycles seen since the start (or the last clear).
    cycles: usize,
    rows: usize,
    flushed_rows: usize,
    last_flush: Instant,
    /// Cycles until the next clock reading, and the last reading.
    until_clock: usize,
    last_clock: Instant,
    error: Option<std::io::Error>,
}

/// The name of the file a stream writes before it is finished:
/// `signals.csv` -> `signals.csv.partial`.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(".partial");
    PathBuf::from(name)
}

impl StreamLog {
    /// Starts a stream of `columns` that will end up at `path`; until
    /// [`Recorder::finish`] the rows are in [`partial_path`]`(path)`, whose
    /// header is written at once. Keeps the cycles `k` with `k % every == 0`.
    pub fn create(path: &Path, columns: Vec<String>, every: usize) -> std::io::Result<StreamLog> {
        let partial = partial_path(path);
        let file = File::create(&partial)?;
        let writer = RowWriter::spawn(&file)?;
        let mut s = StreamLog {
            columns,
            file: Some(file),
            writer: Some(writer),
            partial,
            path: path.to_path_buf(),
            buf: String::with_capacity(FLUSH_BYTES + (1 << 16)),
            every: every.max(1),
            cycles: 0,
            rows: 0,
            flushed_rows: 0,
            last_flush: Instant::now(),
            until_clock: CLOCK_EVERY,
            last_clock: Instant::now(),
            error: None,
        };
        s.start()?;
        Ok(s)
    }

    fn start(&mut self) -> std::io::Result<()> {
        self.buf.clear();
        csv_header(&mut self.buf, &self.columns);
        self.write_buffer()
    }

    /// The final path of the file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Rows already sent to the file's writer (the others are in the buffer).
    pub fn flushed_rows(&self) -> usize {
        self.flushed_rows
    }

    /// Sends the buffer (whole rows) to the file's writer.
    fn write_buffer(&mut self) -> std::io::Result<()> {
        self.last_flush = Instant::now();
        if self.buf.is_empty() {
            return Ok(());
        }
        let writer = self
            .writer
            .as_mut()
            .ok_or_else(|| std::io::Error::other("the log file is closed"))?;
        writer.write_all(self.buf.as_bytes())?;
        self.buf.clear();
        self.flushed_rows = self.rows;
        Ok(())
    }

    fn flush_or_keep_error(&mut self) {
        if self.error.is_none()
            && let Err(e) = self.write_buffer()
        {
            self.error = Some(e);
        }
    }
}

impl Recorder for StreamLog {
    fn columns(&self) -> &[String] {
        &self.columns
    }

    #[inline]
    fn record(&mut self, t: f64, signals: &[f64], ranges: &[(usize, usize)]) {
        let k = self.cycles;
        self.cycles += 1;
        if k % self.every == 0 {
            let values = ranges
                .iter()
                .flat_map(|&(a, e)| signals[a..e].iter().copied());
            csv_row(&mut self.buf, std::iter::once(t).chain(values));
            self.rows += 1;
        }
        self.until_clock -= 1;
        let mut due = self.buf.len() >= FLUSH_BYTES;
        if self.until_clock == 0 {
            let now = Instant::now();
            let slow = now - self.last_clock > SLOW_STRIDE;
            self.until_clock = if slow { 1 } else { CLOCK_EVERY };
            self.last_clock = now;
            due |= now - self.last_flush >= FLUSH_INTERVAL;
        }
        if due {
            self.flush_or_keep_error();
        }
    }

    fn clear(&mut self) {
        self.cycles = 0;
        self.rows = 0;
        self.flushed_rows = 0;
        self.buf.clear();
        let restart = (|| {
            // every row sent so far is in the file before it is emptied:
            // the same writer goes on from its start
            self.writer
                .as_mut()
                .ok_or_else(|| std::io::Error::other("the log file is closed"))?
                .sync()?;
            let file = self
                .file
                .as_mut()
                .ok_or_else(|| std::io::Error::other("the log file is closed"))?;
            file.set_len(0)?;
            file.rewind()?;
            self.start()
        })();
        if let Err(e) = restart {
            self.error.get_or_insert(e);
        }
    }

    fn rows(&self) -> usize {
        self.rows
    }

    /// Sends the buffered rows, waits for the writer to write them, syncs
    /// the file and renames it to its final name. The first write error of
    /// the run, if any, is returned instead (the writer's own error before
    /// the broken pipe it causes).
    fn finish(&mut self) -> std::io::Result<()> {
        self.flush_or_keep_error();
        if let Some(mut writer) = self.writer.take()
            && let Err(e) = writer.finish()
        {
            return Err(e);
        }
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        if let Some(file) = self.file.take() {
            file.sync_all()?;
            drop(file);
            std::fs::rename(&self.partial, &self.path)?;
        }
        Ok(())
    }

    fn clone_box(&self) -> Box<dyn Recorder> {
        Box::new(SignalLog::with_capacity(self.columns.clone(), 0))
    }
}

impl Drop for StreamLog {
    /// An unfinished stream writes its buffer and waits for the writer, so
    /// the partial file holds every row recorded.
    fn drop(&mut self) {
        if self.writer.is_some() {
            self.flush_or_keep_error();
        }
    }
}
