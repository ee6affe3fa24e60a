//! The structure of an [`InverseDynamics`](super::InverseDynamics): its
//! structural parameters, which a compiled graph fixes
//! ([`Structure`](crate::engine::Structure)), and how the block reads them.

use crate::engine::Structure;

/// The structure of an [`InverseDynamics`](super::InverseDynamics): its index sets and the form of
/// the solve that its `prepare` derives from them and from its model. The
/// engine's block reads it from its parameters; a compiled graph fixes it
/// ([`Structure`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct InverseDynamicsStructure<'a> {
    /// `P`, the prescribed coordinates, in the order of the `qdd` input.
    pub prescribed: &'a [usize],
    /// `A`, the actuated coordinates, in the order of `u`.
    pub actuated: &'a [usize],
    /// `F`, the free coordinates (not in `P`), in increasing order.
    pub free: &'a [usize],
    /// Diagonal mass matrix and `P = A` as sets: the rows decouple.
    pub decoupled: bool,
    /// Every coordinate prescribed and a recursive inverse dynamics.
    pub recursive: bool,
    /// The model's mass matrix is constant (evaluated in `prepare`).
    pub constant_mass: bool,
}

/// `S`'s structure when it fixes one, else the one of these index sets
/// and `flags` (decoupled, recursive, constant mass).
#[inline(always)]
pub(super) fn structure_of<'a, S: Structure<InverseDynamicsStructure<'static>>>(
    prescribed: &'a [usize],
    actuated: &'a [usize],
    free: &'a [usize],
    [decoupled, recursive, constant_mass]: [bool; 3],
) -> InverseDynamicsStructure<'a> {
    match S::FIXED {
        Some(fixed) => fixed,
        None => InverseDynamicsStructure {
            prescribed,
            actuated,
            free,
            decoupled,
            recursive,
            constant_mass,
        },
    }
}
