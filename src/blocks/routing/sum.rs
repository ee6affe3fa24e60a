//! `Sum`: signed sum of several inputs.

use crate::dims::{self, size};
use crate::engine::FormError;
use crate::engine::{
    Block, CompiledForm, Cycle, Fault, FromPrepared, GenericArg, InputPort, Inputs, OutputPort,
    Outputs, ParamProblem, PortProblem, Setup, Signal,
};
use nalgebra::{Dim, Dyn};
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

/// Sum (docs/SPECIFICATION.md §4.8): `y = sum_i signs[i] * u_i`. The inputs must share one
/// dimension and one kind.
///
/// - Parameters: `signs` (one factor per input, usually `1.0` or `-1.0`).
/// - Inputs: `u0`, `u1`, ... Outputs: `y` (type of the inputs, feedthrough).
/// - State: none.
///
/// `N` (the number of inputs) and `D` (their dimension) are `Dyn` in the
/// engine; a compiled graph fixes them (`Sum<Const<2>, Const<1>>`, made by
/// [`FromPrepared`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sum<N: Dim = Dyn, D: Dim = Dyn> {
    /// Factor of each input.
    pub signs: Vec<f64>,
    /// The dimension of the inputs.
    #[serde(skip)]
    dim: usize,
    #[serde(skip)]
    sizes: PhantomData<(N, D)>,
}

impl Sum {
    /// A sum with the given factors.
    pub fn new(signs: Vec<f64>) -> Self {
        Sum {
            signs,
            dim: 0,
            sizes: PhantomData,
        }
    }
}

#[typetag::serde]
impl Block for Sum {
    fn inputs(&self) -> Vec<InputPort> {
        (0..self.signs.len())
            .map(|i| InputPort::any(format!("u{i}")))
            .collect()
    }
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        let first = inputs.iter().flatten().next().copied();
        for (i, s) in inputs.iter().enumerate() {
            if let (Some(s), Some(f)) = (s, first)
                && *s != f
            {
                // a different kind only: the way out where gains mean one
                let hint = if s.dim == f.dim {
                    "; where gains make the terms one kind (a P and a D term a force), state it with `kind:` on each `Gain` (`{\"Gain\": (k: ..., kind: Force)}`)"
                } else {
                    ""
                };
                return Err(PortProblem::new(
                    format!("u{i}"),
                    format!(
                        "is {s} but the first input is {f}: a sum adds signals of one kind and dimension{hint}"
                    ),
                ));
            }
        }
        // every input has the type of the output: one known input is enough
        Ok(vec![OutputPort::feedthrough("y", first)])
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        if self.signs.is_empty() {
            p.push(ParamProblem::new("signs", "must have one entry per input"));
        }
        if let Some(x) = self.signs.iter().find(|x| !x.is_finite()) {
            p.push(ParamProblem::new(
                "signs",
                format!("must be finite, got {x}"),
            ));
        }
        p
    }
    fn prepare(&mut self, setup: &Setup<'_>) -> Result<(), ParamProblem> {
        self.dim = setup.inputs.first().map_or(0, |s| s.dim);
        Ok(())
    }
    fn has_state(&self) -> bool {
        false
    }
    fn compiled_form(&self) -> Option<&dyn CompiledForm> {
        Some(self)
    }
    #[inline]
    fn output(&mut self, c: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        Self::output(self, c, u, y)
    }
}

impl CompiledForm for Sum {
    /// `[Const<n>, Const<d>]`: the number of inputs and the dimension.
    fn type_args(&self) -> Vec<GenericArg> {
        vec![dims::fixed(self.signs.len()), dims::fixed(self.dim)]
    }
}

impl<N: Dim, D: Dim> Sum<N, D> {
    /// No state: nothing to restore.
    #[inline]
    pub fn reset(&mut self) {}

    /// No state: nothing to advance.
    #[inline(always)]
    pub fn update(&mut self, _: &Cycle, _: &Inputs<'_>) -> Result<(), Fault> {
        Ok(())
    }

    /// `y = sum_i signs[i] u_i`.
    #[inline(always)]
    pub fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let signs = &self.signs[..size::<N>(self.signs.len())];
        let y = &mut y.get_mut(0)[..size::<D>(self.dim)];
        if let [y] = y {
            // scalar signals (the common case): one accumulator
            let mut acc = 0.0;
            for (i, s) in signs.iter().enumerate() {
                acc += s * u.get(i)[0];
            }
            *y = acc;
            return Ok(());
        }
        y.fill(0.0);
        for (i, s) in signs.iter().enumerate() {
            for (y, u) in y.iter_mut().zip(u.get(i)) {
                *y += s * u;
            }
        }
        Ok(())
    }
}

impl<N: Dim, D: Dim> FromPrepared<Sum> for Sum<N, D> {
    fn from_prepared(b: Sum) -> Result<Self, FormError> {
        dims::check::<N>("the number of inputs", b.signs.len())?;
        dims::check::<D>("the dimension", b.dim)?;
        Ok(Sum {
            signs: b.signs,
            dim: b.dim,
            sizes: PhantomData,
        })
    }
}

crate::register_block!(Sum, "y = sum_i signs[i] u_i (docs/SPECIFICATION.md §4.8)", || Box::new(
    Sum::new(vec![1.0, -1.0])
),
    params: [
        crate::engine::ParamInfo::new("signs", "", "at least one, each finite", "the factor of each input (usually 1.0 or -1.0)"),
    ],
    ports: "one input `u0` .. `u{n-1}` per entry of `signs`"
);
