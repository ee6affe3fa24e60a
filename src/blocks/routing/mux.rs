//! `Mux`: concatenation of several inputs.

use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, OutputPort, Outputs, ParamProblem, PortProblem, Signal,
};
use serde::{Deserialize, Serialize};

/// Mux (docs/SPECIFICATION.md §4.8): `y = [u0; u1; ...]`. The inputs must share one kind.
///
/// - Parameters: `inputs` (number of inputs, >= 1).
/// - Inputs: `u0`, `u1`, ... (any dimension, one kind).
/// - Outputs: `y` (the sum of the dimensions, feedthrough).
/// - State: none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mux {
    /// Number of inputs.
    pub inputs: usize,
}

impl Mux {
    /// A mux of `inputs` inputs.
    pub fn new(inputs: usize) -> Self {
        Mux { inputs }
    }
}

/// The largest number of inputs of a mux.
pub const MAX_INPUTS: usize = 1024;

#[typetag::serde]
impl Block for Mux {
    fn inputs(&self) -> Vec<InputPort> {
        (0..self.inputs)
            .map(|i| InputPort::any(format!("u{i}")))
            .collect()
    }
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        let known: Option<Vec<Signal>> = inputs.iter().copied().collect();
        let s = match known {
            Some(v) if !v.is_empty() => {
                if let Some((i, s)) = v.iter().enumerate().find(|(_, s)| s.kind != v[0].kind) {
                    return Err(PortProblem::new(
                        format!("u{i}"),
                        format!(
                            "is a {} signal but `u0` is a {} signal: a mux joins signals of one kind",
                            s.kind, v[0].kind
                        ),
                    ));
                }
                Some(Signal::new(v.iter().map(|s| s.dim).sum(), v[0].kind))
            }
            _ => None,
        };
        Ok(vec![OutputPort::feedthrough("y", s)])
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        if self.inputs == 0 || self.inputs > MAX_INPUTS {
            vec![ParamProblem::new(
                "inputs",
                format!("must be from 1 to {MAX_INPUTS}, got {}", self.inputs),
            )]
        } else {
            Vec::new()
        }
    }
    fn has_state(&self) -> bool {
        false
    }
    #[inline]
    fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let y = y.get_mut(0);
        let mut at = 0;
        for i in 0..u.len() {
            let ui = u.get(i);
            y[at..at + ui.len()].copy_from_slice(ui);
            at += ui.len();
        }
        Ok(())
    }
}

crate::register_block!(Mux, "y = [u0; u1; ...] (docs/SPECIFICATION.md §4.8)", || Box::new(Mux::new(
    2
)),
    params: [
        crate::engine::ParamInfo::new("inputs", "", "in 1..=1024", "number of inputs"),
    ],
    ports: "the inputs are `u0` .. `u{inputs-1}`; `y` has the sum of their dimensions"
);
