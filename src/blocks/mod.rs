//! The blocks, one file each, grouped by what they are in the paper's
//! diagrams.
//!
//! | folder | blocks |
//! |---|---|
//! | [`sources`] | `Constant`, `Ramp`, `Sine`, `TanhSine`, `Quintic`: nominal trajectories with exact derivatives |
//! | [`signals`] | `Step`, `Pulse`, `Chirp`, `Prbs`: test signals |
//! | [`measurement`] | `GaussianNoise`, `ChainFilter`, `BackwardDifference` |
//! | [`routing`] | `Delay`, `Select`, `Mux`, `Gain`, `Sum`, `Switch` |
//! | [`kinematic`] | `Kinematic`: the purely kinematic prescription (Eqs. 9a, 9b, 16) |
//! | [`dynamics`] | `InverseDynamics`, `AffineModel`, `SpringsJerkInverse`: the controller's model boxes |
//! | [`deformation`] | `AbstractRotation`, `LinearIteration`, `Rfpt`: the adaptive deformation laws |
//! | [`linear`] | `TransferFunction`, `StateSpace` (continuous, discretised at the block's period), `DiscreteTransferFunction`, `DiscreteStateSpace`, `Integrator` (discrete, by [`DiscreteIntegration`]) |
//! | [`nonlinear`] | `Saturation`, `RateLimiter`, `DeadZone`, `Quantizer`, `Lookup1D`: static and rate nonlinearities, component by component |
//! | [`control`] | `Pid`: discrete PID controller, parallel form, with setpoint weights, a filtered derivative, output limits and anti-windup ([`AntiWindup`]) (Simulink's Discrete PID Controller); the robot controllers `PdGravity`, `SlidingMode`, `SlotineLi` |
//! | [`expression`] | `Expression`: a formula of named inputs and parameters |
//! | [`math`] | `Product` (element-wise multiply and divide), `MatrixGain` (`y = K u`) |
//! | [`plant`] | `Plant`: the controlled system, integrated by Euler, semi-implicit Euler or RK4 ([`PlantIntegrator`]) |
//!
//! # Per-component parameters
//!
//! The element-wise blocks (`Saturation`, `RateLimiter`, `DeadZone`,
//! `Quantizer`, `Integrator`, `Pid`) take each of their parameters as a list, with
//! one rule: a list of one value applies to every component of the input
//! (`lower: [-1.0]` limits a signal of any dimension); a list of `n` values
//! gives one per component and fixes the input's dimension to `n`. The
//! lists of one block that have more than one value must all have the same
//! length.

pub mod control;
pub mod deformation;
pub mod dynamics;
pub mod expression;
pub mod kinematic;
pub mod linear;
pub mod math;
pub mod measurement;
pub mod nonlinear;
pub mod plant;
pub mod routing;
pub mod signals;
pub mod sources;

pub use control::{AntiWindup, PdGravity, Pid, SlidingMode, SlotineLi};
pub use deformation::*;
pub use dynamics::*;
pub use expression::Expression;
pub use kinematic::*;
pub use linear::{
    DiscreteIntegration, DiscreteStateSpace, DiscreteTransferFunction, Integrator, StateSpace,
    TransferFunction,
};
pub use math::{MatrixGain, Product};
pub use nonlinear::{DeadZone, Lookup1D, Quantizer, RateLimiter, Saturation};
pub use plant::*;

pub use measurement::{BackwardDifference, ChainFilter, GaussianNoise};
pub use routing::{Delay, Gain, Mux, Select, Sum, Switch, SwitchCriterion};
pub use signals::{Chirp, Prbs, Pulse, Step};
pub use sources::{Constant, Quintic, Ramp, Sine, TanhSine};

use crate::engine::{
    GenericArg, InputPort, Kind, ParamProblem, PortProblem, RustType, Signal, count,
};
use crate::models::Model;

/// `[M, Const<n>]`, the generic arguments of a block holding `model` in a
/// compiled graph: the model's type by the Rust path declared where it is
/// registered ([`crate::models::rust_path`]) and its number of degrees of
/// freedom; none for a model type that is not registered (a block holding
/// one has no compiled form: it keeps the model as `dyn Model`).
pub fn model_type_args(model: &dyn Model) -> Vec<GenericArg> {
    match crate::models::rust_path(model) {
        Some(path) => vec![
            GenericArg::Type(RustType::new(path, Vec::new())),
            crate::dims::fixed(model.dof()),
        ],
        None => Vec::new(),
    }
}

/// Problems for a vector parameter that is empty or has non-finite entries.
pub(crate) fn check_vector(name: &str, v: &[f64], problems: &mut Vec<ParamProblem>) {
    if v.is_empty() {
        problems.push(ParamProblem::new(name, "must have at least one component"));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        problems.push(ParamProblem::new(name, format!("must be finite, got {x}")));
    }
}

/// `x` rounded to 6 significant digits, for a message (`1000 * 0.3` shows
/// as 300, not 300.00000000000006).
pub(crate) fn rounded(x: f64) -> f64 {
    format!("{x:.5e}").parse().unwrap_or(x)
}

/// A problem for a scalar parameter that is not finite.
pub(crate) fn check_finite(name: &str, v: f64, problems: &mut Vec<ParamProblem>) {
    if !v.is_finite() {
        problems.push(ParamProblem::new(name, format!("must be finite, got {v}")));
    }
}

/// Problems for per-component parameters (see [the rule](self#per-component-parameters)):
/// an empty list, and a list of more than one value whose length differs
/// from the first such list's.
pub(crate) fn check_components(params: &[(&str, &[f64])], problems: &mut Vec<ParamProblem>) {
    let mut first: Option<(&str, usize)> = None;
    for &(name, v) in params {
        match (v.len(), first) {
            (0, _) => problems.push(ParamProblem::new(
                name,
                "must have at least one value (one for every component, or one per component)",
            )),
            (1, _) => {}
            (n, None) => first = Some((name, n)),
            (n, Some((other, m))) if n != m => problems.push(ParamProblem::new(
                name,
                format!(
                    "has {} but `{other}` has {m}: give one value (for every component) or one per component",
                    count(n, "value")
                ),
            )),
            _ => {}
        }
    }
}

/// Problems for per-component limits `lower` and `upper` (names given; the
/// lists checked by [`check_components`]): values that are NaN, or
/// infinite unless `infinite` allows it (`lower` still below `inf`,
/// `upper` above `-inf`), and a lower limit above its upper one.
pub(crate) fn check_limits(
    (lo_name, lo): (&str, &[f64]),
    (hi_name, hi): (&str, &[f64]),
    infinite: bool,
    problems: &mut Vec<ParamProblem>,
) {
    for (name, v, never) in [
        (lo_name, lo, f64::INFINITY),
        (hi_name, hi, f64::NEG_INFINITY),
    ] {
        if let Some(x) = v
            .iter()
            .find(|x| !(x.is_finite() || (infinite && x.is_infinite() && **x != never)))
        {
            let what = if infinite {
                "a number below inf"
            } else {
                "finite"
            };
            let what = if infinite && name == hi_name {
                "a number above -inf"
            } else {
                what
            };
            problems.push(ParamProblem::new(name, format!("must be {what}, got {x}")));
        }
    }
    let n = lo.len().max(hi.len());
    let at = |v: &[f64], i: usize| if v.len() == 1 { v[0] } else { v[i] };
    // (an empty list is `check_components`' problem, and has no value to
    // compare)
    if !lo.is_empty()
        && !hi.is_empty()
        && (lo.len() == hi.len() || lo.len() == 1 || hi.len() == 1)
        && let Some(i) = (0..n).find(|&i| at(lo, i) > at(hi, i))
    {
        let which = if n == 1 {
            String::new()
        } else {
            format!(" (component {i})")
        };
        problems.push(ParamProblem::new(
            lo_name,
            format!(
                "{} is above `{hi_name}` {}{which}: `{lo_name}` must not exceed `{hi_name}`",
                at(lo, i),
                at(hi, i)
            ),
        ));
    }
}

/// The dimension per-component parameters fix: the length of the first
/// list of more than one value (`None`: any dimension).
pub(crate) fn components(params: &[&[f64]]) -> Option<usize> {
    params.iter().map(|v| v.len()).find(|&n| n > 1)
}

/// `v` as one value per component of `n` (the list itself, or its one
/// value repeated). Allocates: for `prepare`.
pub(crate) fn per_component(v: &[f64], n: usize) -> Vec<f64> {
    match v {
        [x] => vec![*x; n],
        _ => v.to_vec(),
    }
}

/// `[0.0]`: zero for every component, the default of per-component
/// initial values and gains.
pub(crate) fn zero() -> Vec<f64> {
    vec![0.0]
}

/// `[-inf]`: no lower limit for any component.
pub(crate) fn minus_infinity() -> Vec<f64> {
    vec![f64::NEG_INFINITY]
}

/// `[inf]`: no upper limit for any component.
pub(crate) fn infinity() -> Vec<f64> {
    vec![f64::INFINITY]
}

/// The input `u` of an element-wise block: of `dim` components (any when
/// `None`), any kind, read by `output` when `direct`.
pub(crate) fn component_input(dim: Option<usize>, direct: bool) -> InputPort {
    InputPort {
        name: "u".into(),
        dim,
        kind: None,
        feedthrough: Some(direct),
    }
}

/// A problem when the input `u` has another dimension than the `dim`
/// components the parameter lists fix.
pub(crate) fn check_components_input(
    u: Option<Signal>,
    dim: Option<usize>,
) -> Result<(), PortProblem> {
    match (u, dim) {
        (Some(u), Some(n)) if u.dim != n => Err(PortProblem::new(
            "u",
            format!(
                "has {} but the parameters give {} values (one per component; a list of one value applies to every component)",
                count(u.dim, "component"),
                n
            ),
        )),
        _ => Ok(()),
    }
}

/// Whether every value is finite (no branch per value: the loop
/// vectorises). The blocks' hot-path input checks; the messages naming the
/// first bad value are built only when it fails.
#[inline]
pub(crate) fn all_finite(v: &[f64]) -> bool {
    v.iter().fold(true, |ok, x| ok & x.is_finite())
}

/// `dst.copy_from_slice(src)` (same lengths; panics otherwise), with the
/// lengths 1 to 4 of the blocks' usual ports copied inline: a runtime-length
/// `copy_from_slice` is a `memcpy` call, which costs more than the copy
/// itself for a few values.
#[inline]
pub(crate) fn copy_values(dst: &mut [f64], src: &[f64]) {
    match (dst, src) {
        ([d], [s]) => *d = *s,
        ([d0, d1], [s0, s1]) => (*d0, *d1) = (*s0, *s1),
        ([d0, d1, d2], [s0, s1, s2]) => (*d0, *d1, *d2) = (*s0, *s1, *s2),
        ([d0, d1, d2, d3], [s0, s1, s2, s3]) => {
            (*d0, *d1, *d2, *d3) = (*s0, *s1, *s2, *s3);
        }
        (d, s) => d.copy_from_slice(s),
    }
}

/// The type of the `order`-th derivative of a signal of kind `kind`
/// (`scalar` past `jerk`).
pub(crate) fn derivative_signal(dim: usize, kind: Kind, order: usize) -> Signal {
    Signal::new(dim, kind.nth_derivative(order).unwrap_or(Kind::Scalar))
}

fn default_position() -> Kind {
    Kind::Position
}

/// The per-cycle methods of the `Block` impl of a block type generic over
/// its sizes: `reset`, `output` and `update` call the type's own generic
/// methods of the same names (which a compiled graph calls on the type with
/// its sizes fixed). For use inside `impl Block for Type`, when `Type` has
/// all three.
macro_rules! generic_cycle {
    () => {
        fn reset(&mut self) {
            Self::reset(self)
        }
        #[inline]
        fn output(
            &mut self,
            c: &$crate::engine::Cycle,
            u: &$crate::engine::Inputs<'_>,
            y: &mut $crate::engine::Outputs<'_>,
        ) -> Result<(), $crate::engine::Fault> {
            Self::output(self, c, u, y)
        }
        #[inline]
        fn update(
            &mut self,
            c: &$crate::engine::Cycle,
            u: &$crate::engine::Inputs<'_>,
        ) -> Result<(), $crate::engine::Fault> {
            Self::update(self, c, u)
        }
    };
}
pub(crate) use generic_cycle;

#[cfg(test)]
mod tests {
    use super::copy_values;

    #[test]
    fn copy_values_copies_every_length() {
        for n in 0..8 {
            let src: Vec<f64> = (0..n).map(|i| i as f64 + 0.5).collect();
            let mut dst = vec![-1.0; n];
            copy_values(&mut dst, &src);
            assert_eq!(dst, src, "length {n}");
        }
    }

    #[test]
    #[should_panic]
    fn copy_values_rejects_different_lengths() {
        copy_values(&mut [0.0; 2], &[1.0; 3]);
    }
}
