//! `Sine`: a sinusoidal trajectory per component.

use super::{trajectory_outputs, write_jet};
use crate::blocks::check_vector;
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, Kind, OutputPort, Outputs, ParamProblem, PortProblem,
    Signal,
};
use serde::{Deserialize, Serialize};

/// Sine trajectory (docs/SPECIFICATION.md §4.1), per component `i`:
/// `q(t) = offset + amplitude*sin(omega*t + phase)`, with the exact
/// derivatives `qd = a w cos(.)`, `qdd = -a w^2 sin(.)`, `qddd = -a w^3 cos(.)`.
/// The fully actuated arm's nominal motion (Figs. 1, 3) is a `Sine`.
///
/// - Parameters: `amplitude`, `omega` (rad/s), `phase` (rad, default zeros),
///   `offset` (default zeros), all vectors of one length; `kind` (default
///   `Position`).
/// - Inputs: none. Outputs: `q`, `qd`, `qdd`, `qddd`.
/// - State: none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sine {
    /// Amplitudes.
    pub amplitude: Vec<f64>,
    /// Angular frequencies (rad/s).
    pub omega: Vec<f64>,
    /// Phases (rad); zeros when omitted.
    #[serde(default)]
    pub phase: Vec<f64>,
    /// Offsets; zeros when omitted.
    #[serde(default)]
    pub offset: Vec<f64>,
    /// Kind of `q`.
    #[serde(default = "crate::blocks::default_position")]
    pub kind: Kind,
}

impl Sine {
    /// A position sine with zero phase and offset.
    pub fn new(amplitude: Vec<f64>, omega: Vec<f64>) -> Self {
        Sine {
            amplitude,
            omega,
            phase: Vec::new(),
            offset: Vec::new(),
            kind: Kind::Position,
        }
    }
}

#[typetag::serde]
impl Block for Sine {
    fn inputs(&self) -> Vec<InputPort> {
        Vec::new()
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(trajectory_outputs(self.amplitude.len(), self.kind))
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        let n = self.amplitude.len();
        check_vector("amplitude", &self.amplitude, &mut p);
        for (name, v, optional) in [
            ("omega", &self.omega, false),
            ("phase", &self.phase, true),
            ("offset", &self.offset, true),
        ] {
            if optional && v.is_empty() {
                continue;
            }
            check_vector(name, v, &mut p);
            if v.len() != n {
                p.push(ParamProblem::new(
                    name,
                    format!(
                        "has {} but `amplitude` has {n}",
                        crate::engine::count(v.len(), "component")
                    ),
                ));
            }
        }
        p
    }
    fn has_state(&self) -> bool {
        false
    }
    fn output(&mut self, c: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        for i in 0..self.amplitude.len() {
            let (a, w) = (self.amplitude[i], self.omega[i]);
            let arg = w * c.t + self.phase.get(i).copied().unwrap_or(0.0);
            let (s, co) = arg.sin_cos();
            let off = self.offset.get(i).copied().unwrap_or(0.0);
            write_jet(
                y,
                i,
                [off + a * s, a * w * co, -a * w * w * s, -a * w * w * w * co],
            );
        }
        Ok(())
    }
}

crate::register_block!(
    Sine,
    "sine trajectory q = offset + amplitude sin(omega t + phase) (docs/SPECIFICATION.md §4.1)",
    || Box::new(Sine::new(vec![0.5, 0.4, 0.6], vec![1.0, 1.3, 0.7])),
    params: [
        crate::engine::ParamInfo::new("amplitude", "units of the kind", "at least one component, each finite", "amplitudes; their number is the outputs' dimension"),
        crate::engine::ParamInfo::new("omega", "rad/s", "as many components as `amplitude`, each finite", "angular frequencies"),
        crate::engine::ParamInfo::new("phase", "rad", "empty or as many components as `amplitude`, each finite", "phases").or("[] (zeros)"),
        crate::engine::ParamInfo::new("offset", "units of the kind", "empty or as many components as `amplitude`, each finite", "offsets").or("[] (zeros)"),
        crate::engine::ParamInfo::new("kind", "", "Position, Velocity, Acceleration, Jerk, Force, Angle or Scalar", "kind of `q`; the other outputs are its derivatives").or("Position"),
    ],
    ports: "the four outputs have the dimension of `amplitude`"
);
