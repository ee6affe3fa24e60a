//! [`EveryLog`]: the in-memory [`SignalLog`] of one cycle in N, as a
//! streamed log keeps with `--log-every N`, for a host that wants the
//! rows of a run in memory (the Python package's `run(log_every=N)`).

use crate::engine::record::log::{Recorder, SignalLog};

/// An in-memory log keeping the cycles `k` with `k % every == 0` (counted
/// from the start, or from the last [`Recorder::clear`]): the rows a
/// [`StreamLog`](crate::engine::StreamLog) of the same `every` writes.
#[derive(Debug, Clone)]
pub struct EveryLog {
    log: SignalLog,
    every: usize,
    /// Cycles until the next one kept (0: the next one is).
    skip: usize,
}

impl EveryLog {
    /// A log of `columns` keeping one cycle in `every` (at least 1), with
    /// room for the rows of `cycles` cycles.
    pub fn new(columns: Vec<String>, every: usize, cycles: usize) -> EveryLog {
        let every = every.max(1);
        EveryLog {
            log: SignalLog::with_capacity(columns, cycles.div_ceil(every)),
            every,
            skip: 0,
        }
    }
}

impl Recorder for EveryLog {
    fn columns(&self) -> &[String] {
        self.log.columns()
    }
    #[inline]
    fn record(&mut self, t: f64, signals: &[f64], ranges: &[(usize, usize)]) {
        if self.skip == 0 {
            self.log.push_row(t, signals, ranges);
            self.skip = self.every;
        }
        self.skip -= 1;
    }
    fn clear(&mut self) {
        self.log.clear();
        self.skip = 0;
    }
    fn rows(&self) -> usize {
        self.log.rows()
    }
    fn memory(&self) -> Option<&SignalLog> {
        Some(&self.log)
    }
    fn take_memory(&mut self) -> Option<SignalLog> {
        self.log.take_memory()
    }
    fn clone_box(&self) -> Box<dyn Recorder> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_one_cycle_in_n_from_the_first() {
        let mut log = EveryLog::new(vec!["x".into()], 3, 7);
        for k in 0..7 {
            log.record(k as f64, &[10.0 * k as f64], &[(0, 1)]);
        }
        let kept = log.memory().map(SignalLog::time);
        assert_eq!(kept, Some(vec![0.0, 3.0, 6.0]));
        assert_eq!(
            log.memory().and_then(|l| l.column("x")),
            Some(vec![0.0, 30.0, 60.0])
        );
        log.clear();
        log.record(9.0, &[1.0], &[(0, 1)]);
        assert_eq!(log.rows(), 1);
        let taken = log.take_memory().map(|l| l.values().to_vec());
        assert_eq!(taken, Some(vec![9.0, 1.0]));
        assert_eq!((log.rows(), log.columns().len()), (0, 1));
    }
}
