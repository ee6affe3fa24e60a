//! [`RowWriter`]: what appends the rows a [`StreamLog`](super::StreamLog)
//! sends it to the log file.
//!
//! - **On Linux** the rows go to a helper process ([`helper`]) that writes
//!   only whole rows, so that a SIGKILL of the run cannot leave a torn
//!   last row. Why a process: Linux stops a buffered `write(2)` that is
//!   killed part-way at a page boundary and keeps the pages already copied,
//!   so a run killed while it writes a megabyte of rows leaves the file cut
//!   mid-row at a multiple of 4096 bytes (measured: 1 kill in 40 at random
//!   moments). The helper is not a child of the run (it is forked twice
//!   and its parent exits at once), so a host program that reaps every
//!   child (`waitpid(-1)`) never sees it, and the run waits for it through
//!   a status pipe, never with `waitpid`.
//! - **On another Unix** the run writes the rows itself: a complete file
//!   after a normal end, a fault or a signal; after a SIGKILL the last row
//!   may be torn (the guarantee above is Linux's only).
//!
//! [`RowWriter::sync`] waits until every row sent so far is in the file,
//! so that the file can be truncated and rewound ([`Recorder::clear`]
//! (super::Recorder::clear)) without a new helper.

#[cfg(target_os = "linux")]
mod helper;

use std::fs::File;

/// Appends whole rows to a file at its current offset.
#[derive(Debug)]
pub struct RowWriter {
    #[cfg(target_os = "linux")]
    imp: helper::Helper,
    #[cfg(not(target_os = "linux"))]
    imp: Option<File>,
}

impl RowWriter {
    /// A writer appending to `file` at its current offset (on Linux the
    /// helper process, which also locks the file; see the module docs).
    pub fn spawn(file: &File) -> std::io::Result<RowWriter> {
        #[cfg(target_os = "linux")]
        let imp = helper::Helper::spawn(file)?;
        #[cfg(not(target_os = "linux"))]
        let imp = Some(file.try_clone()?);
        Ok(RowWriter { imp })
    }

    /// Sends `rows` (whole rows, no NUL byte) to the file.
    pub fn write_all(&mut self, rows: &[u8]) -> std::io::Result<()> {
        #[cfg(target_os = "linux")]
        return self.imp.write_all(rows);
        #[cfg(not(target_os = "linux"))]
        match self.imp.as_mut() {
            Some(f) => std::io::Write::write_all(f, rows),
            None => Err(std::io::Error::other("the log writer has finished")),
        }
    }

    /// Waits until every row sent so far is in the file.
    pub fn sync(&mut self) -> std::io::Result<()> {
        #[cfg(target_os = "linux")]
        return self.imp.sync();
        #[cfg(not(target_os = "linux"))]
        Ok(())
    }

    /// Ends the writer after it has written everything it was sent; its
    /// write error, if it had one, is returned.
    pub fn finish(&mut self) -> std::io::Result<()> {
        #[cfg(target_os = "linux")]
        return self.imp.finish();
        #[cfg(not(target_os = "linux"))]
        {
            self.imp = None;
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::RowWriter;

    /// The tests that start writers, one at a time (one of them looks at
    /// the process's children).
    static SPAWNING: std::sync::Mutex<()> = std::sync::Mutex::new(());

    fn temp(name: &str) -> std::path::PathBuf {
        std::env::temp_dir().join(format!("fpiac-row-writer-{name}-{}", std::process::id()))
    }

    #[test]
    fn whole_rows_reach_the_file_and_a_torn_fragment_does_not() {
        let _one_at_a_time = SPAWNING.lock().unwrap();
        let path = temp("torn");
        let file = std::fs::File::create(&path).unwrap();
        let mut w = RowWriter::spawn(&file).unwrap();
        w.write_all(b"t,y\n0,1\n").unwrap();
        w.write_all(b"0.001,").unwrap();
        w.write_all(b"2\n0.002,3").unwrap();
        // the sender stops mid-row, as a killed run does
        w.finish().unwrap();
        let expected = if cfg!(target_os = "linux") {
            "t,y\n0,1\n0.001,2\n"
        } else {
            "t,y\n0,1\n0.001,2\n0.002,3"
        };
        assert_eq!(std::fs::read_to_string(&path).unwrap(), expected);
        assert!(w.write_all(b"4\n").is_err());
        std::fs::remove_file(&path).unwrap();
    }

    #[test]
    fn after_a_sync_the_file_can_be_rewound_and_written_again() {
        use std::io::Seek as _;
        let _one_at_a_time = SPAWNING.lock().unwrap();
        let path = temp("sync");
        let mut file = std::fs::File::create(&path).unwrap();
        let mut w = RowWriter::spawn(&file).unwrap();
        w.write_all(b"a\nb\n").unwrap();
        w.sync().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a\nb\n");
        file.set_len(0).unwrap();
        file.rewind().unwrap();
        w.write_all(b"c\n").unwrap();
        w.finish().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "c\n");
        std::fs::remove_file(&path).unwrap();
    }

    /// A host that reaps every child (as a shell or a supervisor does) does
    /// not take the helper away from the run: the helper is no child of the
    /// run's (there is none to reap, ended or not), and the writer goes on.
    #[cfg(target_os = "linux")]
    #[test]
    fn the_helper_is_no_child_of_the_run() {
        let _one_at_a_time = SPAWNING.lock().unwrap();
        let path = temp("reap");
        let file = std::fs::File::create(&path).unwrap();
        let mut w = RowWriter::spawn(&file).unwrap();
        w.write_all(b"x\n").unwrap();
        let mut status = 0;
        // SAFETY: waitpid with WNOHANG on any child; status is valid.
        let r = unsafe { libc::waitpid(-1, &mut status, libc::WNOHANG) };
        let e = std::io::Error::last_os_error();
        assert_eq!((r, e.raw_os_error()), (-1, Some(libc::ECHILD)));
        w.write_all(b"y\n").unwrap();
        w.finish().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "x\ny\n");
        std::fs::remove_file(&path).unwrap();
    }
}
