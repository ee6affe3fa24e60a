//! The moments at which the kill tests send SIGKILL: a small deterministic
//! generator (xorshift64), so that a failing moment can be replayed.

/// A sequence of kill moments from a non-zero seed.
pub struct Moments(pub u64);

impl Moments {
    /// The next moment, in milliseconds, in `lo..hi`.
    pub fn next_ms(&mut self, lo: u64, hi: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + self.0 % (hi - lo)
    }
}
