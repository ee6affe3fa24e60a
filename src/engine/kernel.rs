//! [`Kernel`]: a graph's block calls compiled into straight code, run by
//! [`Simulation::step_kernel`](super::Simulation::step_kernel), and the
//! [`Layout`] it is compiled for.
//!
//! The engine calls a graph's blocks through `Box<dyn Block>` in a loop
//! over its schedule. A kernel makes the same calls, in the same order,
//! over the same signal buffer, on blocks it holds by their concrete types
//! (generated code, see `fpiac::codegen`). The simulation around it keeps
//! everything else: the cycle, the check of every output, the record, the
//! faults and their messages. So a kernel computes what the engine
//! computes, bit for bit, as long as it is made for the simulation's
//! [`Layout`].

use super::block::{Cycle, Fault};

/// A fault raised by a block called from a [`Kernel`].
#[derive(Debug, Clone, PartialEq)]
pub struct KernelFault {
    /// The block, in graph order (as [`Layout::blocks`]).
    pub block: usize,
    /// For a fault of the output phase, the block's position in the
    /// schedule ([`Layout::order`]): a non-finite output of a block before
    /// it is reported instead, as the engine does. `None` in the update
    /// phase.
    pub position: Option<usize>,
    /// The block's fault.
    pub fault: Fault,
}

/// The calls of one cycle of a graph, made without dynamic dispatch: the
/// blocks' outputs in schedule order, then their updates, each block run
/// only in the base cycles of its rate ([`Cycle::at_rate`]).
pub trait Kernel {
    /// Computes every scheduled block's outputs of base cycle `base` into
    /// `signals` (the simulation's signal buffer, laid out as
    /// [`Layout`]). Stops at the first fault.
    fn outputs(&mut self, base: &Cycle, signals: &mut [f64]) -> Result<(), KernelFault>;
    /// Advances every block with a state with the inputs of `base`.
    fn updates(&mut self, base: &Cycle, signals: &[f64]) -> Result<(), KernelFault>;
    /// Restores every block's initial state (cycle 0).
    fn reset(&mut self);

    /// Whether every signal is below `limit` in absolute value: the check
    /// of every output after the output phase, [`all_below`](super::all_below)
    /// (a generated kernel calls it on its buffer of known length, so that
    /// the loop unrolls).
    #[inline]
    fn all_below(&self, signals: &[f64], limit: f64) -> bool {
        super::all_below(signals, limit)
    }
}

/// A built simulation's structure, in graph order: what a compiled
/// [`Kernel`] fixes and checks before it runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// Length of the signal buffer.
    pub signal_len: usize,
    /// Every block, in graph order.
    pub blocks: Vec<BlockLayout>,
    /// The schedule: block indices in output order.
    pub order: Vec<usize>,
    /// The blocks with a state, updated in this order.
    pub stateful: Vec<usize>,
}

/// One block of a [`Layout`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BlockLayout {
    /// Its flat (dotted) name.
    pub name: String,
    /// Its type's name in graph files.
    pub type_name: String,
    /// Per input port, its `(start, end)` in the signal buffer.
    pub inputs: Vec<(usize, usize)>,
    /// Its outputs, `(start, end)` in the signal buffer.
    pub out: (usize, usize),
    /// Per output port, its `(start, end)` relative to `out.0`.
    pub outputs: Vec<(usize, usize)>,
    /// It runs every `rate` base cycles.
    pub rate: usize,
    /// Whether it reads its own outputs (then it writes them into a buffer
    /// of its own, copied into the signal buffer after the call).
    pub reads_own: bool,
    /// The generic arguments of its type in a compiled graph
    /// ([`Block::type_args`](super::Block::type_args)).
    pub type_args: Option<String>,
    /// Its structural parameters, which a compiled graph fixes
    /// ([`Block::structure_source`](super::Block::structure_source)).
    pub structure: Option<StructureSource>,
}

/// A block's structural parameters as Rust source, for a compiled graph
/// ([`Block::structure_source`](super::Block::structure_source)): the type
/// that holds them and its value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StructureSource {
    /// The type's path: `"fpiac::blocks::PlantStructure<'static>"`.
    pub type_path: String,
    /// Its value, a constant expression of that type.
    pub value: String,
}

/// A block's structural parameters `T`, fixed at compile time or read at
/// run time. A block generic over `S: Structure<T>` reads them through
/// `S::FIXED`: the engine's blocks have `S = `[`RunTime`] (`None`: the
/// block's own run-time parameters), and a compiled graph fixes them in a
/// type it generates (`Some(value)`), so that the loops over index sets have
/// known lengths and indices and the branches on the method are decided by
/// the compiler. Like a model's type and a port's size, and unlike a
/// parameter's value, they are part of the structure a compiled graph is
/// made for (Simulink's inlined parameters): changing them (`--set`)
/// needs a new compile, which [`crate::codegen::check_layout`] says.
pub trait Structure<T: Copy + 'static> {
    /// The fixed structure, or `None` to read the block's parameters.
    const FIXED: Option<T>;
}

/// The engine's [`Structure`]: nothing fixed, every structural parameter
/// read from the block at run time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RunTime;

impl<T: Copy + 'static> Structure<T> for RunTime {
    const FIXED: Option<T> = None;
}

/// A block type with its sizes (and model) fixed at compile time, made from
/// the prepared run-time block `B` the engine holds (the same block type
/// with run-time sizes): the same parameters, state and workspace, checked
/// to have the sizes of `Self`. A compiled graph makes its blocks so.
pub trait FromPrepared<B>: Sized {
    /// `block` with its sizes fixed; an error names the size that differs.
    fn from_prepared(block: B) -> Result<Self, String>;
}
