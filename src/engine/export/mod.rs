//! Exports of a graph: Graphviz.

pub(crate) mod dot;
