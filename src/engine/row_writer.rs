//! [`RowWriter`]: a helper process that appends the rows a
//! [`StreamLog`](super::StreamLog) sends it to the log file, so that a
//! SIGKILL of the run cannot leave a torn last row.
//!
//! Why a process: Linux stops a buffered `write(2)` that is killed part-way
//! at a page boundary and keeps the pages already copied (the kernel checks
//! for a fatal signal before each page), so a run killed while it writes a
//! megabyte of rows leaves the file cut mid-row at a multiple of 4096 bytes
//! (measured: 1 kill in 40 at random moments). No write pattern of the run
//! itself avoids that while rows cross pages. The helper is forked when the
//! stream starts; the run sends it whole rows through a pipe and it writes
//! to the file only the bytes up to the last newline it has read. If the run
//! is killed, even in the middle of sending, the helper sees the end of the
//! pipe, drops the torn fragment, finishes its current write and exits: the
//! file ends with a complete row.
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
//! After `fork` in a program that may have other threads, the child only
//! calls async-signal-safe functions (`sigaction`, `close`, `read`, `write`,
//! `_exit`) on memory allocated before the fork.

use std::fs::File;
use std::io::Write as _;
use std::os::fd::{AsRawFd as _, FromRawFd as _, OwnedFd, RawFd};

/// Size of the helper's read buffer, allocated before the fork. A row
/// longer than this is written in pieces (it can then be torn by a kill).
const HELPER_BUFFER: usize = 4 << 20;
/// The pipe's capacity asked of the kernel (its default limit for a user).
const PIPE_CAPACITY: libc::c_int = 1 << 20;
/// Helper exit code when its read of the pipe failed for a reason other
/// than an interrupt (the errno is not meaningful then).
const READ_FAILED: i32 = 255;

/// The sending end of a helper process that appends whole rows to a file.
#[derive(Debug)]
pub struct RowWriter {
    pipe: Option<File>,
    child: libc::pid_t,
}

impl RowWriter {
    /// Forks the helper, which appends to `file` at its current offset,
    /// after locking `file` (see the module docs; a file system without
    /// locks only loses the lock).
    pub fn spawn(file: &File) -> std::io::Result<RowWriter> {
        // SAFETY: flock on an open descriptor; a refusal is harmless.
        unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
        let mut fds = [0 as RawFd; 2];
        // SAFETY: `fds` has room for the two descriptors pipe2 returns.
        if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
            return Err(std::io::Error::last_os_error());
        }
        // SAFETY: pipe2 succeeded, so both are open descriptors we own.
        let (read, write) = unsafe { (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1])) };
        // SAFETY: F_SETPIPE_SZ on an open pipe; a refusal only keeps the
        // default capacity.
        unsafe { libc::fcntl(write.as_raw_fd(), libc::F_SETPIPE_SZ, PIPE_CAPACITY) };
        let mut buffer = vec![0u8; HELPER_BUFFER];
        // SAFETY: the child runs `helper`, which only makes async-signal-safe
        // calls on memory allocated before the fork and never returns.
        match unsafe { libc::fork() } {
            -1 => Err(std::io::Error::last_os_error()),
            0 => unsafe {
                helper(
                    read.as_raw_fd(),
                    file.as_raw_fd(),
                    write.as_raw_fd(),
                    &mut buffer,
                )
            },
            child => Ok(RowWriter {
                pipe: Some(File::from(write)),
                child,
            }),
        }
    }

    /// Sends `rows` (whole rows) to the helper.
    pub fn write_all(&mut self, rows: &[u8]) -> std::io::Result<()> {
        match self.pipe.as_mut() {
            Some(pipe) => pipe.write_all(rows),
            None => Err(std::io::Error::other("the log writer has finished")),
        }
    }

    /// Closes the pipe and waits for the helper to write everything it was
    /// sent; its write error, if it had one, is returned.
    pub fn finish(&mut self) -> std::io::Result<()> {
        if self.pipe.take().is_none() {
            return Ok(());
        }
        let mut status = 0;
        loop {
            // SAFETY: waits for our own child; `status` is a valid out-pointer.
            let r = unsafe { libc::waitpid(self.child, &mut status, 0) };
            if r == self.child {
                break;
            }
            let e = std::io::Error::last_os_error();
            if e.kind() != std::io::ErrorKind::Interrupted {
                return Err(e);
            }
        }
        if libc::WIFEXITED(status) {
            match libc::WEXITSTATUS(status) {
                0 => Ok(()),
                READ_FAILED => Err(std::io::Error::other(
                    "the log writer could not read its pipe",
                )),
                errno => Err(std::io::Error::from_raw_os_error(errno)),
            }
        } else {
            Err(std::io::Error::other(format!(
                "the log writer was killed by signal {}",
                libc::WTERMSIG(status)
            )))
        }
    }
}

impl Drop for RowWriter {
    /// Waits for the helper to write what it was sent (no zombie, no rows
    /// still in flight when the program exits).
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

/// The helper's whole life: ignore the termination signals, close every
/// descriptor but the pipe's read end and the file, copy whole rows from
/// the pipe to the file until the pipe ends, exit with 0 or the errno of
/// the failed write.
///
/// # Safety
///
/// Only to be called in the child of a `fork`, with open descriptors.
unsafe fn helper(read: RawFd, file: RawFd, write: RawFd, buffer: &mut [u8]) -> ! {
    unsafe {
        for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP, libc::SIGPIPE] {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = libc::SIG_IGN;
            libc::sigaction(sig, &action, std::ptr::null_mut());
        }
        libc::close(write);
        close_all_but(read, file);
        let mut len = 0;
        loop {
            if len == buffer.len() {
                // one row longer than the buffer: write it in pieces
                if let Err(errno) = write_fully(file, &buffer[..len]) {
                    libc::_exit(errno);
                }
                len = 0;
            }
            let free = &mut buffer[len..];
            let n = libc::read(read, free.as_mut_ptr().cast(), free.len());
            if n == 0 {
                break;
            }
            if n < 0 {
                if *libc::__errno_location() == libc::EINTR {
                    continue;
                }
                libc::_exit(READ_FAILED);
            }
            let end = len + n as usize;
            // whole rows are written; the start of a row waits for its end
            if let Some(last) = buffer[len..end].iter().rposition(|&b| b == b'\n') {
                let whole = len + last + 1;
                if let Err(errno) = write_fully(file, &buffer[..whole]) {
                    libc::_exit(errno);
                }
                buffer.copy_within(whole..end, 0);
                len = end - whole;
            } else {
                len = end;
            }
        }
        // what is left after the last newline is a row torn by the run's
        // death: it is not written
        libc::_exit(0)
    }
}

/// `write(2)` until all of `bytes` is written; the errno on failure.
///
/// # Safety
///
/// `fd` is an open descriptor.
unsafe fn write_fully(fd: RawFd, mut bytes: &[u8]) -> Result<(), i32> {
    while !bytes.is_empty() {
        let n = unsafe { libc::write(fd, bytes.as_ptr().cast(), bytes.len()) };
        if n < 0 {
            let errno = unsafe { *libc::__errno_location() };
            if errno == libc::EINTR {
                continue;
            }
            return Err(errno.clamp(1, 254));
        }
        bytes = &bytes[n as usize..];
    }
    Ok(())
}

/// Closes every descriptor from 3 up except `a` and `b`, so that the helper
/// holds no other pipe open (another thread's child process would otherwise
/// never see the end of its output while the helper lives).
///
/// # Safety
///
/// Only in the helper, which uses no other descriptor.
unsafe fn close_all_but(a: RawFd, b: RawFd) {
    let (lo, hi) = (i64::from(a.min(b)), i64::from(a.max(b)));
    let top = i64::from(libc::c_uint::MAX);
    for (first, last) in [(3, lo - 1), (lo + 1, hi - 1), (hi + 1, top)] {
        let first = first.max(3);
        if first > last {
            continue;
        }
        // SAFETY: close_range only closes descriptors.
        let r = unsafe { libc::syscall(libc::SYS_close_range, first, last, 0) };
        if r != 0 {
            // an old kernel: close them one by one, up to the usual limit
            for fd in first..=last.min(65535) {
                unsafe { libc::close(fd as RawFd) };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::RowWriter;

    #[test]
    fn whole_rows_reach_the_file_and_a_torn_fragment_does_not() {
        let path = std::env::temp_dir().join(format!("fpiac-row-writer-{}", std::process::id()));
        let file = std::fs::File::create(&path).unwrap();
        let mut w = RowWriter::spawn(&file).unwrap();
        w.write_all(b"t,y\n0,1\n").unwrap();
        w.write_all(b"0.001,").unwrap();
        w.write_all(b"2\n0.002,3").unwrap();
        // the sender stops mid-row, as a killed run does
        w.finish().unwrap();
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            "t,y\n0,1\n0.001,2\n"
        );
        assert!(w.write_all(b"4\n").is_err());
        std::fs::remove_file(&path).unwrap();
    }
}
