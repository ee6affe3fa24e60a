//! [`PythonInput`]: the block that stands for an interface input of a
//! stepped graph. Its one output, `value`, is what Python gave for the
//! current cycle: `step` writes the values into the block's [`Slot`], and
//! the block copies them into the signal buffer when its output is
//! computed. It has no inputs and no state.

use fpiac::engine::{
    Block, Cycle, Fault, InputPort, Inputs, Kind, OutputPort, Outputs, PortProblem, Signal,
};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, Mutex, PoisonError};

/// The values of one interface input, shared by the Python simulation
/// (which writes them before each cycle) and the block (which reads them).
pub type Slot = Arc<Mutex<Vec<f64>>>;

/// An interface input fed from Python (see the module's docs).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PythonInput {
    /// Number of components.
    pub dim: usize,
    /// Their kind.
    pub kind: Kind,
    /// The values of the current cycle.
    #[serde(skip)]
    pub slot: Slot,
}

impl PythonInput {
    /// An input of `dim` components of `kind`, zero until written.
    pub fn new(dim: usize, kind: Kind) -> PythonInput {
        PythonInput {
            dim,
            kind,
            slot: Arc::new(Mutex::new(vec![0.0; dim])),
        }
    }
}

#[typetag::serde]
impl Block for PythonInput {
    fn inputs(&self) -> Vec<InputPort> {
        Vec::new()
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![OutputPort::state(
            "value",
            Some(Signal::new(self.dim, self.kind)),
        )])
    }
    fn has_state(&self) -> bool {
        false
    }
    fn output(&mut self, _: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let values = self.slot.lock().unwrap_or_else(PoisonError::into_inner);
        let out = y.get_mut(0);
        if values.len() != out.len() {
            return Err(Fault::new(format!(
                "{} values given for an input of {}",
                values.len(),
                out.len()
            )));
        }
        out.copy_from_slice(&values);
        Ok(())
    }
}
