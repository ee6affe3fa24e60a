//! The helper process of a [`RowWriter`](super::RowWriter) on Linux: it
//! appends the rows the run sends through a pipe to the log file, writing
//! only the bytes up to the last newline it has read. If the run is killed,
//! even in the middle of sending, the helper sees the end of the pipe,
//! drops the torn fragment, finishes its current write and exits: the file
//! ends with a complete row.
//!
//! The helper is forked twice: the first child forks it and exits at once
//! (the run reaps that child straight away), so the helper is nobody's
//! child but init's (or a subreaper's). The run learns how it ended
//! through a second pipe: `S` after each sync, then `K` (all written), or
//! `E` and the errno of the failed write, or `R` (its read of the pipe
//! failed). A NUL byte in the row pipe asks for a sync.
//!
//! What this does not cover: a SIGKILL of the helper itself while it writes
//! (e.g. a kill of the whole process group or cgroup), or power loss before
//! the kernel wrote the pages back. Both can still cut the file mid-row.
//! The file is locked with `flock(LOCK_EX)` on the description that the run
//! and the helper share, so the lock lasts until both are gone: a reader
//! that wants the file as the helper leaves it after a kill takes a shared
//! lock first (`flock -s signals.csv.partial cat signals.csv.partial`).
//!
//! The helper ignores SIGINT, SIGTERM, SIGHUP and SIGPIPE: on those the run
//! stops, sends the rest and closes the pipe, and the helper exits when it
//! has written everything.
//!
//! After `fork` in a program that may have other threads, the children
//! only call async-signal-safe functions (`fork`, `sigaction`, `close`,
//! `read`, `write`, `_exit`) on memory allocated before the fork.

use std::fs::File;
use std::io::{Read as _, Write as _};
use std::os::fd::{AsRawFd as _, FromRawFd as _, OwnedFd, RawFd};

/// Size of the helper's read buffer, allocated before the fork. A row
/// longer than this is written in pieces (it can then be torn by a kill).
const HELPER_BUFFER: usize = 4 << 20;
/// The pipe's capacity asked of the kernel (its default limit for a user).
const PIPE_CAPACITY: libc::c_int = 1 << 20;
/// The byte that asks the helper for a sync (never in a CSV row).
const SYNC: u8 = 0;

/// The run's ends of the two pipes to a helper process.
#[derive(Debug)]
pub struct Helper {
    rows: Option<File>,
    status: File,
    /// How the helper ended, once known.
    ended: Option<std::io::Result<()>>,
}

/// A pipe whose ends are closed when the process execs (`O_CLOEXEC`).
fn pipe() -> std::io::Result<(OwnedFd, OwnedFd)> {
    let mut fds = [0 as RawFd; 2];
    // SAFETY: `fds` has room for the two descriptors pipe2 returns.
    if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
        return Err(std::io::Error::last_os_error());
    }
    // SAFETY: pipe2 succeeded, so both are open descriptors we own.
    Ok(unsafe { (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1])) })
}

impl Helper {
    /// Forks the helper (twice), which appends to `file` at its current
    /// offset, after locking `file` (a file system without locks only loses
    /// the lock).
    pub fn spawn(file: &File) -> std::io::Result<Helper> {
        // SAFETY: flock on an open descriptor; a refusal is harmless.
        unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
        let (rows_read, rows_write) = pipe()?;
        let (status_read, status_write) = pipe()?;
        // SAFETY: F_SETPIPE_SZ on an open pipe; a refusal only keeps the
        // default capacity.
        unsafe { libc::fcntl(rows_write.as_raw_fd(), libc::F_SETPIPE_SZ, PIPE_CAPACITY) };
        let mut buffer = vec![0u8; HELPER_BUFFER];
        let fds = Fds {
            rows: rows_read.as_raw_fd(),
            file: file.as_raw_fd(),
            status: status_write.as_raw_fd(),
            others: [rows_write.as_raw_fd(), status_read.as_raw_fd()],
        };
        // SAFETY: the first child only forks and exits; the second runs
        // `helper`, which only makes async-signal-safe calls on memory
        // allocated before the fork and never returns.
        let first = unsafe { libc::fork() };
        match first {
            -1 => return Err(std::io::Error::last_os_error()),
            0 => unsafe {
                match libc::fork() {
                    0 => helper(&fds, &mut buffer),
                    -1 => libc::_exit(1),
                    _ => libc::_exit(0),
                }
            },
            _ => {}
        }
        drop(buffer);
        drop(rows_read);
        drop(status_write);
        let mut status = 0;
        // the first child exits at once; a host that reaped it already
        // (ECHILD) took nothing the run needs
        // SAFETY: waits for our own child; `status` is a valid out-pointer.
        while unsafe { libc::waitpid(first, &mut status, 0) } == -1
            && std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted
        {}
        let mut helper = Helper {
            rows: Some(File::from(rows_write)),
            status: File::from(status_read),
            ended: None,
        };
        if libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 1 {
            helper.rows = None;
            return Err(std::io::Error::other("the log writer could not be started"));
        }
        Ok(helper)
    }

    /// Sends `rows` (whole rows) to the helper.
    pub fn write_all(&mut self, rows: &[u8]) -> std::io::Result<()> {
        match self.rows.as_mut() {
            Some(pipe) => pipe.write_all(rows),
            None => Err(std::io::Error::other("the log writer has finished")),
        }
    }

    /// Waits until the helper has written every row sent so far.
    pub fn sync(&mut self) -> std::io::Result<()> {
        self.write_all(&[SYNC])?;
        match self.read_status()? {
            b'S' => Ok(()),
            other => {
                let e = self.ended_with(other);
                self.rows = None;
                Err(e)
            }
        }
    }

    /// Closes the pipe and waits for the helper to write everything it was
    /// sent; its write error, if it had one, is returned.
    pub fn finish(&mut self) -> std::io::Result<()> {
        if self.rows.take().is_none() {
            return match &self.ended {
                Some(Err(e)) => Err(std::io::Error::new(e.kind(), e.to_string())),
                _ => Ok(()),
            };
        }
        let result = loop {
            match self.read_status() {
                Ok(b'S') => continue,
                Ok(b'K') => break Ok(()),
                Ok(b) => break Err(self.ended_with(b)),
                Err(e) => break Err(e),
            }
        };
        self.ended = Some(match &result {
            Ok(()) => Ok(()),
            Err(e) => Err(std::io::Error::new(e.kind(), e.to_string())),
        });
        result
    }

    /// The next byte of the status pipe; its end is the helper's death.
    fn read_status(&mut self) -> std::io::Result<u8> {
        let mut b = [0u8; 1];
        loop {
            match self.status.read(&mut b) {
                Ok(0) => {
                    return Err(std::io::Error::other(
                        "the log writer ended without a word (killed?)",
                    ));
                }
                Ok(_) => return Ok(b[0]),
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
    }

    /// The error a final status byte `b` (not `K`) stands for.
    fn ended_with(&mut self, b: u8) -> std::io::Error {
        match b {
            b'E' => match self.read_status() {
                Ok(errno) => std::io::Error::from_raw_os_error(i32::from(errno)),
                Err(e) => e,
            },
            b'R' => std::io::Error::other("the log writer could not read its pipe"),
            _ => std::io::Error::other("the log writer said something unexpected"),
        }
    }
}

impl Drop for Helper {
    /// Waits for the helper to write what it was sent (no rows still in
    /// flight when the program exits).
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

/// The descriptors the helper keeps, and the run's two it closes.
struct Fds {
    rows: RawFd,
    file: RawFd,
    status: RawFd,
    others: [RawFd; 2],
}

/// The helper's whole life: ignore the termination signals, close every
/// descriptor but its three, copy whole rows from the pipe to the file
/// (answering each sync) until the pipe ends, say how it ended and exit.
///
/// # Safety
///
/// Only to be called in a child of a `fork`, with open descriptors.
unsafe fn helper(fds: &Fds, buffer: &mut [u8]) -> ! {
    unsafe {
        for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP, libc::SIGPIPE] {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = libc::SIG_IGN;
            libc::sigaction(sig, &action, std::ptr::null_mut());
        }
        for fd in fds.others {
            libc::close(fd);
        }
        close_all_but(&mut [fds.rows, fds.file, fds.status]);
        let mut len = 0;
        loop {
            if len == buffer.len() {
                // one row longer than the buffer: write it in pieces
                if let Err(errno) = write_fully(fds.file, &buffer[..len]) {
                    fail(fds.status, b'E', errno);
                }
                len = 0;
            }
            let free = &mut buffer[len..];
            let n = libc::read(fds.rows, free.as_mut_ptr().cast(), free.len());
            if n == 0 {
                break;
            }
            if n < 0 {
                if *libc::__errno_location() == libc::EINTR {
                    continue;
                }
                fail(fds.status, b'R', 0);
            }
            let mut end = len + n as usize;
            // a sync: the whole rows before it are written, then answered
            while let Some(at) = buffer[len..end].iter().position(|&b| b == SYNC) {
                let at = len + at;
                if let Some(last) = buffer[..at].iter().rposition(|&b| b == b'\n')
                    && let Err(errno) = write_fully(fds.file, &buffer[..=last])
                {
                    fail(fds.status, b'E', errno);
                }
                if write_fully(fds.status, b"S").is_err() {
                    libc::_exit(1);
                }
                buffer.copy_within(at + 1..end, 0);
                end -= at + 1;
                len = 0;
            }
            // whole rows are written; the start of a row waits for its end
            if let Some(last) = buffer[len..end].iter().rposition(|&b| b == b'\n') {
                let whole = len + last + 1;
                if let Err(errno) = write_fully(fds.file, &buffer[..whole]) {
                    fail(fds.status, b'E', errno);
                }
                buffer.copy_within(whole..end, 0);
                len = end - whole;
            } else {
                len = end;
            }
        }
        // what is left after the last newline is a row torn by the run's
        // death: it is not written
        let _ = write_fully(fds.status, b"K");
        libc::_exit(0)
    }
}

/// Tells the run how the helper failed (`code`, `errno`) and exits.
///
/// # Safety
///
/// Only in the helper; `status` is its open status pipe.
unsafe fn fail(status: RawFd, code: u8, errno: u8) -> ! {
    unsafe {
        let _ = write_fully(status, &[code, errno]);
        libc::_exit(1)
    }
}

/// `write(2)` until all of `bytes` is written; the errno (1-255) on failure.
///
/// # Safety
///
/// `fd` is an open descriptor.
unsafe fn write_fully(fd: RawFd, mut bytes: &[u8]) -> Result<(), u8> {
    while !bytes.is_empty() {
        let n = unsafe { libc::write(fd, bytes.as_ptr().cast(), bytes.len()) };
        if n < 0 {
            let errno = unsafe { *libc::__errno_location() };
            if errno == libc::EINTR {
                continue;
            }
            return Err(errno.clamp(1, 255) as u8);
        }
        bytes = &bytes[n as usize..];
    }
    Ok(())
}

/// Closes every descriptor from 3 up except those in `keep`, so that the
/// helper holds no other pipe open (another thread's child process would
/// otherwise never see the end of its output while the helper lives).
///
/// # Safety
///
/// Only in the helper, which uses no other descriptor.
unsafe fn close_all_but(keep: &mut [RawFd; 3]) {
    keep.sort_unstable();
    let top = i64::from(libc::c_uint::MAX);
    let mut first = 3i64;
    for last in keep.iter().map(|&k| i64::from(k) - 1).chain([top]) {
        if first <= last {
            // SAFETY: close_range only closes descriptors.
            let r = unsafe { libc::syscall(libc::SYS_close_range, first, last, 0) };
            if r != 0 {
                // an old kernel: close them one by one, up to the usual limit
                for fd in first..=last.min(65535) {
                    unsafe { libc::close(fd as RawFd) };
                }
            }
        }
        first = first.max(last + 2);
    }
}
