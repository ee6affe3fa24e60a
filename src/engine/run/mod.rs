//! Running a checked graph: the simulation, compiled kernels, driving one
//! block alone, and run-time faults.

pub(crate) mod fault;
pub(crate) mod kernel;
pub(crate) mod parameters;
pub(crate) mod probe;
pub(crate) mod simulation;
mod stability;
