//! The plant (SPEC §4.5): the controlled system, a [`crate::models::Model`]
//! with its exact parameters, integrated by explicit Euler.

#[allow(clippy::module_inception)]
mod plant;

pub use plant::Plant;
