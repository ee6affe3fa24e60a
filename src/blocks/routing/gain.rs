//! `Gain`: multiplication by a scalar.

use crate::blocks::check_finite;
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, Kind, OutputPort, Outputs, ParamProblem, PortProblem,
    Signal,
};
use serde::{Deserialize, Serialize};

/// Gain (docs/SPECIFICATION.md §4.8): `y = k u`.
///
/// - Parameters: `k` (scalar); `kind` (optional: the kind of `y`, where
///   the factor changes what the signal is, e.g. `kind: Force` for a
///   stiffness that turns a position error into a force; default: the kind
///   of `u`).
/// - Inputs: `u` (any). Outputs: `y` (dimension of `u`; kind `kind`, else
///   that of `u`; feedthrough).
/// - State: none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gain {
    /// The factor.
    pub k: f64,
    /// The kind of the output (`None`: the input's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<Kind>,
}

impl Gain {
    /// A gain of `k`.
    pub fn new(k: f64) -> Self {
        Gain { k, kind: None }
    }

    /// A gain of `k` whose output is of kind `kind`.
    pub fn with_kind(k: f64, kind: Kind) -> Self {
        Gain {
            k,
            kind: Some(kind),
        }
    }
}

#[typetag::serde]
impl Block for Gain {
    fn inputs(&self) -> Vec<InputPort> {
        vec![InputPort::any("u")]
    }
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        let y = inputs[0].map(|s| Signal::new(s.dim, self.kind.unwrap_or(s.kind)));
        Ok(vec![OutputPort::feedthrough("y", y)])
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

crate::register_block!(Gain, "y = k u (docs/SPECIFICATION.md §4.8)", || Box::new(Gain::with_kind(2.0, Kind::Force)),
    params: [
        crate::engine::ParamInfo::new("k", "", "finite", "the factor"),
        crate::engine::ParamInfo::new("kind", "", "Position, Velocity, Acceleration, Jerk, Force, Angle or Scalar", "the kind of `y` where the factor changes it (`kind: Force` for a stiffness on a position error)").or("the kind of `u`"),
    ]
);
