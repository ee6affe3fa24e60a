//! The controller's model boxes (docs/SPECIFICATION.md §4.6): they turn a desired motion into
//! a generalised force with an (approximate) model.
//!
//! - [`InverseDynamics`]: `M qdd + h = B u` solved for the forces and the free
//!   accelerations, given the prescribed accelerations (Figs. 1, 3, 5, 13).
//! - [`AffineModel`]: `u = a * desired + b` (Eq. 15, Fig. 13).
//! - [`SpringsJerkInverse`]: the order-3 springs model of Eq. 19 (Fig. 26).

mod affine_model;
mod inverse_dynamics;
mod springs_jerk_inverse;
mod structure;

pub use affine_model::AffineModel;
pub use inverse_dynamics::{InverseDynamics, InverseDynamicsParams};
pub use springs_jerk_inverse::SpringsJerkInverse;
pub use structure::InverseDynamicsStructure;
