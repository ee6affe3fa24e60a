//! The text of graph files: RON's options, positions of parts (spans), the
//! source of a graph, and the problems found in it.

pub(crate) mod error;
pub(crate) mod ron;
pub(crate) mod source;
pub(crate) mod spans;
