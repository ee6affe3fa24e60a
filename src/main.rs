//! The `fpiac` command line: run, check and draw graphs, list blocks.

mod cli;

fn main() {
    std::process::exit(cli::main());
}
