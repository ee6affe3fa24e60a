//! `Rfpt`: the robust fixed point transformation of the original 2009
//! fixed-point-iteration adaptive control.

use super::common::{self, ANGLE, DEFORMED, DESIRED, PREVIOUS, RESPONSE};
use crate::blocks::check_finite;
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, OutputPort, Outputs, ParamProblem, PortProblem, Signal,
};
use serde::{Deserialize, Serialize};

/// Robust fixed point transformation (the original 2009 FPIAC, the paper's
/// ref. \[16\]; docs/SPECIFICATION.md §4.7), parameters `K_c`, `B_c`, `A_c`. With
/// `x = previous`:
///
/// - dimension 1 (SISO):
///   `x+ = (K_c + x)(1 + B_c tanh(A_c (response - desired))) - K_c`;
/// - dimension above 1 (MIMO): `h = response - desired`; if `|h| > 0`:
///   `e = h/|h|`, `Bt = B_c tanh(A_c |h|)`, `x+ = (1 + Bt) x + Bt K_c e`;
///   else `x+ = x`.
///
/// The two formulas are given as the references state them and differ for
/// `h < 0` in the `x` term: rewritten, SISO is
/// `x+ = x + B_c tanh(A_c h) (x + K_c)` while MIMO of dimension 1 would be
/// `x+ = x + B_c tanh(A_c |h|) x + B_c tanh(A_c h) K_c`. The block evaluates
/// SISO in the rewritten form, which is the same law but returns `x`
/// exactly at `h = 0`. Both leave `x`
/// unchanged when the response equals the desired value (the fixed
/// point); the MIMO threshold is `|h| > 0` (no tolerance: `e` is well
/// defined for every non-zero `h`, and `Bt -> 0` as `h -> 0`, so the law is
/// continuous there). For SISO, near a fixed point `x*` of a response
/// function `f`, the step is a contraction when
/// `|1 + B_c A_c (x* + K_c) f'(x*)| < 1`.
///
/// - Parameters: `k_c`, `b_c`, `a_c` (finite), `adaptive` (default `true`;
///   `false` makes the block a pass-through), `warmup` (default 1: cycles
///   `k < warmup` pass `desired` through).
/// - Inputs: `desired`, `previous` (the value applied in the previous
///   cycle, through a `Delay`), `response` (what it produced); any kind and
///   dimension, all three alike.
/// - Outputs: `deformed` (`x+`, type of `desired`) and `angle` (angle, 1;
///   always 0 for this law), both feedthrough.
/// - State: none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rfpt {
    /// `K_c`, the offset of the transformation (units of the signal).
    pub k_c: f64,
    /// `B_c`, the gain of the tanh term (dimensionless).
    pub b_c: f64,
    /// `A_c`, the scale of the error inside tanh (1/units of the signal).
    pub a_c: f64,
    /// Whether the deformation is on (`false`: `deformed = desired`).
    #[serde(default = "common::default_adaptive")]
    pub adaptive: bool,
    /// Number of initial cycles with `deformed = desired`.
    #[serde(default = "common::default_warmup")]
    pub warmup: usize,
}

impl Rfpt {
    /// An adaptive transformation with `K_c`, `B_c`, `A_c` and `warmup = 1`.
    pub fn new(k_c: f64, b_c: f64, a_c: f64) -> Self {
        Rfpt {
            k_c,
            b_c,
            a_c,
            adaptive: true,
            warmup: 1,
        }
    }
}

#[typetag::serde]
impl Block for Rfpt {
    fn inputs(&self) -> Vec<InputPort> {
        common::inputs()
    }
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        common::outputs(inputs)
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        check_finite("k_c", self.k_c, &mut p);
        check_finite("b_c", self.b_c, &mut p);
        check_finite("a_c", self.a_c, &mut p);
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
        let out = y.get_mut(DEFORMED);
        if x.len() == 1 {
            // (K_c + x)(1 + B_c tanh(A_c h)) - K_c, rearranged so that h = 0
            // gives x exactly (no round-off from adding and removing K_c)
            let bt = self.b_c * (self.a_c * (r[0] - x[0])).tanh();
            out[0] = p[0] + bt * (self.k_c + p[0]);
        } else {
            let h = common::norm(r.iter().zip(x).map(|(r, x)| r - x));
            if h > 0.0 {
                let bt = self.b_c * (self.a_c * h).tanh();
                for (i, o) in out.iter_mut().enumerate() {
                    let e = (r[i] - x[i]) / h;
                    *o = (1.0 + bt) * p[i] + bt * self.k_c * e;
                }
            } else {
                out.copy_from_slice(p);
            }
        }
        y.get_mut(ANGLE)[0] = 0.0;
        Ok(())
    }
}

crate::register_block!(
    Rfpt,
    "robust fixed point transformation of the 2009 FPIAC, ref. [16] (docs/SPECIFICATION.md §4.7)",
    || Box::new(Rfpt::new(-1e4, 1.0, 1e-4)),
    params: [
        crate::engine::ParamInfo::new("k_c", "units of the signal", "finite", "`K_c`"),
        crate::engine::ParamInfo::new("b_c", "", "finite", "`B_c`"),
        crate::engine::ParamInfo::new("a_c", "1/units of the signal", "finite", "`A_c`"),
        crate::engine::ParamInfo::new("adaptive", "", "true or false", "whether the law deforms (`false`: `deformed = desired`, `angle = 0`)").or("true"),
        crate::engine::ParamInfo::new("warmup", "cycles", ">= 0 (an integer)", "cycles k < warmup pass `desired` through with `angle = 0`").or("1"),
    ]
);
