//! Printing for the command lines (`fpiac` and compiled binaries) that a
//! closed pipe does not turn into a panic: `outln!`, `out!`, `errln!`.

/// `println!` that does not panic when standard output is closed
/// (`fpiac blocks | head -1`): the reader has gone, nothing is left to say.
#[macro_export]
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

/// `print!` that does not panic when standard output is closed.
#[macro_export]
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($t)*);
    }};
}

/// `eprintln!` that does not panic when standard error is closed
/// (`fpiac run ... 2>&1 | head -1`): the run's files are written all the
/// same.
#[macro_export]
macro_rules! errln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}
