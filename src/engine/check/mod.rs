//! Checking a graph and compiling it into a simulation: flattening
//! subsystems, wiring and types, algebraic loops and the schedule.

pub(crate) mod build;
pub(crate) mod checker;
pub(crate) mod compile;
pub(crate) mod flatten;
pub(crate) mod schedule;
