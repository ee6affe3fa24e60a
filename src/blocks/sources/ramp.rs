//! `Ramp`: a trajectory of constant rate.

use super::{trajectory_outputs, write_jet};
use crate::blocks::check_vector;
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, Kind, OutputPort, Outputs, ParamProblem, PortProblem,
    Signal,
};
use serde::{Deserialize, Serialize};

/// Ramp trajectory (docs/SPECIFICATION.md §4.1): `q(t) = offset + rate*t`, `qd = rate`,
/// higher derivatives 0. The corrupted arm's nominal `q1_N = t` is a ramp.
///
/// - Parameters: `rate` (vector), `offset` (vector, default zeros), `kind`
///   (default `Position`).
/// - Inputs: none. Outputs: `q`, `qd`, `qdd`, `qddd`.
/// - State: none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ramp {
    /// Rate of change per second.
    pub rate: Vec<f64>,
    /// Value at `t = 0` (zeros when omitted).
    #[serde(default)]
    pub offset: Vec<f64>,
    /// Kind of `q`.
    #[serde(default = "crate::blocks::default_position")]
    pub kind: Kind,
}

impl Ramp {
    /// A position ramp.
    pub fn new(rate: Vec<f64>, offset: Vec<f64>) -> Self {
        Ramp {
            rate,
            offset,
            kind: Kind::Position,
        }
    }
    fn offset(&self, i: usize) -> f64 {
        self.offset.get(i).copied().unwrap_or(0.0)
    }
}

#[typetag::serde]
impl Block for Ramp {
    fn inputs(&self) -> Vec<InputPort> {
        Vec::new()
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(trajectory_outputs(self.rate.len(), self.kind))
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        check_vector("rate", &self.rate, &mut p);
        if !self.offset.is_empty() {
            check_vector("offset", &self.offset, &mut p);
            if self.offset.len() != self.rate.len() {
                p.push(ParamProblem::new(
                    "offset",
                    format!(
                        "has {} but `rate` has {}",
                        crate::engine::count(self.offset.len(), "component"),
                        self.rate.len()
                    ),
                ));
            }
        }
        p
    }
    fn has_state(&self) -> bool {
        false
    }
    #[inline]
    fn output(&mut self, c: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        for (i, r) in self.rate.iter().enumerate() {
            write_jet(y, i, [self.offset(i) + r * c.t, *r, 0.0, 0.0]);
        }
        Ok(())
    }
}

crate::register_block!(
    Ramp,
    "ramp trajectory q = offset + rate t (docs/SPECIFICATION.md §4.1)",
    || Box::new(Ramp::new(vec![1.0, 0.0], vec![0.0, -0.3])),
    params: [
        crate::engine::ParamInfo::new("rate", "units of the kind per s", "at least one component, each finite", "rate of change; its dimension is the outputs'"),
        crate::engine::ParamInfo::new("offset", "units of the kind", "empty or as many components as `rate`, each finite", "value at t = 0").or("[] (zeros)"),
        crate::engine::ParamInfo::new("kind", "", "Position, Velocity, Acceleration, Jerk, Force, Angle or Scalar", "kind of `q`; the other outputs are its derivatives").or("Position"),
    ],
    ports: "the four outputs have the dimension of `rate`"
);
