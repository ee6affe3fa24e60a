//! `Select`: picking components.

use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, OutputPort, Outputs, ParamProblem, PortProblem, Signal,
};
use serde::{Deserialize, Serialize};

/// Select (docs/SPECIFICATION.md §4.8): `y_j = u_{indices[j]}` (indices from 0, repeats
/// allowed). For one component or a contiguous range a wire can select
/// directly: `("plant.qdd[1]", "x.u")`.
///
/// - Parameters: `indices`.
/// - Inputs: `u` (any, more components than the largest index).
/// - Outputs: `y` (`indices.len()` components, kind of `u`, feedthrough).
/// - State: none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Select {
    /// The components to pick, from 0.
    pub indices: Vec<usize>,
}

impl Select {
    /// Picks `indices`.
    pub fn new(indices: Vec<usize>) -> Self {
        Select { indices }
    }
}

#[typetag::serde]
impl Block for Select {
    fn inputs(&self) -> Vec<InputPort> {
        vec![InputPort::any("u")]
    }
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        if let (Some(s), Some(&max)) = (inputs[0], self.indices.iter().max())
            && max >= s.dim
        {
            return Err(PortProblem::new(
                "u",
                format!(
                    "`indices` picks component {max} but the input has {} (components count from 0)",
                    s.dim
                ),
            ));
        }
        let s = inputs[0].map(|s| Signal::new(self.indices.len(), s.kind));
        Ok(vec![OutputPort::feedthrough("y", s)])
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        if self.indices.is_empty() {
            vec![ParamProblem::new(
                "indices",
                "must pick at least one component",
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
        let u = u.get(0);
        for (y, &i) in y.get_mut(0).iter_mut().zip(&self.indices) {
            *y = u[i];
        }
        Ok(())
    }
}

crate::register_block!(Select, "y_j = u[indices[j]] (docs/SPECIFICATION.md §4.8)", || Box::new(
    Select::new(vec![0, 2])
),
    params: [
        crate::engine::ParamInfo::new("indices", "", "at least one, each below the input's dimension (0-based; repeats allowed)", "the components of `u` to pick, in order"),
    ],
    ports: "`y` has `indices.len()` components"
);
