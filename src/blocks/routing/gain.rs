//! `Gain`: multiplication by a scalar.

use crate::blocks::check_finite;
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, OutputPort, Outputs, ParamProblem, PortProblem, Signal,
};
use serde::{Deserialize, Serialize};

/// Gain (docs/SPECIFICATION.md §4.8): `y = k u`.
///
/// - Parameters: `k` (scalar).
/// - Inputs: `u` (any). Outputs: `y` (type of `u`, feedthrough).
/// - State: none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gain {
    /// The factor.
    pub k: f64,
}

impl Gain {
    /// A gain of `k`.
    pub fn new(k: f64) -> Self {
        Gain { k }
    }
}

#[typetag::serde]
impl Block for Gain {
    fn inputs(&self) -> Vec<InputPort> {
        vec![InputPort::any("u")]
    }
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![OutputPort::feedthrough("y", inputs[0])])
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        check_finite("k", self.k, &mut p);
        p
    }
    fn has_state(&self) -> bool {
        false
    }
    fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        for (y, u) in y.get_mut(0).iter_mut().zip(u.get(0)) {
            *y = self.k * u;
        }
        Ok(())
    }
}

crate::register_block!(Gain, "y = k u (docs/SPECIFICATION.md §4.8)", || Box::new(Gain::new(2.0)),
    params: [
        crate::engine::ParamInfo::new("k", "", "finite", "the factor"),
    ]
);
