//! Port declarations and the per-cycle views of a block's inputs and outputs.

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
}

impl InputPort {
    /// A generic input: any dimension, any kind.
    pub fn any(name: impl Into<String>) -> Self {
        InputPort {
            name: name.into(),
            dim: None,
            kind: None,
        }
    }

    /// An input of fixed dimension and kind.
    pub fn typed(name: impl Into<String>, signal: Signal) -> Self {
        InputPort {
            name: name.into(),
            dim: Some(signal.dim),
            kind: Some(signal.kind),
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

/// Read-only view of a block's input values in one cycle, one slice per
/// declared input port, in declaration order.
///
/// The engine hands a block the signal buffer in two pieces, before and
/// after the block's own outputs (which it is writing at the same time);
/// every input lies in one of them.
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    lo: &'a [f64],
    hi: &'a [f64],
    hi_start: usize,
    ranges: &'a [(usize, usize)],
}

impl<'a> Inputs<'a> {
    /// A view of `buf` split at `ranges` (`(start, end)` per port).
    #[inline]
    pub fn new(buf: &'a [f64], ranges: &'a [(usize, usize)]) -> Self {
        Inputs {
            lo: buf,
            hi: &[],
            hi_start: usize::MAX,
            ranges,
        }
    }

    /// A view of a buffer given in two pieces, `lo` (positions
    /// `0..lo.len()`) and `hi` (positions from `hi_start` on), split at
    /// `ranges`. This is how the engine hands a block its inputs while the
    /// block writes its outputs into the gap between the pieces. Every range
    /// must lie in one piece: [`Inputs::get`] panics on a range that
    /// straddles the gap or runs past a piece.
    #[inline]
    pub fn split(
        lo: &'a [f64],
        hi: &'a [f64],
        hi_start: usize,
        ranges: &'a [(usize, usize)],
    ) -> Self {
        Inputs {
            lo,
            hi,
            hi_start,
            ranges,
        }
    }

    /// The values of input port `i`.
    #[inline]
    pub fn get(&self, i: usize) -> &'a [f64] {
        let (a, b) = self.ranges[i];
        if a >= self.hi_start {
            &self.hi[a - self.hi_start..b - self.hi_start]
        } else {
            &self.lo[a..b]
        }
    }

    /// Number of input ports.
    pub fn len(&self) -> usize {
        self.ranges.len()
    }

    /// Whether the block has no inputs.
    pub fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }
}

/// Writable view of a block's output values in one cycle, one slice per
/// declared output port, in declaration order.
#[derive(Debug)]
pub struct Outputs<'a> {
    buf: &'a mut [f64],
    ranges: &'a [(usize, usize)],
}

impl<'a> Outputs<'a> {
    /// A view of `buf` split at `ranges` (`(start, end)` per port).
    #[inline]
    pub fn new(buf: &'a mut [f64], ranges: &'a [(usize, usize)]) -> Self {
        Outputs { buf, ranges }
    }

    /// The values of output port `i`, to be written.
    #[inline]
    pub fn get_mut(&mut self, i: usize) -> &mut [f64] {
        let (a, b) = self.ranges[i];
        &mut self.buf[a..b]
    }

    /// All output values at once, the ports one after the other in
    /// declaration order (port `i` is `get_mut(i)`'s part).
    #[inline]
    pub fn all_mut(&mut self) -> &mut [f64] {
        let end = self.ranges.last().map_or(0, |r| r.1);
        &mut self.buf[..end]
    }

    /// The values of output port `i` as written so far.
    #[inline]
    pub fn get(&self, i: usize) -> &[f64] {
        let (a, b) = self.ranges[i];
        &self.buf[a..b]
    }

    /// Number of output ports.
    pub fn len(&self) -> usize {
        self.ranges.len()
    }

    /// Whether the block has no outputs.
    pub fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }
}
