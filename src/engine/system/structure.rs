//! What a compiled graph fixes of a block besides its type and sizes: its
//! structural parameters ([`Structure`]), and how a block with fixed sizes
//! is made from the engine's ([`FromPrepared`]).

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
    /// `block` with its sizes fixed; an error names what differs.
    fn from_prepared(block: B) -> Result<Self, FormError>;
}

/// Why a prepared block does not fit the compiled form a graph was
/// generated for: the graph changed since `fpiac compile`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FormError {
    /// A size that differs.
    #[error(
        "{what} is {runtime} but the compiled form has {compiled}: regenerate with `fpiac compile`"
    )]
    Size {
        /// What has the size (`the dimension`, `the plant's q`).
        what: String,
        /// The prepared block's.
        runtime: usize,
        /// The compiled form's.
        compiled: usize,
    },
    /// Structural parameters that differ.
    #[error(
        "{what} structure differs ({}): regenerate with `fpiac compile`",
        crate::codegen::structure_text::form_difference(runtime, compiled)
    )]
    Structure {
        /// Whose (`the plant's`).
        what: &'static str,
        /// The prepared block's, as Rust writes it (a struct literal is
        /// shown field by field in graph-file syntax).
        runtime: String,
        /// The compiled form's.
        compiled: String,
    },
    /// A model of another type than the compiled form's.
    #[error("the model is {model}, not a {expected}: regenerate with `fpiac compile`")]
    Model {
        /// The prepared block's model, as Rust writes it.
        model: String,
        /// The compiled form's model type.
        expected: &'static str,
    },
}
