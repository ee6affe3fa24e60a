//! The engine: loading graph files, checking them, ordering the blocks,
//! running the cycles and logging the signals. It knows nothing about any
//! particular block: blocks come in through the [`Block`] trait.
//!
//! # Discrete-time semantics (docs/SPECIFICATION.md §2)
//!
//! Time advances in digital cycles of length `dt`; cycle `k` has time
//! `t_k = k*dt`, `k = 0, 1, ..., N-1`. A block has parameters (fixed after
//! loading), a state (changed only by [`Block::update`]), input ports and
//! output ports. In every cycle the engine
//!
//! 1. calls [`Block::output`] of every block, in an order in which each
//!    *feedthrough* output is computed after every output it reads (a block
//!    computes all its outputs in one call, so if any of them is
//!    feedthrough, all its inputs must be ready), then
//! 2. calls [`Block::update`] of every block with the inputs of cycle `k`
//!    (blocks whose [`Block::has_state`] is `false` are skipped).
//!
//! After step 1 every output is checked: a value that is not finite, or
//! that reaches the graph's `divergence_bound`, stops the run with a fault
//! naming the first such block in the order of step 1 (if a block raises a
//! fault of its own, such an output of a block computed before it is
//! reported instead, as the likely cause). Nothing of the faulty cycle is
//! recorded.
//!
//! An output that is not feedthrough depends on the state only, so it can be
//! computed before its block's inputs are known: such outputs (a `Delay`, a
//! `Plant`) break feedback loops. A loop made only of feedthrough outputs is
//! an *algebraic loop* and is rejected at load time.
//!
//! What does a delay output at cycle 0? Its `initial` value: the state it was
//! reset to. This is the semantics of Simulink's discrete sample time and of
//! Drake's discrete systems.
//!
//! # Sample rates (what runs when, what is held)
//!
//! `dt` is the *base* cycle. A graph may give blocks or subsystems a rate,
//! `rates: {"controller": 10, "planner": 100}`: an integer `N >= 1`, the
//! block runs every `N` base cycles. In base cycle `k` a block of rate `N`
//! computes its outputs (step 1) and its update (step 2) only if
//! `k % N == 0`; it then sees the [`Cycle`] `k / N` (its own cycle index),
//! at time `t = k dt`, with `Cycle.dt = N dt`, and it was prepared with
//! [`Setup::dt`] `= N dt`, its own period. In the other cycles its outputs
//! keep their last values (a zero-order hold) and its state does not change.
//! Readers of a slow block see the held value; a slow block reading a fast
//! one samples it at its own instants. Inside a subsystem of rate `N`, an
//! inner rate `M` means every `N M` base cycles. The order of step 1 is the
//! same in every cycle; the log has one row per base cycle. Rates are
//! checked at load time (integers, `>= 1`, naming a block of that graph)
//! and can be set like parameters: `--set rates.controller=20`.
//!
//! # Subsystems
//!
//! A graph file that declares `inputs` and `outputs` can be used as a
//! block of another graph (see [`Subsystem`]). Subsystems are flattened
//! when the graph is built: inner blocks become blocks named by their dotted
//! paths (`controller.deformation`), everywhere a name appears (`--set`,
//! `log`, CSV columns, sweeps, faults, `fpiac check`), so a graph with
//! subsystems runs exactly as the same graph written flat, checked by the
//! same rules (feedthrough and algebraic loops included).
//!
//! # Continuous plants
//!
//! Integration is the plant's business, not the engine's: a
//! [`Plant`](crate::blocks::Plant) advances over its period by `substeps`
//! steps of its [`PlantIntegrator`](crate::blocks::PlantIntegrator) (Euler, as the
//! paper, semi-implicit Euler or RK4) with its input held. A plant of rate 1
//! on a fine base cycle, with a controller subsystem of rate `N`, is a
//! sampled-data system: the controller samples the plant every `N dt` and
//! holds its force in between.
//!
//! # Where errors point
//!
//! Every position in an error (the line of a block, a parameter, a wire, a
//! log entry, the block around a parse error, the parameter whose value has
//! the wrong kind) comes from the RON parser: [`Spans`] walks the file with
//! `ron` and records where it read each key and string, so text in comments
//! or strings that looks like a block never moves an error. `--set` values,
//! `--grid` lists, subsystem `set` values and graph files are all read by
//! the same parser with the same options.
//!
//! # Writing a block
//!
//! A block type is a serde struct of its parameters (with
//! `#[serde(deny_unknown_fields)]`) plus skipped state fields, registered with
//! `#[typetag::serde]` on its `impl Block` so that graph files can name it, and
//! with [`crate::register_block!`] so that `fpiac blocks` lists it. A crate
//! outside fpiac does the same.

// The layers, each importing only those before it in this list (no file
// imports one of a later layer, and no two files import each other):
// - text: RON's options, positions in a file's text, problems found in it;
// - system: signals, ports, the Block trait, graphs and subsystems;
// - load: reading graph files, their paths, sections and overrides;
// - record: the in-memory log and the streamed CSV;
// - run: the simulation, compiled kernels, one block alone, faults;
// - check: flattening, wiring, types, loops, schedule, compiling;
// - export: Graphviz.
mod check;
mod export;
mod load;
mod record;
mod run;
mod system;
mod text;

pub use load::paths::{PathField, Resolved, from_str_in, normalize, relative_to, resolve_paths};
pub use load::section::{SectionInfo, parse_section, registered_sections};
pub use record::every::EveryLog;
pub use record::log::{Recorder, SignalLog, write_atomically, write_number};
pub use record::stream::{FLUSH_BYTES, FLUSH_INTERVAL, StreamLog, partial_path};
pub use run::fault::{RunFault, all_below, round_time};
pub use run::kernel::{BlockLayout, Kernel, KernelFault, Layout};
pub use run::parameters::SetError;
pub use run::probe::{Probe, ProbeError};
pub use run::simulation::{Simulation, run_summary};
pub use system::block::{
    Block, BlockClone, BlockInfo, Cycle, Fault, ParamInfo, ParamProblem, PortProblem, Setup,
    registered_blocks,
};
pub use system::compiled_form::{CompiledForm, GenericArg, RustType, StructureSource};
pub use system::endpoint::{Endpoint, EndpointError};
pub use system::graph::{Graph, NamedBlock, Node, Rate, Subsystem, Wire};
pub use system::io::{Inputs, Outputs};
pub use system::port::{InputPort, OutputPort};
pub use system::signal::{Kind, Signal};
pub use system::structure::{FormError, FromPrepared, RunTime, Structure};
pub use text::error::{LoadError, Problem, ProblemKind, closest, count};
pub use text::ron::ron_options;
pub use text::source::Source;
#[cfg(feature = "sweep")]
pub(crate) use text::spans;
pub use text::spans::{ListError, Part, Spans};

impl Graph {
    /// Checks the graph and compiles it into a runnable [`Simulation`].
    /// Every problem found is reported, not only the first.
    pub fn build(&self) -> Result<Simulation, LoadError> {
        check::build::build(self)
    }
}
