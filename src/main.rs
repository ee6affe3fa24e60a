//! The `fpiac` command line: run, check and draw graphs, list blocks.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod cli;

fn main() {
    std::process::exit(cli::main());
}
