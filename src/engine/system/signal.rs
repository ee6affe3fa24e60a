//! Signal types: the kind and dimension every port carries (docs/SPECIFICATION.md §3).

use serde::{Deserialize, Serialize};
use std::fmt;

/// The physical kind of a signal.
///
/// Connecting two ports of different kinds is a load-time error. The motion
/// kinds form a chain (`position` → `velocity` → `acceleration` → `jerk`) along
/// which differentiating blocks shift.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Kind {
    /// A generalised coordinate (rad or m).
    Position,
    /// First time derivative of a coordinate.
    Velocity,
    /// Second time derivative of a coordinate.
    Acceleration,
    /// Third time derivative of a coordinate.
    Jerk,
    /// A generalised force (N or N m).
    Force,
    /// The abstract rotation angle of a deformation law (rad).
    Angle,
    /// Anything else (dimensionless or unspecified units).
    Scalar,
}

impl Kind {
    /// The kind of the time derivative of a signal of this kind.
    ///
    /// Motion kinds shift by one order; `jerk` has no named derivative and
    /// returns `None`. The derivative of a force, an angle or a scalar is a
    /// `scalar`.
    pub fn derivative(self) -> Option<Kind> {
        match self {
            Kind::Position => Some(Kind::Velocity),
            Kind::Velocity => Some(Kind::Acceleration),
            Kind::Acceleration => Some(Kind::Jerk),
            Kind::Jerk => None,
            Kind::Force | Kind::Angle | Kind::Scalar => Some(Kind::Scalar),
        }
    }

    /// The kind of the `order`-th derivative of a signal of this kind.
    pub fn nth_derivative(self, order: usize) -> Option<Kind> {
        (0..order).try_fold(self, |k, _| k.derivative())
    }

    /// The motion kind of the `order`-th derivative of a position
    /// (`0` → position, ..., `3` → jerk).
    pub fn motion(order: usize) -> Option<Kind> {
        Kind::Position.nth_derivative(order)
    }

    /// Every kind, in declaration order.
    pub const ALL: [Kind; 7] = [
        Kind::Position,
        Kind::Velocity,
        Kind::Acceleration,
        Kind::Jerk,
        Kind::Force,
        Kind::Angle,
        Kind::Scalar,
    ];
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Kind::Position => "position",
            Kind::Velocity => "velocity",
            Kind::Acceleration => "acceleration",
            Kind::Jerk => "jerk",
            Kind::Force => "force",
            Kind::Angle => "angle",
            Kind::Scalar => "scalar",
        })
    }
}

/// The type of a signal: its kind and its dimension (number of components).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Signal {
    /// Number of components, at least 1.
    pub dim: usize,
    /// Physical kind.
    pub kind: Kind,
}

impl Signal {
    /// A signal of `dim` components of the given kind.
    pub const fn new(dim: usize, kind: Kind) -> Self {
        Signal { dim, kind }
    }
}

impl fmt::Display for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}[{}]", self.kind, self.dim)
    }
}
