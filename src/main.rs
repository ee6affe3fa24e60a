//! The `fpiac` command line: run, check and draw graphs, list blocks.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

/// `println!` that does not panic when standard output is closed
/// (`fpiac blocks | head -1`): the reader has gone, nothing is left to say.
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

/// `print!` that does not panic when standard output is closed.
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($t)*);
    }};
}

/// `eprintln!` that does not panic when standard error is closed
/// (`fpiac run ... 2>&1 | head -1`): the run's files are written all the
/// same.
macro_rules! errln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

mod cli;

fn main() {
    std::process::exit(cli::main());
}
