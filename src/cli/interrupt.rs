//! Ctrl-C: a run that is interrupted stops between two cycles and keeps
//! what it has; the signals are then written as for a fault.

use fpiac::engine::{RunFault, Simulation};
use std::sync::atomic::{AtomicBool, Ordering};

/// Exit code of an interrupted run (128 + SIGINT).
pub const EXIT_INTERRUPTED: i32 = 130;

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Why a run stopped early.
pub enum Stop {
    /// A block's run-time fault.
    Fault(RunFault),
    /// Ctrl-C (SIGINT or SIGTERM).
    Interrupted,
}

/// Runs `sim` to its end, a fault, or an interrupt, whichever comes first.
pub fn run(sim: &mut Simulation) -> Result<(), Stop> {
    // a second registration (tests running several commands in one
    // process) fails harmlessly: the first handler sets the same flag
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
    while sim.cycle() < sim.cycles() {
        if INTERRUPTED.load(Ordering::Relaxed) {
            return Err(Stop::Interrupted);
        }
        sim.step().map_err(Stop::Fault)?;
    }
    Ok(())
}
