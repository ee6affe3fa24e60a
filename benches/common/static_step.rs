//! A graph's step written out by hand, without the engine: each block
//! called in a schedule order by static dispatch over constant port ranges
//! into one fixed-size signal array `sig` (what a code generator would
//! emit; `fpiac compile` generates this form for any graph,
//! `src/codegen/`). Shared by `ideal_fig13.rs` and `ideal_fig05.rs`; the
//! caller says how each block method is called.

#![allow(dead_code)]

use fpiac::engine::{Block, Cycle, Fault, Inputs, Outputs};

/// How a static step calls a block method: [`Inlined`] or [`Called`].
pub trait Call {
    /// `b.output(c, u, y)`.
    fn output<B: Block>(
        b: &mut B,
        c: &Cycle,
        u: &Inputs<'_>,
        y: &mut Outputs<'_>,
    ) -> Result<(), Fault>;
    /// `b.update(c, u)`.
    fn update<B: Block>(b: &mut B, c: &Cycle, u: &Inputs<'_>) -> Result<(), Fault>;
}

/// Every block method inlined into the step (what a graph compiler could
/// emit).
pub struct Inlined;

/// One out-of-line call per block method (what any engine that runs
/// separately compiled blocks does, without the dynamic dispatch).
pub struct Called;

impl Call for Inlined {
    #[inline(always)]
    fn output<B: Block>(
        b: &mut B,
        c: &Cycle,
        u: &Inputs<'_>,
        y: &mut Outputs<'_>,
    ) -> Result<(), Fault> {
        b.output(c, u, y)
    }
    #[inline(always)]
    fn update<B: Block>(b: &mut B, c: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        b.update(c, u)
    }
}

impl Call for Called {
    #[inline(never)]
    fn output<B: Block>(
        b: &mut B,
        c: &Cycle,
        u: &Inputs<'_>,
        y: &mut Outputs<'_>,
    ) -> Result<(), Fault> {
        b.output(c, u, y)
    }
    #[inline(never)]
    fn update<B: Block>(b: &mut B, c: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        b.update(c, u)
    }
}

/// `$call::output` of `block`, writing `sig[o0..o1]`, reading the constant
/// input ranges `ins`; a fault becomes `Err("block: message")`.
macro_rules! output {
    ($call:ty, $s:ident, $block:ident, $c:ident, $o0:expr, $o1:expr, $ins:expr, $outs:expr) => {{
        const INS: &[(usize, usize)] = $ins;
        const OUTS: &[(usize, usize)] = $outs;
        let (lo, rest) = $s.sig.split_at_mut($o0);
        let (out, hi) = rest.split_at_mut($o1 - $o0);
        let u = fpiac::engine::Inputs::split(lo, hi, $o1, INS);
        let mut y = fpiac::engine::Outputs::new(out, OUTS);
        <$call as $crate::static_step::Call>::output(&mut $s.$block, &$c, &u, &mut y)
            .map_err(|f| format!("{}: {}", stringify!($block), f.message))?;
    }};
}

/// `$call::update` of `block`, reading the constant input ranges `ins`.
macro_rules! update {
    ($call:ty, $s:ident, $block:ident, $c:ident, $ins:expr) => {{
        const INS: &[(usize, usize)] = $ins;
        let u = fpiac::engine::Inputs::new(&$s.sig, INS);
        <$call as $crate::static_step::Call>::update(&mut $s.$block, &$c, &u)
            .map_err(|f| format!("{}: {}", stringify!($block), f.message))?;
    }};
}

pub(crate) use {output, update};
