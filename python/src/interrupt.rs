//! Ctrl-C during a long run or sweep, without a signal handler of our own.
//!
//! Python's SIGINT handler only sets a flag; the interpreter raises
//! `KeyboardInterrupt` when the thread holding the GIL next calls
//! `PyErr_CheckSignals` (pyo3's `Python::check_signals`), which only
//! the main thread's call reports. While a run goes the GIL is released;
//! [`Interruptible`] takes it back every [`INTERVAL`] of wall time (the
//! clock is read every [`CLOCK_EVERY`] cycles), asks, and, if Python has an
//! exception to raise, keeps it and raises the run's [`StopFlag`]: the run
//! stops at the next cycle boundary and the exception is raised when the
//! call returns. A sweep is polled the same way by [`watch`] while its
//! threads run.

use fpiac::engine::{RunFault, Simulation};
use fpiac::run::{Stepper, StopFlag};
use pyo3::prelude::*;
use std::time::{Duration, Instant};

/// How often a run asks Python whether a signal arrived (wall time).
pub const INTERVAL: Duration = Duration::from_millis(25);
/// The clock is read once every this many cycles.
pub const CLOCK_EVERY: usize = 64;
/// The stop flag's number for a stop asked by Python (SIGINT's).
const SIGINT: i32 = 2;

/// The engine's own step ([`Simulation::step`]), asking Python for
/// pending signals every [`INTERVAL`].
pub struct Interruptible<'a> {
    stop: &'a StopFlag,
    until_clock: usize,
    last: Instant,
    /// The exception Python raised (`KeyboardInterrupt`), if one did.
    pub error: Option<PyErr>,
}

impl<'a> Interruptible<'a> {
    /// A stepper that raises `stop` when Python has an exception to raise.
    pub fn new(stop: &'a StopFlag) -> Interruptible<'a> {
        Interruptible {
            stop,
            until_clock: CLOCK_EVERY,
            last: Instant::now(),
            error: None,
        }
    }

    #[cold]
    fn poll(&mut self) {
        self.until_clock = CLOCK_EVERY;
        if self.last.elapsed() < INTERVAL {
            return;
        }
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            self.error = Some(e);
            self.stop.request(SIGINT);
        }
        self.last = Instant::now();
    }
}

impl Stepper for Interruptible<'_> {
    #[inline]
    fn step(&mut self, sim: &mut Simulation) -> Result<(), RunFault> {
        self.until_clock -= 1;
        if self.until_clock == 0 {
            self.poll();
        }
        sim.step()
    }
}

/// Runs `work` on a thread of its own while this thread (the GIL
/// released) asks Python every [`INTERVAL`] whether a signal arrived; on
/// an exception, raises `stop` (which `work` reads) and returns it after
/// `work` ends. The thread ends before this returns.
pub fn watch<T: Send>(
    py: Python<'_>,
    stop: &StopFlag,
    work: impl FnOnce() -> T + Send,
) -> (Option<T>, Option<PyErr>) {
    py.detach(|| {
        std::thread::scope(|s| {
            let handle = s.spawn(work);
            let mut error = None;
            while !handle.is_finished() {
                std::thread::sleep(Duration::from_millis(5));
                if error.is_none()
                    && let Err(e) = Python::attach(|py| py.check_signals())
                {
                    error = Some(e);
                    stop.request(SIGINT);
                }
            }
            (handle.join().ok(), error)
        })
    })
}
