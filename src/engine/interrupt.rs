//! SIGINT, SIGTERM and SIGHUP: a run (`fpiac run`, a compiled binary) or a
//! sweep that gets one stops at the
//! next cycle boundary (a sweep: between runs, or inside one which is then
//! discarded), keeps what it has and exits with 128 + the signal's number
//! (130, 143, 129). A second signal aborts at once (`_exit`), keeping what
//! was already flushed to disk.
//!
//! The handler only stores the signal's number in an atomic (and, the
//! second time, writes a fixed message and calls `_exit`): both are
//! async-signal-safe.

use crate::engine::{RunFault, Simulation};
use std::sync::atomic::{AtomicI32, Ordering};

/// The first signal received (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    if SIGNAL
        .compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst)
        .is_err()
    {
        let msg = b"\nsecond interrupt: aborting now; the rows flushed so far are kept\n";
        // SAFETY: write(2) and _exit(2) are async-signal-safe; the buffer is static.
        unsafe {
            libc::write(2, msg.as_ptr().cast(), msg.len());
            libc::_exit(128 + sig);
        }
    }
}

/// Installs the handler for SIGINT, SIGTERM and SIGHUP (idempotent).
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

/// The signal received, if any.
#[inline]
pub fn received() -> Option<i32> {
    match SIGNAL.load(Ordering::Relaxed) {
        0 => None,
        s => Some(s),
    }
}

/// The exit code for signal `sig`: 128 + its number.
pub fn exit_code(sig: i32) -> i32 {
    128 + sig
}

/// The name of a termination signal.
pub fn name(sig: i32) -> &'static str {
    match sig {
        libc::SIGINT => "SIGINT",
        libc::SIGTERM => "SIGTERM",
        libc::SIGHUP => "SIGHUP",
        _ => "a signal",
    }
}

/// Why a run stopped early.
pub enum Stop {
    /// A block's run-time fault.
    Fault(RunFault),
    /// SIGINT, SIGTERM or SIGHUP (its number).
    Interrupted(i32),
}

impl Stop {
    /// The status a manifest records for it: `fault: ...` or
    /// `interrupted by SIGINT`.
    pub fn status(&self) -> String {
        match self {
            Stop::Fault(fault) => format!("fault: {fault}"),
            Stop::Interrupted(sig) => format!("interrupted by {}", name(*sig)),
        }
    }
}

/// The message of a run interrupted by `sig` after `cycles` cycles of
/// `dt`, followed by `note` ([`written_note`]).
pub fn interrupted_message(sig: i32, cycles: usize, dt: f64, note: &str) -> String {
    format!(
        "interrupted at cycle {cycles} (t = {} s) by {}{note}",
        crate::engine::round_time(cycles as f64 * dt),
        name(sig)
    )
}

/// What is wrong with a run's log options, if anything (`fpiac run` and a
/// compiled binary refuse them alike): `every` (one row in N) must be at
/// least 1, and `--plots` needs recorded signals (`log_none` false) and
/// every cycle (`every` 1).
pub fn log_options_problem(log_none: bool, every: usize, plots: bool) -> Option<&'static str> {
    if every == 0 {
        Some("--log-every 0: keep one row in N needs N >= 1")
    } else if plots && log_none {
        Some("`--plots` needs recorded signals: drop `--log none`")
    } else if plots && every != 1 {
        Some("`--plots` draws every cycle: drop `--log-every`")
    } else {
        None
    }
}

/// A log larger than this (estimated) is announced before the run.
pub const BIG_LOG_BYTES: f64 = 1e9;
/// Estimated bytes of one value in the CSV (digits, sign, exponent, comma).
const BYTES_PER_VALUE: f64 = 20.0;

/// The warning a run (`fpiac run`, a compiled binary) prints before it
/// starts when its log, one row in `every`, would exceed
/// [`BIG_LOG_BYTES`] (estimated), with how to keep it smaller; `None`
/// otherwise.
pub fn big_log_warning(sim: &Simulation, every: usize) -> Option<String> {
    let rows = sim.cycles().div_ceil(every.max(1));
    let width = sim.recorder().columns().len() + 1;
    let bytes = rows as f64 * width as f64 * BYTES_PER_VALUE;
    (bytes > BIG_LOG_BYTES).then(|| {
        let keep = (bytes / BIG_LOG_BYTES).ceil() as usize * every;
        format!(
            "warning: the log will be about {:.1} GB ({rows} rows of {width} columns, ~{BYTES_PER_VALUE} bytes a value)\n  help: keep one row in N with `--log-every {keep}` (or more), record fewer signals with the graph's `log` list, or none with `--log none`",
            bytes / 1e9
        )
    })
}

/// Runs `sim` to its end, a fault, or a signal, whichever comes first;
/// `tick(cycle)` is called every 4096 cycles (a progress bar).
pub fn run(sim: &mut Simulation, tick: impl FnMut(usize)) -> Result<(), Stop> {
    run_with(sim, tick, Simulation::step)
}

/// [`run`] with each cycle taken by `step` (for example
/// [`Simulation::step_kernel`] with a compiled schedule).
pub fn run_with(
    sim: &mut Simulation,
    mut tick: impl FnMut(usize),
    mut step: impl FnMut(&mut Simulation) -> Result<(), RunFault>,
) -> Result<(), Stop> {
    install();
    while sim.cycle() < sim.cycles() {
        if let Some(sig) = received() {
            return Err(Stop::Interrupted(sig));
        }
        step(sim).map_err(Stop::Fault)?;
        if sim.cycle() % 4096 == 0 {
            tick(sim.cycle());
        }
    }
    Ok(())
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
