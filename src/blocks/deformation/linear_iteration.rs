//! `LinearIteration`: the plain fixed point iteration of Eq. 5.

use super::common::{self, ANGLE, DEFORMED, DESIRED, PREVIOUS, RESPONSE};
use crate::blocks::check_finite;
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, OutputPort, Outputs, ParamProblem, PortProblem, Signal,
};
use serde::{Deserialize, Serialize};

/// Linear iteration (Eq. 5, docs/SPECIFICATION.md §4.7):
///
/// ```text
/// deformed = previous + alpha (desired - response)
/// ```
///
/// the iteration that the abstract rotation approaches when `R_a` is far
/// above every norm (with `alpha = lambda_a`). It converges to an input
/// whose response is `desired` where the response function `f` has
/// `|1 - alpha f'| < 1` (a contraction near the fixed point).
///
/// - Parameters: `alpha` (finite), `adaptive` (default `true`; `false`
///   makes the block a pass-through), `warmup` (default 1: cycles
///   `k < warmup` pass `desired` through).
/// - Inputs: `desired`, `previous` (the value applied in the previous
///   cycle, through a `Delay`), `response` (what it produced); any kind and
///   dimension, all three alike.
/// - Outputs: `deformed` (type of `desired`) and `angle` (angle, 1; always 0
///   for this law, which rotates nothing), both feedthrough.
/// - State: none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearIteration {
    /// Step factor `alpha`.
    pub alpha: f64,
    /// Whether the deformation is on (`false`: `deformed = desired`).
    #[serde(default = "common::default_adaptive")]
    pub adaptive: bool,
    /// Number of initial cycles with `deformed = desired`.
    #[serde(default = "common::default_warmup")]
    pub warmup: usize,
}

impl LinearIteration {
    /// An adaptive linear iteration with step `alpha` and `warmup = 1`.
    pub fn new(alpha: f64) -> Self {
        LinearIteration {
            alpha,
            adaptive: true,
            warmup: 1,
        }
    }
}

#[typetag::serde]
impl Block for LinearIteration {
    fn inputs(&self) -> Vec<InputPort> {
        common::inputs()
    }
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        common::outputs(inputs)
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        check_finite("alpha", self.alpha, &mut p);
        p
    }
    fn has_state(&self) -> bool {
        false
    }
    fn output(&mut self, c: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        if common::pass_through(c, self.adaptive, self.warmup, u, y) {
            return Ok(());
        }
        let (x, p, r) = (u.get(DESIRED), u.get(PREVIOUS), u.get(RESPONSE));
        for (i, d) in y.get_mut(DEFORMED).iter_mut().enumerate() {
            *d = p[i] + self.alpha * (x[i] - r[i]);
        }
        y.get_mut(ANGLE)[0] = 0.0;
        Ok(())
    }
}

crate::register_block!(
    LinearIteration,
    "Eq. 5: deformed = previous + alpha (desired - response) (docs/SPECIFICATION.md §4.7)",
    || Box::new(LinearIteration::new(0.9)),
    params: [
        crate::engine::ParamInfo::new("alpha", "", "finite", "step `alpha` of `previous + alpha (desired - response)` (Eq. 5)"),
        crate::engine::ParamInfo::new("adaptive", "", "true or false", "whether the law deforms (`false`: `deformed = desired`, `angle = 0`)").or("true"),
        crate::engine::ParamInfo::new("warmup", "cycles", ">= 0 (an integer)", "cycles k < warmup pass `desired` through with `angle = 0`").or("1"),
    ]
);
