//! [`Simulation::stability_warnings`]: the blocks whose discretisation is
//! unstable at their own period ([`Block::stability`]).

use crate::engine::run::simulation::Simulation;
use crate::engine::system::block::{Block, period};

impl Simulation {
    /// One warning for each parameter of a block that makes its
    /// discretisation unstable at the block's period (the graph's `dt`
    /// times its rate), naming the block, its type, the parameter and the
    /// limit ([`Block::stability`]), in graph order. Printed before a run
    /// and by `fpiac check`.
    pub fn stability_warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (b, block) in self.blocks.iter().enumerate() {
            let block: &dyn Block = &**block;
            for p in block.stability(period(self.dt(), self.io[b].rate)) {
                out.push(format!(
                    "warning: block `{}` ({}), parameter `{}`: {}",
                    self.names[b], self.types[b], p.param, p.message
                ));
            }
        }
        out
    }
}
