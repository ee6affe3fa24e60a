//! The per-cycle views of a block's input and output values ([`Inputs`],
//! [`Outputs`]), over the engine's signal buffer.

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
