//! What the three deformation laws share: their ports, the `adaptive` and
//! `warmup` parameters, and a norm that neither underflows nor overflows.

use crate::engine::{Cycle, InputPort, Inputs, Kind, OutputPort, Outputs, PortProblem, Signal};

/// The input port names, in declaration order.
pub(crate) const INPUTS: [&str; 3] = ["desired", "previous", "response"];

/// Index of `desired` among the inputs.
pub(crate) const DESIRED: usize = 0;
/// Index of `previous` among the inputs.
pub(crate) const PREVIOUS: usize = 1;
/// Index of `response` among the inputs.
pub(crate) const RESPONSE: usize = 2;

/// Index of `deformed` among the outputs.
pub(crate) const DEFORMED: usize = 0;
/// Index of `angle` among the outputs.
pub(crate) const ANGLE: usize = 1;

/// Serde default of `adaptive`: the deformation is on.
pub(crate) fn default_adaptive() -> bool {
    true
}

/// Serde default of `warmup`: one cycle of pass-through (cycle 0 has no
/// response yet).
pub(crate) fn default_warmup() -> usize {
    1
}

/// The three generic inputs `desired`, `previous`, `response`.
pub(crate) fn inputs() -> Vec<InputPort> {
    INPUTS.iter().map(|n| InputPort::any(*n)).collect()
}

/// The outputs `deformed` (type of `desired`) and `angle` (angle, 1), both
/// feedthrough. `previous` and `response` must have the type of `desired`;
/// while `desired` is unknown, `response` is compared with `previous`.
pub(crate) fn outputs(inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
    let reference = inputs
        .iter()
        .enumerate()
        .find_map(|(i, s)| s.map(|s| (i, s)));
    if let Some((r, want)) = reference {
        for (i, s) in inputs.iter().enumerate().skip(r + 1) {
            if let Some(s) = s
                && *s != want
            {
                return Err(PortProblem::new(
                    INPUTS[i],
                    format!(
                        "is {s} but `{}` is {want}: `desired`, `previous` and `response` must \
                         have one kind and dimension",
                        INPUTS[r]
                    ),
                ));
            }
        }
    }
    Ok(vec![
        OutputPort::feedthrough("deformed", inputs[DESIRED]),
        OutputPort::feedthrough("angle", Some(Signal::new(1, Kind::Angle))),
    ])
}

/// Writes the pass-through (`deformed = desired`, `angle = 0`) and returns
/// `true` when the law is switched off or cycle `k` is in the warm-up
/// (`k < warmup`); returns `false` (writing nothing) otherwise.
#[inline(always)]
pub(crate) fn pass_through(
    cycle: &Cycle,
    adaptive: bool,
    warmup: usize,
    u: &Inputs<'_>,
    y: &mut Outputs<'_>,
) -> bool {
    if adaptive && cycle.k >= warmup {
        return false;
    }
    y.get_mut(DEFORMED).copy_from_slice(u.get(DESIRED));
    y.get_mut(ANGLE)[0] = 0.0;
    true
}

/// Euclidean norm scaled by the largest magnitude, so that it neither
/// underflows (`|v|^2` below the smallest float) nor overflows. Zero only
/// for the zero vector; NaN if any component is NaN.
pub(crate) fn norm(v: impl Iterator<Item = f64> + Clone) -> f64 {
    let m = v.clone().fold(0.0_f64, |m, x| {
        if x.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(x.abs())
        }
    });
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    m * v.map(|x| (x / m) * (x / m)).sum::<f64>().sqrt()
}
