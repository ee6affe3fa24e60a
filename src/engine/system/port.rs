//! Port declarations: what a block says its inputs and outputs are (their
//! names, sizes, kinds and direct feedthrough). The per-cycle values are
//! [`super::io`]'s views.

use crate::engine::system::signal::{Kind, Signal};

/// An input port as a block declares it.
///
/// `dim` and `kind` are `None` for generic ports that take the dimension or
/// kind of whatever feeds them (docs/SPECIFICATION.md §3).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputPort {
    /// Port name, unique among the block's inputs.
    pub name: String,
    /// Required dimension, or `None` for any.
    pub dim: Option<usize>,
    /// Required kind, or `None` for any.
    pub kind: Option<Kind>,
    /// Whether the block's `output` reads this input in the same cycle
    /// (direct feedthrough from this input). `None`, the default: when
    /// any of the block's outputs is feedthrough. `Some(false)`
    /// ([`InputPort::update_only`]): only `update` reads it, so the wire
    /// into it is no same-cycle dependency and may close a loop, as a wire
    /// into a `Delay` does.
    pub feedthrough: Option<bool>,
}

impl InputPort {
    /// A generic input: any dimension, any kind.
    pub fn any(name: impl Into<String>) -> Self {
        InputPort {
            name: name.into(),
            dim: None,
            kind: None,
            feedthrough: None,
        }
    }

    /// An input of fixed dimension and kind.
    pub fn typed(name: impl Into<String>, signal: Signal) -> Self {
        InputPort {
            name: name.into(),
            dim: Some(signal.dim),
            kind: Some(signal.kind),
            feedthrough: None,
        }
    }

    /// Requires the given dimension.
    pub fn with_dim(mut self, dim: usize) -> Self {
        self.dim = Some(dim);
        self
    }

    /// Requires the given kind.
    pub fn with_kind(mut self, kind: Kind) -> Self {
        self.kind = Some(kind);
        self
    }

    /// Read only in `update`, never in `output`: no same-cycle dependency.
    pub fn update_only(mut self) -> Self {
        self.feedthrough = Some(false);
        self
    }

    /// Whether `output` reads this input in the same cycle, for a block
    /// whose outputs are `outputs` (see [`InputPort::feedthrough`]).
    pub fn is_direct(&self, outputs: &[OutputPort]) -> bool {
        self.feedthrough
            .unwrap_or_else(|| outputs.iter().any(|o| o.feedthrough))
    }
}

/// An output port as a block declares it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputPort {
    /// Port name, unique among the block's outputs.
    pub name: String,
    /// The signal type, or `None` while it cannot be inferred yet (it
    /// depends on inputs whose types are still unknown).
    pub signal: Option<Signal>,
    /// Whether the output at cycle `k` depends on the inputs of cycle `k`
    /// (docs/SPECIFICATION.md §2). Non-feedthrough outputs depend on the state only and break
    /// feedback loops.
    pub feedthrough: bool,
}

impl OutputPort {
    /// A direct-feedthrough output.
    pub fn feedthrough(name: impl Into<String>, signal: Option<Signal>) -> Self {
        OutputPort {
            name: name.into(),
            signal,
            feedthrough: true,
        }
    }

    /// An output that depends on the state only (not feedthrough).
    pub fn state(name: impl Into<String>, signal: Option<Signal>) -> Self {
        OutputPort {
            name: name.into(),
            signal,
            feedthrough: false,
        }
    }
}
