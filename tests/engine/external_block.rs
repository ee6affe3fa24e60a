//! A block type defined outside fpiac (this test crate links fpiac like any
//! user crate) is usable in RON graph files and listed by the registry.

use fpiac::engine::{
    Block, Cycle, Fault, Graph, InputPort, Inputs, OutputPort, Outputs, PortProblem, Setup, Signal,
    registered_blocks,
};
use serde::{Deserialize, Serialize};

/// `y = u^2`, componentwise.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Square {}

#[typetag::serde]
impl Block for Square {
    fn inputs(&self) -> Vec<InputPort> {
        vec![InputPort::any("u")]
    }
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![OutputPort::feedthrough("y", inputs[0])])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        Ok(())
    }
    fn reset(&mut self) {}
    fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        for (y, u) in y.get_mut(0).iter_mut().zip(u.get(0)) {
            *y = u * u;
        }
        Ok(())
    }
}

fpiac::register_block!(Square, "y = u^2 (a user's block)", || Box::new(Square {}));

#[test]
fn a_users_block_works_in_a_ron_file() {
    let text = r#"(
        name: "user",
        dt: 0.5,
        duration: 1.5,
        blocks: {
            "ramp": {"Ramp": (rate: [2.0])},
            "square": {"Square": ()},
        },
        wires: [("ramp.q", "square.u")],
        log: ["square.y"],
    )"#;
    let mut sim = Graph::from_ron(text, "user.ron").unwrap().build().unwrap();
    sim.run().unwrap();
    assert_eq!(
        sim.log().column("square.y[0]").unwrap(),
        vec![0.0, 1.0, 4.0]
    );
    assert!(registered_blocks().iter().any(|b| b.name == "Square"));
}
