//! The warnings before a graph of very many blocks is checked and built
//! ([`big_graph_warning`]) and before blocks that are slow or big to
//! evaluate are ([`size_warnings`]: a plant of a robot of thousands of
//! bodies), as [`super::big_log_warning`] is before a big log.

use crate::engine::{Graph, Node};

/// A graph of this many blocks (subsystems' blocks included) or more is
/// announced before it is checked and built: at 10^5 blocks that takes
/// seconds and hundreds of MB; graphs written by hand have tens.
pub const BIG_GRAPH_BLOCKS: usize = 100_000;

/// Seconds to load, check and build one block, measured on chains of
/// `Sine`, `Gain` and `Delay` of 10^4 to 10^5 blocks (docs/PERFORMANCE.md,
/// "Graph building").
const BUILD_S_PER_BLOCK: f64 = 20e-6;
/// Peak bytes per block of the same runs (the text, the parsed graph, the
/// checker's tables and the built simulation).
const BUILD_BYTES_PER_BLOCK: f64 = 3.5e3;
/// Seconds of one cycle per block, of the same graphs (`--log none`).
const CYCLE_S_PER_BLOCK: f64 = 60e-9;

/// The number of blocks of `graph` once flat: its own and those of its
/// subsystems, at every depth.
pub fn flat_blocks(graph: &Graph) -> usize {
    graph
        .blocks
        .iter()
        .map(|b| match &b.node {
            Node::Block(_) => 1,
            Node::Subsystem(s) => flat_blocks(&s.graph),
        })
        .sum()
}

/// The warnings of the blocks of `graph` (its subsystems' included, named
/// by their dotted paths) that are slow or big to evaluate
/// ([`crate::engine::Block::size_warnings`]), one line each, as
/// `warning: block `plant` (Plant), parameter `model`: ...`.
pub fn size_warnings(graph: &Graph) -> Vec<String> {
    let mut out = Vec::new();
    add_size_warnings(graph, "", &mut out);
    out
}

fn add_size_warnings(graph: &Graph, prefix: &str, out: &mut Vec<String>) {
    for b in &graph.blocks {
        match &b.node {
            Node::Block(block) => {
                for p in block.size_warnings() {
                    out.push(format!(
                        "warning: block `{prefix}{}` ({}), parameter `{}`: {}",
                        b.name,
                        block.typetag_name(),
                        p.param,
                        p.message
                    ));
                }
            }
            Node::Subsystem(s) => {
                add_size_warnings(&s.graph, &format!("{prefix}{}.", b.name), out);
            }
        }
    }
}

/// The warning printed before a graph of [`BIG_GRAPH_BLOCKS`] blocks or
/// more is checked and built: the count and the estimated time and memory
/// of building it and the time of a cycle; `None` for a smaller graph.
pub fn big_graph_warning(graph: &Graph) -> Option<String> {
    let n = flat_blocks(graph);
    (n >= BIG_GRAPH_BLOCKS).then(|| {
        let nf = n as f64;
        format!(
            "warning: the graph has {n} blocks: checking and building it takes about {:.0} s and {:.1} GB, and each cycle about {:.0} ms, its buffers at least {:.1} MB (one f64 per signal component); estimated from ~{:.0} µs, ~{:.1} KB and ~{:.0} ns a block, measured on chains of Sine, Gain and Delay (docs/PERFORMANCE.md)",
            nf * BUILD_S_PER_BLOCK,
            nf * BUILD_BYTES_PER_BLOCK / 1e9,
            nf * CYCLE_S_PER_BLOCK * 1e3,
            nf * 8.0 / 1e6,
            BUILD_S_PER_BLOCK * 1e6,
            BUILD_BYTES_PER_BLOCK / 1e3,
            CYCLE_S_PER_BLOCK * 1e9,
        )
    })
}
