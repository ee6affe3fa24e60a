//! The kinematic block (docs/SPECIFICATION.md §4.3): the purely kinematic prescription of
//! the desired highest derivative of the controlled coordinates, from a
//! nominal trajectory and measured (filtered) derivatives (Eqs. 9a, 9b, 16).

#[allow(clippy::module_inception)]
mod kinematic;

pub use kinematic::{Base, Kinematic};
