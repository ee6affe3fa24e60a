//! Progress bars on stderr for the command lines (`fpiac` and compiled
//! binaries), only when stderr is a terminal (in a batch job or a pipe:
//! nothing), and for a run only once it has lasted a second.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// A run shows its bar after this long.
const DELAY: Duration = Duration::from_secs(1);

/// The progress of a run (`fpiac run`, a compiled binary): cycles,
/// simulated time, rate, ETA.
pub struct RunProgress {
    start: Instant,
    dt: f64,
    terminal: bool,
    shown: bool,
    bar: Option<ProgressBar>,
}

impl RunProgress {
    /// For a run of `cycles` cycles of `dt` seconds. The bar counts from
    /// now but draws nothing before a second has passed.
    pub fn new(cycles: usize, dt: f64) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = terminal.then(|| {
            let pb =
                ProgressBar::with_draw_target(Some(cycles as u64), ProgressDrawTarget::hidden());
            if let Ok(style) = ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {human_pos}/{human_len} cycles, {msg}, ETA {eta}",
            ) {
                pb.set_style(style.progress_chars("=> "));
            }
            pb
        });
        RunProgress {
            start: Instant::now(),
            dt,
            terminal,
            shown: false,
            bar,
        }
    }

    /// Cycle `k` is done.
    pub fn tick(&mut self, k: usize) {
        let Some(pb) = &self.bar else { return };
        let elapsed = self.start.elapsed();
        if !self.shown && self.terminal && elapsed >= DELAY {
            pb.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        pb.set_position(k as u64);
        if self.shown {
            pb.set_message(format!(
                "t = {:.1} s simulated, {:.0} cycles/s",
                k as f64 * self.dt,
                k as f64 / elapsed.as_secs_f64()
            ));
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
        "{elapsed_precise} [{bar:30}] {human_pos}/{human_len} runs, {msg}, ETA {eta}",
    ) {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_message("0 stopped");
    pb
}
