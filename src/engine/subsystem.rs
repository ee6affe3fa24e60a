//! [`Subsystem`]: a graph used as a block of another graph (Drake's
//! Diagram as a System; Simulink's subsystem).
//!
//! A graph file declares its interface at its top level,
//!
//! ```ron
//! inputs: {"q": ["filter.u"], "qdd": ["response.qdd"]},  // outer input -> the inner inputs it feeds
//! outputs: {"u": "deformation.deformed"},                 // outer output -> the inner output
//! ```
//!
//! and another graph uses it as a block:
//! `"controller": {"Subsystem": (file: "controllers/fpiac_affine.ron", set: {"desired.a": 5.0})}`.
//! The path is relative to the including file; `set` overrides inner
//! parameters of this instance, with the paths and values of `--set`. In a
//! file used as a subsystem `name`, `dt` and `duration` are optional and
//! ignored: the including graph's apply, as do its `log`, `plots`,
//! `metrics` and `divergence_bound` (the inner ones are ignored). Inner
//! `rates` apply, multiplied by the subsystem's own rate.
//!
//! When the graph is built, subsystems are flattened: every inner block
//! becomes a block of the outer graph named by its dotted path
//! (`controller.deformation`), and every wire to or from an interface
//! port becomes wires between the inner blocks. A graph with subsystems
//! therefore runs exactly as fast as the same graph written flat, and its
//! ports take their types, and its outputs their direct feedthrough, from
//! the inner blocks: a loop through a subsystem is accepted exactly when the
//! flat graph with the same wiring would be. Wires may read any inner
//! output by its dotted path; inner inputs are fed only through the
//! interface. Subsystems nest to any depth; a file that includes itself,
//! directly or not, is an error.

use super::graph::Graph;

/// A graph used as a block through its interface
/// ([`Graph::inputs`], [`Graph::outputs`]).
#[derive(Debug, Clone)]
pub struct Subsystem {
    /// The file as written in the including graph (relative to it);
    /// `None` for a subsystem built in code.
    pub file: Option<String>,
    /// The overrides of this instance, `(path, RON value)`, already applied
    /// to `graph`.
    pub set: Vec<(String, String)>,
    /// The inner graph.
    pub graph: Graph,
}

impl Subsystem {
    /// A subsystem of `graph` built in code.
    pub fn new(graph: Graph) -> Self {
        Subsystem {
            file: None,
            set: Vec::new(),
            graph,
        }
    }

    /// Where the inner graph came from: its file, or `<code>`.
    pub fn origin(&self) -> &str {
        &self.graph.source.file
    }
}
