//! [`Terminal`]: the command line's [`RunHooks`]: the report's lines on
//! standard output, warnings on standard error, and a progress bar there
//! when it is a terminal ([`crate::progress::RunProgress`]).

use super::RunHooks;
use crate::progress::RunProgress;

/// Prints what a run says, as `fpiac run` and a compiled binary do.
#[derive(Default)]
pub struct Terminal {
    progress: Option<RunProgress>,
}

impl RunHooks for Terminal {
    fn line(&mut self, line: &str) {
        crate::outln!("{line}");
    }

    fn warning(&mut self, warning: &str) {
        crate::errln!("{warning}");
    }

    fn start(&mut self, cycles: usize, dt: f64) {
        self.progress = Some(RunProgress::new(cycles, dt));
    }

    fn tick(&mut self, cycle: usize) {
        if let Some(p) = &mut self.progress {
            p.tick(cycle);
        }
    }

    fn stop(&mut self) {
        if let Some(mut p) = self.progress.take() {
            p.finish();
        }
    }
}
