//! Why a run stops early, and the flag through which a front end asks it
//! to: a [`StopFlag`] is read once per cycle by [`run_until_stop`]; the
//! command-line binaries set theirs from SIGINT, SIGTERM and SIGHUP
//! ([`super::signals`]), a host program (a Python interpreter, a robot's
//! runtime) from whatever it likes. The library never installs a signal
//! handler itself.

use crate::engine::{RunFault, Simulation};
use std::sync::atomic::{AtomicI32, Ordering};

/// A request to stop a run at the next cycle boundary, shared between the
/// run and whoever may ask it to stop (a signal handler, another thread).
///
/// It holds the number of the signal that asked (any positive number a
/// caller chooses; 0 while nobody asked). The first request wins.
#[derive(Debug, Default)]
pub struct StopFlag(AtomicI32);

impl StopFlag {
    /// A flag that nobody has raised.
    pub const fn new() -> StopFlag {
        StopFlag(AtomicI32::new(0))
    }

    /// Asks the run to stop, on behalf of signal `sig` (> 0). Returns false
    /// when a stop was already requested (the first request is kept). Only
    /// an atomic compare-and-swap: safe in a signal handler.
    pub fn request(&self, sig: i32) -> bool {
        self.0
            .compare_exchange(0, sig.max(1), Ordering::SeqCst, Ordering::SeqCst)
            .is_ok()
    }

    /// The signal that asked for a stop, if any.
    #[inline]
    pub fn requested(&self) -> Option<i32> {
        match self.0.load(Ordering::Relaxed) {
            0 => None,
            s => Some(s),
        }
    }

    /// Lowers the flag again (for a host that runs several times).
    pub fn clear(&self) {
        self.0.store(0, Ordering::SeqCst);
    }
}

/// Why a run stopped early.
#[derive(Debug)]
pub enum Stop {
    /// A block's run-time fault.
    Fault(RunFault),
    /// A stop requested through the [`StopFlag`] (the signal's number).
    Interrupted(i32),
}

impl Stop {
    /// The status a manifest records for it: `fault: ...` or
    /// `interrupted by SIGINT`.
    pub fn status(&self) -> String {
        match self {
            Stop::Fault(fault) => format!("fault: {fault}"),
            Stop::Interrupted(sig) => format!("interrupted by {}", signal_name(*sig)),
        }
    }
}

/// The exit code of a run stopped by signal `sig`: 128 + its number.
pub fn signal_exit_code(sig: i32) -> i32 {
    128 + sig
}

/// The name of a termination signal (`SIGINT`, `SIGTERM`, `SIGHUP`), or
/// `a signal`.
pub fn signal_name(sig: i32) -> &'static str {
    match sig {
        2 => "SIGINT",
        15 => "SIGTERM",
        1 => "SIGHUP",
        _ => "a signal",
    }
}

/// One cycle of a run: the engine's [`Simulation::step`], or a compiled
/// kernel's ([`Simulation::step_kernel`]).
pub trait Stepper {
    /// Runs cycle `sim.cycle()`.
    fn step(&mut self, sim: &mut Simulation) -> Result<(), RunFault>;
}

/// The engine's own schedule: [`Simulation::step`].
#[derive(Debug, Default, Clone, Copy)]
pub struct EngineStep;

impl Stepper for EngineStep {
    #[inline]
    fn step(&mut self, sim: &mut Simulation) -> Result<(), RunFault> {
        sim.step()
    }
}

/// A compiled schedule ([`crate::engine::Kernel`]) stepping the
/// simulation's buffers: [`Simulation::step_kernel`].
#[derive(Debug)]
pub struct KernelStep<K>(pub K);

impl<K: crate::engine::Kernel> Stepper for KernelStep<K> {
    #[inline]
    fn step(&mut self, sim: &mut Simulation) -> Result<(), RunFault> {
        sim.step_kernel(&mut self.0)
    }
}

/// How often (in cycles) [`run_until_stop`] calls its `tick`.
pub const TICK_EVERY: usize = 4096;

/// Runs `sim` with `stepper` to its end, a fault, or a stop requested
/// through `stop`, whichever comes first (the flag is read before every
/// cycle); `tick(cycle)` is called every [`TICK_EVERY`] cycles (a progress
/// bar).
pub fn run_until_stop<S: Stepper + ?Sized>(
    sim: &mut Simulation,
    stepper: &mut S,
    stop: &StopFlag,
    mut tick: impl FnMut(usize),
) -> Result<(), Stop> {
    while sim.cycle() < sim.cycles() {
        if let Some(sig) = stop.requested() {
            return Err(Stop::Interrupted(sig));
        }
        stepper.step(sim).map_err(Stop::Fault)?;
        if sim.cycle() % TICK_EVERY == 0 {
            tick(sim.cycle());
        }
    }
    Ok(())
}

/// The message of a run interrupted by `sig` after `cycles` cycles of
/// `dt`, followed by `note` ([`written_note`]).
pub fn interrupted_message(sig: i32, cycles: usize, dt: f64, note: &str) -> String {
    format!(
        "interrupted at cycle {cycles} (t = {} s) by {}{note}",
        crate::engine::round_time(cycles as f64 * dt),
        signal_name(sig)
    )
}

/// What a run that stopped early leaves behind, for its error message:
/// `\n  note: the signals of cycles 0..K (t <= T s) were written to
/// `FILE``, given the file written (`None`: recording was off), the rows
/// in it and the log's `every`.
pub fn written_note(written: Option<&str>, rows: usize, every: usize, dt: f64) -> String {
    match (written, rows) {
        (Some(p), 0) => format!("\n  note: no cycle was recorded; `{p}` holds the header only"),
        (Some(p), k) => {
            let last = (k - 1) * every;
            let step = if every > 1 {
                format!(", one in {every}")
            } else {
                String::new()
            };
            format!(
                "\n  note: the signals of cycles 0..{last}{step} (t <= {} s) were written to `{p}`",
                crate::engine::round_time(last as f64 * dt)
            )
        }
        (None, _) => "\n  note: recording was off (`--log none`): no signals written".to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_request_is_kept_until_cleared() {
        let f = StopFlag::new();
        assert_eq!(f.requested(), None);
        assert!(f.request(15));
        assert!(!f.request(2));
        assert_eq!(f.requested(), Some(15));
        f.clear();
        assert_eq!(f.requested(), None);
    }

    #[test]
    fn signal_names_and_codes() {
        assert_eq!(signal_name(2), "SIGINT");
        assert_eq!(signal_name(15), "SIGTERM");
        assert_eq!(signal_name(1), "SIGHUP");
        assert_eq!(signal_exit_code(15), 143);
    }
}
