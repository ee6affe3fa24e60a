//! `Constant`: a constant vector.

use super::{trajectory_outputs, write_jet};
use crate::blocks::check_vector;
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, Kind, OutputPort, Outputs, ParamProblem, PortProblem,
    Signal,
};
use serde::{Deserialize, Serialize};

/// Constant trajectory (docs/SPECIFICATION.md §4.1): `q(t) = value`, derivatives 0.
///
/// - Parameters: `value` (vector), `kind` (default `Position`).
/// - Inputs: none. Outputs: `q`, `qd`, `qdd`, `qddd` (dimension of `value`).
/// - State: none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constant {
    /// The constant value.
    pub value: Vec<f64>,
    /// Kind of `q`.
    #[serde(default = "crate::blocks::default_position")]
    pub kind: Kind,
}

impl Constant {
    /// A constant position.
    pub fn new(value: Vec<f64>) -> Self {
        Constant {
            value,
            kind: Kind::Position,
        }
    }
}

#[typetag::serde]
impl Block for Constant {
    fn inputs(&self) -> Vec<InputPort> {
        Vec::new()
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(trajectory_outputs(self.value.len(), self.kind))
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        check_vector("value", &self.value, &mut p);
        p
    }
    fn has_state(&self) -> bool {
        false
    }
    fn output(&mut self, _: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        for (i, v) in self.value.iter().enumerate() {
            write_jet(y, i, [*v, 0.0, 0.0, 0.0]);
        }
        Ok(())
    }
}

crate::register_block!(Constant, "constant trajectory q = value (docs/SPECIFICATION.md §4.1)", || {
    Box::new(Constant::new(vec![0.0, -0.3]))
},
    params: [
        crate::engine::ParamInfo::new("value", "units of the kind", "at least one component, each finite", "the constant `q`; its dimension is the outputs'"),
        crate::engine::ParamInfo::new("kind", "", "Position, Velocity, Acceleration, Jerk, Force, Angle or Scalar", "kind of `q`; the other outputs are its derivatives").or("Position"),
    ],
    ports: "the four outputs have the dimension of `value`"
);
