//! The engine: loading graph files, checking them, ordering the blocks,
//! running the cycles and logging the signals. It knows nothing about any
//! particular block: blocks come in through the [`Block`] trait.

mod block;
mod build;
mod dot;
mod endpoint;
mod error;
mod graph;
mod log;
mod overrides;
mod parse;
mod port;
mod probe;
mod schedule;
mod signal;
mod simulation;
mod source;

pub use block::{
    Block, BlockClone, BlockInfo, Cycle, Fault, ParamProblem, PortProblem, Setup, registered_blocks,
};
pub use error::{LoadError, Problem, closest};
pub use graph::{Graph, NamedBlock, Wire};
pub use log::{SignalLog, write_atomically, write_number};
pub use port::{InputPort, Inputs, OutputPort, Outputs};
pub use probe::Probe;
pub use signal::{Kind, Signal};
pub use simulation::{RunFault, Simulation, round_time};
pub use source::Source;

impl Graph {
    /// Checks the graph and compiles it into a runnable [`Simulation`].
    /// Every problem found is reported, not only the first.
    pub fn build(&self) -> Result<Simulation, LoadError> {
        build::build(self)
    }
}
