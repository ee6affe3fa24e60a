//! SIGINT, SIGTERM and SIGHUP for a command-line front end: [`install`]
//! makes them raise [`FLAG`], so that a run given `&FLAG` (or a sweep
//! reading it) stops at the next cycle boundary, keeps what it has and
//! exits with 128 + the signal's number (130, 143, 129). A second signal
//! aborts at once (`_exit`), keeping what was already flushed to disk.
//!
//! Only the binaries call [`install`] (`fpiac` and a compiled graph's
//! binary): a program that embeds the library keeps its own handlers and
//! passes a [`StopFlag`] of its own to [`super::run`].
//!
//! The handler only stores the signal's number in an atomic (and, the
//! second time, writes a fixed message and calls `_exit`): both are
//! async-signal-safe.

use super::StopFlag;

/// The flag the handlers raise.
pub static FLAG: StopFlag = StopFlag::new();

extern "C" fn on_signal(sig: libc::c_int) {
    if !FLAG.request(sig) {
        let msg = b"\nsecond interrupt: aborting now; the rows flushed so far are kept\n";
        // SAFETY: write(2) and _exit(2) are async-signal-safe; the buffer is static.
        unsafe {
            libc::write(2, msg.as_ptr().cast(), msg.len());
            libc::_exit(128 + sig);
        }
    }
}

/// Installs the handler for SIGINT, SIGTERM and SIGHUP (idempotent). For
/// the `main` of a binary, not for a library.
pub fn install() {
    for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
        // SAFETY: a zeroed sigaction is valid; the handler is an
        // `extern "C" fn(c_int)` that only does async-signal-safe work.
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            action.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(sig, &action, std::ptr::null_mut());
        }
    }
}
