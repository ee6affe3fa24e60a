//! Command-line parsing and the subcommands.

mod blocks;
mod compile;
mod dynamics;
mod error;
mod figures;
mod models;
mod new;
mod resume;
mod run;
mod sweep;

use clap::{Parser, Subcommand};
use fpiac::engine::{Graph, LoadError};
use std::path::PathBuf;

pub use error::EXIT_INPUT;

#[derive(Parser)]
#[command(
    name = "fpiac",
    version,
    about = "Fixed-point-iteration adaptive control as typed block graphs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Options shared by the commands that load a graph.
#[derive(clap::Args)]
struct GraphArgs {
    /// The RON graph file.
    graph: PathBuf,
    /// Set a parameter: BLOCK.PARAM=RON_VALUE (repeatable), e.g.
    /// `--set deformation.adaptive=false` or `--set desired.a=5.0`.
    #[arg(long = "set", value_name = "BLOCK.PARAM=VALUE")]
    set: Vec<String>,
    /// Override the simulated duration (s).
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Override the cycle time (s).
    #[arg(long, allow_negative_numbers = true)]
    dt: Option<f64>,
}

#[derive(Subcommand)]
enum Command {
    /// Run a graph; write its signals as CSV and what the run was
    /// (signals.manifest.ron).
    Run(run::RunArgs),
    /// Run a graph over a grid of parameters, in parallel; write sweep.csv
    /// and sweep.manifest.ron (`fpiac sweep merge ... --map X,Y` joins
    /// shards and redraws a map without running).
    Sweep(Box<sweep::SweepArgs>),
    /// Regenerate every figure panel and both stability maps (docs/figures).
    Figures(figures::FiguresArgs),
    /// Check a graph and print its schedule.
    Check {
        #[command(flatten)]
        graph: GraphArgs,
    },
    /// Print a graph in Graphviz DOT syntax.
    Dot {
        #[command(flatten)]
        graph: GraphArgs,
    },
    /// Write a graph file that runs at once, from a template: `fpiac new
    /// robot URDF --out my_robot.ron` (FPIAC on the robot of a URDF file),
    /// `pid`, `figure13` (the Fig. 13 controller around a plant of your
    /// own), `empty`.
    New(new::NewArgs),
    /// List every registered block type with its parameters and ports.
    Blocks,
    /// List every model type (`model:` of Plant, InverseDynamics) with its parameters.
    Models,
    /// Print a model's M(q) and h(q, qd) at one state as JSON.
    Dynamics(dynamics::DynamicsArgs),
    /// Write a Cargo project whose binary runs the graph compiled: its
    /// blocks by type, called in schedule order (run's options, the same CSV).
    Compile(compile::CompileArgs),
}

/// `n` and the noun, in the plural unless `n` is 1: `1 run`, `2 runs`.
pub(crate) fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// Loads the graph and applies `--set`, `--duration` and `--dt`.
fn load(args: &GraphArgs) -> Result<Graph, LoadError> {
    load_with(args, &args.set)
}

/// [`load`] with the given `--set` list instead of the arguments' own.
fn load_with(args: &GraphArgs, sets: &[String]) -> Result<Graph, LoadError> {
    Graph::load_with(&args.graph, sets, args.duration, args.dt)
}

/// `fpiac check`: the graph's schedule.
fn check(graph: &GraphArgs) -> Result<(), error::CliError> {
    let g = load(graph)?;
    let big = fpiac::run::big_graph_warning(&g);
    for w in big.into_iter().chain(fpiac::run::size_warnings(&g)) {
        errln!("{w}");
    }
    let sim = g.build()?;
    for w in sim.stability_warnings() {
        errln!("{w}");
    }
    outln!(
        "{}: ok ({} blocks, {} cycles of {} s)",
        sim.name(),
        sim.schedule().len(),
        sim.cycles(),
        sim.dt()
    );
    let types: std::collections::HashMap<&str, &str> = sim.blocks().collect();
    outln!("schedule (outputs computed in this order each cycle):");
    for (i, b) in sim.schedule().iter().enumerate() {
        outln!("  {:>3}. {b} ({})", i + 1, types[b]);
    }
    Ok(())
}

/// Runs the command line; returns the exit code.
pub fn main() -> i32 {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Sweep(args) => sweep::main(*args),
        Command::Figures(args) => figures::main(args),

        Command::Check { graph } => error::finish(check(&graph)),
        Command::Dot { graph } => error::finish(
            load(&graph)
                .map(|g| out!("{}", g.to_dot()))
                .map_err(Into::into),
        ),
        Command::Dynamics(args) => dynamics::main(args),
        Command::Compile(args) => compile::main(&args),
        Command::New(args) => new::main(&args),
        Command::Blocks => {
            blocks::list();
            0
        }
        Command::Models => {
            models::list();
            0
        }
    }
}
