//! Rigid-body dynamics of kinematic trees in spatial-vector form
//! (Featherstone, *Rigid Body Dynamics Algorithms*, 2008): the algebra
//! ([`spatial`]), the tree and its workspace ([`tree`]), the
//! composite-rigid-body algorithm for `M(q)` ([`crba()`]) and the recursive
//! Newton-Euler algorithm for `M(q) qdd + h(q, qd)` ([`rnea()`]).
//!
//! Checked against Pinocchio by `scripts/check_pinocchio.py` on the robots
//! under `robots/`, and against the hand-written models in
//! `tests/models/urdf.rs`.

pub mod crba;
pub mod rnea;
pub mod spatial;
pub mod tree;

pub use crba::crba;
pub use rnea::rnea;
pub use tree::{Body, JointKind, RigidBodyTree, TreeData};
