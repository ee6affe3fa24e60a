//! Progress bars on stderr, only when stderr is a terminal (in a batch job
//! or a pipe: nothing), and for a run only once it has lasted a second.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// A run shows its bar after this long.
const DELAY: Duration = Duration::from_secs(1);

/// The progress of `fpiac run`: cycles, simulated time, rate, ETA.
pub struct RunProgress {
    start: Instant,
    cycles: usize,
    dt: f64,
    terminal: bool,
    bar: Option<ProgressBar>,
}

impl RunProgress {
    /// For a run of `cycles` cycles of `dt` seconds.
    pub fn new(cycles: usize, dt: f64) -> Self {
        RunProgress {
            start: Instant::now(),
            cycles,
            dt,
            terminal: std::io::stderr().is_terminal(),
            bar: None,
        }
    }

    /// Cycle `k` is done.
    pub fn tick(&mut self, k: usize) {
        if !self.terminal {
            return;
        }
        if self.bar.is_none() && self.start.elapsed() >= DELAY {
            let pb = ProgressBar::new(self.cycles as u64);
            if let Ok(style) = ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {human_pos}/{human_len} cycles, t = {msg} s, {per_sec}, ETA {eta}",
            ) {
                pb.set_style(style.progress_chars("=> "));
            }
            self.bar = Some(pb);
        }
        if let Some(pb) = &self.bar {
            pb.set_position(k as u64);
            pb.set_message(format!("{:.3}", k as f64 * self.dt));
        }
    }

    /// Removes the bar.
    pub fn finish(&mut self) {
        if let Some(pb) = self.bar.take() {
            pb.finish_and_clear();
        }
    }
}

/// The progress of a sweep: runs done of the total, stopped runs, ETA.
pub fn sweep_bar(total: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(total);
    if let Ok(style) = ProgressStyle::with_template(
        "{elapsed_precise} [{bar:30}] {human_pos}/{human_len} runs, {msg}, {per_sec}, ETA {eta}",
    ) {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_message("0 stopped");
    pb
}
