//! Ordering the blocks of a cycle and finding algebraic loops.
//!
//! Feedthrough is declared per input ([`InputPort::is_direct`]): a wire
//! into an input that the block's `output` reads is a same-cycle
//! dependency, and the block is scheduled after the block that feeds it.
//! By default an input is direct when any of the block's outputs is
//! feedthrough (a block's [`output`](crate::engine::system::block::Block::output)
//! computes all its outputs at once); an input declared
//! [`update_only`](InputPort::update_only), and every input of a block
//! without feedthrough outputs (a `Delay`, a `Plant`), carries no same-cycle
//! dependency: the wire into it breaks a loop.

use crate::engine::check::checker::Feed;
use crate::engine::system::port::{InputPort, OutputPort};
use petgraph::algo::tarjan_scc;
use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::EdgeRef;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, VecDeque};

/// An edge of the dependency graph: the wire, and the input it feeds
/// (block, port).
type Edge = (usize, usize, usize);

/// The same-cycle dependency graph.
fn dependencies(
    ins: &[Vec<InputPort>],
    outs: &[Vec<OutputPort>],
    feeds: &[Vec<Option<Feed>>],
) -> DiGraph<usize, Edge> {
    let mut g = DiGraph::new();
    let nodes: Vec<NodeIndex> = (0..outs.len()).map(|b| g.add_node(b)).collect();
    for (b, fs) in feeds.iter().enumerate() {
        for (p, f) in fs.iter().enumerate() {
            if let Some(f) = f
                && ins[b].get(p).is_some_and(|i| i.is_direct(&outs[b]))
            {
                g.add_edge(nodes[f.block], nodes[b], (f.wire, b, p));
            }
        }
    }
    g
}

/// Every algebraic loop, each as the inputs `(block, port)` walked around
/// it (the feed of each is the wire walked).
pub(crate) fn algebraic_loops(
    ins: &[Vec<InputPort>],
    outs: &[Vec<OutputPort>],
    feeds: &[Vec<Option<Feed>>],
) -> Vec<Vec<(usize, usize)>> {
    let g = dependencies(ins, outs, feeds);
    let mut sccs: Vec<Vec<NodeIndex>> = tarjan_scc(&g)
        .into_iter()
        .filter(|scc| scc.len() > 1 || g.find_edge(scc[0], scc[0]).is_some())
        .collect();
    for scc in &mut sccs {
        scc.sort();
    }
    sccs.sort();
    let wire = |e: Edge| (e.1, e.2);
    // the component of each node on a loop, for membership in constant time
    let mut component: HashMap<NodeIndex, usize> = HashMap::new();
    for (k, scc) in sccs.iter().enumerate() {
        component.extend(scc.iter().map(|&n| (n, k)));
    }
    sccs.into_iter()
        .enumerate()
        .map(|(k, scc)| {
            let start = scc[0];
            // breadth-first search inside the component for the shortest
            // way back to `start`
            let mut prev: HashMap<NodeIndex, (NodeIndex, Edge)> = HashMap::new();
            let mut queue = VecDeque::from([start]);
            let mut back = None;
            'search: while let Some(n) = queue.pop_front() {
                let mut edges: Vec<_> = g.edges(n).collect();
                edges.sort_by_key(|e| (e.target(), *e.weight()));
                for e in edges {
                    let t = e.target();
                    if component.get(&t) != Some(&k) {
                        continue;
                    }
                    if t == start {
                        back = Some((n, *e.weight()));
                        break 'search;
                    }
                    if t != start && !prev.contains_key(&t) {
                        prev.insert(t, (n, *e.weight()));
                        queue.push_back(t);
                    }
                }
            }
            let mut walk = Vec::new();
            if let Some((mut n, w)) = back {
                walk.push(wire(w));
                while n != start {
                    let Some(&(p, w)) = prev.get(&n) else { break };
                    walk.push(wire(w));
                    n = p;
                }
            }
            walk.reverse();
            walk
        })
        .collect()
}

/// A cycle order: each block after every block feeding one of its direct
/// inputs; ties broken by the order of the blocks in the graph, so the
/// schedule is deterministic.
pub(crate) fn order(
    n: usize,
    ins: &[Vec<InputPort>],
    outs: &[Vec<OutputPort>],
    feeds: &[Vec<Option<Feed>>],
) -> Vec<usize> {
    let g = dependencies(ins, outs, feeds);
    let mut indegree: Vec<usize> = (0..n)
        .map(|b| {
            g.edges_directed(NodeIndex::new(b), petgraph::Incoming)
                .count()
        })
        .collect();
    let mut ready: BinaryHeap<Reverse<usize>> =
        (0..n).filter(|&b| indegree[b] == 0).map(Reverse).collect();
    let mut order = Vec::with_capacity(n);
    while let Some(Reverse(b)) = ready.pop() {
        order.push(b);
        for e in g.edges(NodeIndex::new(b)) {
            let t = e.target().index();
            indegree[t] -= 1;
            if indegree[t] == 0 {
                ready.push(Reverse(t));
            }
        }
    }
    order
}
