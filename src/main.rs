//! The `fpiac` command line: run, check and draw graphs, list blocks.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

// `outln!`, `out!` and `errln!` (printing that a closed pipe does not
// turn into a panic) for every module of the command line
#[macro_use]
extern crate fpiac;

mod cli;

fn main() {
    std::process::exit(cli::main());
}
