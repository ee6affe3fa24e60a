//! What the joint-space robot controllers (`PdGravity`, `ComputedTorque`
//! graphs, `SlidingMode`, `SlotineLi`) share: their ports, their per-joint
//! gains and the input check of their cycle.

use crate::blocks::all_finite;
use crate::engine::{Fault, InputPort, Kind, ParamInfo, ParamProblem, Signal};

/// The ports `q`, `qd` (the measured or filtered state) and `nominal_q`,
/// `nominal_qd` and, when `accelerations`, `nominal_qdd` (the nominal
/// motion), each of `n` components and of its kind.
pub(crate) fn joint_inputs(n: usize, accelerations: bool) -> Vec<InputPort> {
    let mut ports = vec![
        InputPort::typed("q", Signal::new(n, Kind::Position)),
        InputPort::typed("qd", Signal::new(n, Kind::Velocity)),
        InputPort::typed("nominal_q", Signal::new(n, Kind::Position)),
        InputPort::typed("nominal_qd", Signal::new(n, Kind::Velocity)),
    ];
    if accelerations {
        ports.push(InputPort::typed(
            "nominal_qdd",
            Signal::new(n, Kind::Acceleration),
        ));
    }
    ports
}

/// Problems for a list of per-joint values `v` of a controller of `n`
/// joints: one value (for every joint) or `n`, each finite and at least 0
/// (above 0 when `positive`).
pub(crate) fn check_joint_list(
    name: &str,
    v: &[f64],
    n: usize,
    positive: bool,
    what: &str,
    problems: &mut Vec<ParamProblem>,
) {
    if v.len() != 1 && v.len() != n {
        problems.push(ParamProblem::new(
            name,
            format!(
                "has {} values but the model has {n} joints: give one value (for every joint) or {n}",
                v.len()
            ),
        ));
    }
    let bad = |x: &f64| !x.is_finite() || *x < 0.0 || (positive && *x == 0.0);
    if let Some(x) = v.iter().find(|x| bad(x)) {
        let bound = if positive { "> 0" } else { ">= 0" };
        problems.push(ParamProblem::new(
            name,
            format!("must be finite and {bound} ({what}), got {x}"),
        ));
    }
}

/// A fault naming the first input that is not finite, when one is not
/// (`names` in the order of `inputs`).
#[inline]
pub(crate) fn check_finite_inputs(names: &[&str], inputs: &[&[f64]]) -> Result<(), Fault> {
    if inputs.iter().fold(true, |ok, v| ok & all_finite(v)) {
        return Ok(());
    }
    Err(not_finite(names, inputs))
}

#[cold]
fn not_finite(names: &[&str], inputs: &[&[f64]]) -> Fault {
    for (name, v) in names.iter().zip(inputs) {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Fault::new(format!("input {name}[{i}] = {} is not finite", v[i]));
        }
    }
    Fault::new("an input is not finite")
}

/// A fault when the output `u` is not finite (the model's evaluation or
/// the loop diverged).
#[inline]
pub(crate) fn check_output(u: &[f64]) -> Result<(), Fault> {
    if all_finite(u) {
        Ok(())
    } else {
        Err(Fault::new(
            "the output `u` is not finite: the model's evaluation or the loop diverged",
        ))
    }
}

/// The fault of a cycle of a `block` that was not prepared (driven without
/// [`Block::prepare`](crate::engine::Block::prepare)).
#[cold]
pub(crate) fn not_prepared(block: &str) -> Fault {
    Fault::new(format!(
        "{block} was not prepared: Block::prepare makes its scratch space"
    ))
}

/// The listing of a controller's `model` whose every coordinate is
/// actuated (`fpiac blocks`).
pub(crate) const MODEL: ParamInfo = ParamInfo::new(
    "model",
    "",
    "a valid model (see `fpiac models`), every coordinate actuated",
    "the controller's model M(q) qdd + h(q, qd) = u, usually with wrong parameters",
);

/// The listing of the slopes `Lambda` of a sliding variable
/// `s = ed + Lambda e` (`fpiac blocks`).
pub(crate) const LAMBDA: ParamInfo = ParamInfo::new(
    "lambda",
    "1/s",
    "> 0, finite; one value or one per joint",
    "slopes Lambda of s = (qd - qd_n) + Lambda (q - q_n)",
);
