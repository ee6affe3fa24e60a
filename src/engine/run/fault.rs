//! [`RunFault`]: what stops a run, and the check of every output every
//! cycle that finds a divergence ([`all_below`]).

use std::fmt;

/// Whether every value of `v` is below `limit` in absolute value (NaN is
/// not, and with `limit = inf` neither is an infinity): the check of every
/// output in every cycle. No branch per value: the loop vectorises (and
/// unrolls, for a length known at compile time: [`Kernel::all_below`](crate::engine::run::kernel::Kernel::all_below)).
#[inline]
pub fn all_below(v: &[f64], limit: f64) -> bool {
    v.iter().fold(true, |ok, x| ok & (x.abs() < limit))
}

/// A run-time fault: which block, when, and what. The signals recorded
/// before the faulty cycle are kept.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFault {
    /// Name of the block that failed.
    pub block: String,
    /// Its type.
    pub block_type: &'static str,
    /// The cycle in which it failed.
    pub cycle: usize,
    /// The time of that cycle (s).
    pub time: f64,
    /// What went wrong.
    pub message: String,
}

impl fmt::Display for RunFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "run-time fault in block `{}` ({}) at cycle {} (t = {} s): {}",
            self.block,
            self.block_type,
            self.cycle,
            round_time(self.time),
            self.message
        )
    }
}

impl std::error::Error for RunFault {}

/// `t` rounded to 1e-9 s, so that `k*dt` prints as `0.071`, not
/// `0.07100000000000001`.
pub fn round_time(t: f64) -> f64 {
    (t * 1e9).round() / 1e9
}
