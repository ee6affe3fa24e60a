//! Rigid-body dynamics of kinematic trees in spatial-vector form
//! (Featherstone, *Rigid Body Dynamics Algorithms*, 2008): the algebra
//! ([`spatial`]), the tree and its workspace ([`tree`]), the
//! composite-rigid-body algorithm for `M(q)` ([`crba()`]), the recursive
//! Newton-Euler algorithm for `M(q) qdd + h(q, qd)` ([`rnea()`]), the
//! Coriolis matrix `C(q, qd)` ([`coriolis()`]) and Slotine and Li's
//! regressor `Y(q, qd, v, a)` ([`regressor()`]):
//!
//! ```text
//! Y(q, qd, v, a) theta = M(q) a + C(q, qd) v + g(q)
//! C(q, qd) qd + g(q) = h(q, qd),   g(q) = h(q, 0),   Mdot - 2C skew-symmetric
//! ```
//!
//! - `theta` holds the 10 standard inertial parameters of every body, in
//!   the tree's order of bodies (parents first, as Pinocchio's joints):
//!   `[m, m c_x, m c_y, m c_z, Ī_xx, Ī_xy, Ī_yy, Ī_xz, Ī_yz, Ī_zz]`, in the
//!   body's (joint's) frame, `c` its centre of mass and `Ī` its rotational
//!   inertia about the frame's origin (Pinocchio's
//!   `Inertia.toDynamicParameters()`; [`spatial::Inertia::parameters`]).
//!   `Y` is `n x 10 n`, row `k` the coordinate `k`.
//! - `C` is Pinocchio's (`computeCoriolisMatrix`): per body
//!   `B(I, v) = 1/2 [(v ×*) I + (I v) x̄* - I (v ×)]`, the factorisation of
//!   Echeandia and Wensing (2021) ([`mod@regressor`]'s module docs). At
//!   `v = qd`, `a = qdd` the regressor's pass is RNEA, so
//!   `Y(q, qd, qd, qdd) = pinocchio.computeJointTorqueRegressor`.
//!
//! Checked against Pinocchio by `scripts/check_pinocchio.py` on the robots
//! under `robots/`, and against the hand-written models in
//! `tests/models/urdf.rs`.

pub mod coriolis;
pub mod crba;
pub mod regressor;
pub mod rnea;
pub mod spatial;
pub mod tree;

pub use coriolis::coriolis;
pub use crba::crba;
pub use regressor::regressor;
pub use rnea::rnea;
pub use tree::{Body, JointKind, RigidBodyTree, TreeData};
