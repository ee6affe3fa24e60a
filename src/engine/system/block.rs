//! The [`Block`] trait: what every block of a graph implements.
//!
//! The semantics every block obeys are in the documentation of
//! [`crate::engine`].

use crate::engine::system::compiled_form::CompiledForm;
use crate::engine::system::io::{Inputs, Outputs};
use crate::engine::system::port::{InputPort, OutputPort};
use crate::engine::system::signal::Signal;
use std::fmt;

/// Where the simulation is: the cycle index, its time and the cycle length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    /// Cycle index `k`, from 0.
    pub k: usize,
    /// Time of the cycle, `t = k*dt` (s).
    pub t: f64,
    /// Length of a digital cycle (s).
    pub dt: f64,
}

impl Cycle {
    /// Cycle `k` of a run with cycle length `dt`.
    pub fn new(k: usize, dt: f64) -> Self {
        Cycle {
            k,
            t: k as f64 * dt,
            dt,
        }
    }

    /// The cycle a block of rate `rate` sees in this base cycle, if it runs
    /// in it (`k % rate == 0`): its own index `k / rate`, the same time,
    /// and its period as `dt`. Rate 1 is this cycle itself, bit for bit.
    #[inline(always)]
    pub fn at_rate(&self, rate: usize) -> Option<Cycle> {
        if rate == 1 {
            Some(*self)
        } else if self.k % rate == 0 {
            Some(Cycle {
                k: self.k / rate,
                t: self.t,
                dt: period(self.dt, rate),
            })
        } else {
            None
        }
    }
}

/// A run-time fault raised by a block: a domain error, a singular system, a
/// norm beyond what a law allows. The engine adds the block name, the cycle
/// and the time.
#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    /// What went wrong, in the block's terms.
    pub message: String,
}

impl Fault {
    /// A fault with the given message.
    pub fn new(message: impl Into<String>) -> Self {
        Fault {
            message: message.into(),
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// An invalid parameter value, found when the graph is checked.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParamProblem {
    /// The parameter's name as written in graph files (`lambda`, `model.m1`).
    pub param: String,
    /// What is wrong with it, and the fix where one is obvious.
    pub message: String,
    /// For a problem with one character of a string parameter (a syntax
    /// error in a formula): the byte offset of that character in the
    /// string's value, which the graph loader turns into the file's line
    /// and column (escapes and raw strings allowed for). `None`: the
    /// problem is about the whole value.
    pub offset: Option<usize>,
}

impl fmt::Display for ParamProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter `{}`: {}", self.param, self.message)
    }
}

impl std::error::Error for ParamProblem {}

impl ParamProblem {
    /// A problem with parameter `param`.
    pub fn new(param: impl Into<String>, message: impl Into<String>) -> Self {
        ParamProblem {
            param: param.into(),
            message: message.into(),
            offset: None,
        }
    }

    /// The same problem, about the character at byte `offset` of the
    /// parameter's string value ([`ParamProblem::offset`]).
    pub fn with_offset(mut self, offset: usize) -> Self {
        self.offset = Some(offset);
        self
    }
}

/// What a block is told when a graph is built: the cycle length and the
/// resolved types of its inputs, in declaration order.
#[derive(Debug, Clone, Copy)]
pub struct Setup<'a> {
    /// Length of a digital cycle (s).
    pub dt: f64,
    /// The type of each input port, as resolved from the wires.
    pub inputs: &'a [Signal],
}

/// A block of a controller graph.
///
/// See the [engine documentation](crate::engine) for the evaluation order. `output`
/// takes `&mut self` so that a block can use preallocated scratch space, but
/// it must not change the block's *state*: only `update` does.
///
/// Direct feedthrough is declared per input ([`InputPort::feedthrough`]): an
/// input that `output` reads is a same-cycle dependency; one read only by
/// `update` ([`InputPort::update_only`]) is not, and a wire into it may
/// close a loop. By default an input is direct when any output is declared
/// feedthrough ([`OutputPort::feedthrough`]), since `output` computes all
/// outputs at once. A block with a state output and a feedthrough output
/// can therefore sit in a loop through an input it reads only in `update`
/// (the algebraic-loop error says which inputs are direct).
#[typetag::serde]
pub trait Block: BlockClone + fmt::Debug + Send + Sync {
    /// The input ports, in order. Called at load time only.
    fn inputs(&self) -> Vec<InputPort>;

    /// The output ports, in order, given the types of the inputs inferred so
    /// far (`None` where not yet known). Return `signal: None` for an output
    /// whose type depends on an input that is still unknown. An `Err` names
    /// an input port and what is wrong with its type. Called at load time
    /// only.
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem>;

    /// Checks parameter values (`lambda > 0`, matching vector lengths, ...).
    fn check_parameters(&self) -> Vec<ParamProblem> {
        Vec::new()
    }

    /// Allocates state and scratch space for the resolved input types and
    /// `dt`, then resets. Called once when the graph is built; this is where
    /// a block may allocate. An `Err` is a parameter value that cannot work
    /// with these inputs (the problem names the parameter). By default
    /// nothing (a block without state or scratch space).
    fn prepare(&mut self, _setup: &Setup<'_>) -> Result<(), ParamProblem> {
        Ok(())
    }

    /// What makes the block's discretisation unstable at its own `period`
    /// (s: the graph's `dt` times the block's rate), each problem naming
    /// the parameter and the limit (a chain filter's Euler step at
    /// `lambda T >= 2`). Warned about before a run and by `fpiac check`,
    /// not refused: the graph is valid, its run diverges. Asked once the
    /// graph is built. Empty, the default: no such limit.
    fn stability(&self, period: f64) -> Vec<ParamProblem> {
        let _ = period;
        Vec::new()
    }

    /// What makes the block slow or big to evaluate (a model of thousands
    /// of bodies), each problem naming the parameter and saying the cost.
    /// Warned about before the graph is checked and built (`fpiac check`,
    /// `fpiac run`), not refused. Asked of the block as loaded, before its
    /// parameters are checked. Empty, the default.
    fn size_warnings(&self) -> Vec<ParamProblem> {
        Vec::new()
    }

    /// Restores the initial state (cycle 0). Must not allocate. By default
    /// nothing (a block without state).
    fn reset(&mut self) {}

    /// Computes the outputs of cycle `cycle` from the state and, for
    /// feedthrough outputs, the inputs. Must not allocate on success.
    fn output(&mut self, cycle: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault>;

    /// Advances the state from cycle `k` to `k + 1` using the inputs of
    /// cycle `k`. Must not allocate on success. The default does nothing
    /// (stateless blocks).
    fn update(&mut self, cycle: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        let _ = (cycle, u);
        Ok(())
    }

    /// Whether the block has a state, that is whether [`Block::update`]
    /// does anything. The engine calls `update` only on blocks that return
    /// `true`, which is the default and always correct; stateless blocks
    /// return `false` to save the call. Asked once, when the graph is built.
    fn has_state(&self) -> bool {
        true
    }

    /// Where parameter `param`, as `--set BLOCK.PARAM=VALUE` (a subsystem's
    /// `set:`, a sweep's grid) names it, lives in the block's document,
    /// when not at its own name: the dotted path to use instead (a block
    /// with a map of named parameters says `parameters.gamma` for
    /// `gamma`). `None`, the default: at its own name. Asked when an
    /// override is applied.
    fn param_path(&self, param: &str) -> Option<String> {
        let _ = param;
        None
    }

    /// The parameters that [`Block::param_path`] places elsewhere in the
    /// document (a formula's `gamma`), listed beside the block's own fields
    /// when an override names a parameter the block does not have. Empty,
    /// the default.
    fn named_params(&self) -> Vec<String> {
        Vec::new()
    }

    /// How a compiled graph (`fpiac::codegen`) holds this prepared block:
    /// by its type with fixed sizes, model and structural parameters
    /// ([`CompiledForm`]). `None`, the default, for a block held as its own
    /// type (one that is not generic). Asked once, when a graph is compiled
    /// and when a compiled graph starts.
    fn compiled_form(&self) -> Option<&dyn CompiledForm> {
        None
    }
}

/// A problem with the type of one of a block's input ports.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PortProblem {
    /// The input port's name.
    pub port: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for PortProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "input `{}`: {}", self.port, self.message)
    }
}

impl std::error::Error for PortProblem {}

impl PortProblem {
    /// A problem with input port `port`.
    pub fn new(port: impl Into<String>, message: impl Into<String>) -> Self {
        PortProblem {
            port: port.into(),
            message: message.into(),
        }
    }
}

/// Cloning of boxed blocks (sweeps and resets of a graph need copies), and
/// recovering a boxed block's concrete type (a compiled schedule holds its
/// blocks by type, see [`Kernel`](crate::engine::run::kernel::Kernel)).
pub trait BlockClone {
    /// A boxed copy of this block.
    fn clone_box(&self) -> Box<dyn Block>;
    /// The block as [`Any`](std::any::Any), for
    /// [`Box::downcast`](Box::downcast) to its concrete type.
    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any>;
}

impl<T: Block + Clone + 'static> BlockClone for T {
    fn clone_box(&self) -> Box<dyn Block> {
        Box::new(self.clone())
    }
    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any> {
        self
    }
}

impl Clone for Box<dyn Block> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// One parameter of a block or model type, as `fpiac blocks` and `fpiac
/// models` list it: the single source of the listings' parameter facts (a
/// test checks that every listed name is a field of the type's serialized
/// example and the other way round).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParamInfo {
    /// The parameter's name in graph files.
    pub name: &'static str,
    /// Its unit (`"m"`, `"1/s"`, `"units of the signal"`), or `""` for a
    /// number without one, a flag, an index or a choice.
    pub unit: &'static str,
    /// The valid values as the type's `check_parameters` enforces them,
    /// written to follow the name: `"in [0, 1]"`, `"> 0"`, `"in 1..=16"`.
    pub range: &'static str,
    /// The value taken when the parameter is omitted (`None`: required).
    pub default: Option<&'static str>,
    /// What it means, in the paper's vocabulary.
    pub meaning: &'static str,
}

impl ParamInfo {
    /// A required parameter.
    pub const fn new(
        name: &'static str,
        unit: &'static str,
        range: &'static str,
        meaning: &'static str,
    ) -> Self {
        ParamInfo {
            name,
            unit,
            range,
            default: None,
            meaning,
        }
    }

    /// The same parameter, optional with the given default.
    pub const fn or(self, default: &'static str) -> Self {
        ParamInfo {
            default: Some(default),
            ..self
        }
    }

    /// One line of a listing: `lambda_a in [0, 1] (default 1): meaning`,
    /// with the unit in brackets after the range when there is one.
    pub fn line(&self) -> String {
        let mut s = format!("{} {}", self.name, self.range);
        if !self.unit.is_empty() {
            s.push_str(&format!(" [{}]", self.unit));
        }
        if let Some(d) = self.default {
            s.push_str(&format!(" (default {d})"));
        }
        s.push_str(": ");
        s.push_str(self.meaning);
        s
    }
}

/// The registration of a block type, listed by `fpiac blocks`.
///
/// Submitted with [`crate::register_block!`].
pub struct BlockInfo {
    /// The type name used in graph files (the typetag name).
    pub name: &'static str,
    /// One line: what the block is, with its paper equation number.
    pub summary: &'static str,
    /// A typical instance, to show parameters and ports.
    pub example: fn() -> Box<dyn Block>,
    /// Every parameter, with its unit, valid range and meaning.
    pub params: &'static [ParamInfo],
    /// How the ports depend on the parameters (`""` when they do not): the
    /// listing shows the example's ports only.
    pub ports: &'static str,
}

inventory::collect!(BlockInfo);

/// Every registered block type, sorted by name.
pub fn registered_blocks() -> Vec<&'static BlockInfo> {
    let mut all: Vec<&'static BlockInfo> = inventory::iter::<BlockInfo>.into_iter().collect();
    all.sort_by_key(|b| b.name);
    all
}

/// Registers a block type for `fpiac blocks`:
/// `register_block!(Gain, "y = k u", || Box::new(Gain { k: 2.0 }), params: [ParamInfo::new("k", "", "finite", "the factor")])`,
/// with an optional `ports: "..."` after the parameters when the ports
/// depend on them. The three-argument form lists no parameters (a test of
/// the crate then fails for a block that has some).
#[macro_export]
macro_rules! register_block {
    ($ty:ident, $summary:expr, $example:expr $(,)?) => {
        $crate::register_block!($ty, $summary, $example, params: [], ports: "");
    };
    ($ty:ident, $summary:expr, $example:expr, params: [$($p:expr),* $(,)?] $(,)?) => {
        $crate::register_block!($ty, $summary, $example, params: [$($p),*], ports: "");
    };
    ($ty:ident, $summary:expr, $example:expr, params: [$($p:expr),* $(,)?], ports: $ports:expr $(,)?) => {
        $crate::inventory::submit! {
            $crate::engine::BlockInfo {
                name: stringify!($ty),
                summary: $summary,
                example: $example,
                params: &[$($p),*],
                ports: $ports,
            }
        }
    };
}

/// The period of a block that runs every `rate` base cycles of `dt`: `dt`
/// itself for rate 1 (bit for bit), else `rate * dt`.
pub(crate) fn period(dt: f64, rate: usize) -> f64 {
    if rate == 1 { dt } else { rate as f64 * dt }
}
