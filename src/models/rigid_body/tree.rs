//! The kinematic tree (Featherstone ch. 4): bodies numbered so that every
//! parent comes before its children, one joint of one degree of freedom
//! per body (Pinocchio's `Model`), and the per-evaluation workspace
//! (Pinocchio's `Data`).

use super::spatial::{Force, Inertia, Motion, Transform, Vec3, axis_rotation};

/// The joint between a body and its parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis by the coordinate's angle (rad); URDF
    /// `revolute` and `continuous`.
    Revolute,
    /// Translation along the axis by the coordinate (m).
    Prismatic,
}

/// A body of the tree with the joint that connects it to its parent.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// The joint's name (the coordinate's name).
    pub joint: String,
    /// The parent body, `None` for the fixed base.
    pub parent: Option<usize>,
    /// The coordinate `q[coordinate]` of this body's joint.
    pub coordinate: usize,
    /// The joint's kind.
    pub kind: JointKind,
    /// The joint axis, a unit vector in the body's frame.
    pub axis: Vec3,
    /// The tree transform `X_T`: from the parent's frame to the body's
    /// frame at `q = 0` (Featherstone §4.2).
    pub tree: Transform,
    /// The body's inertia about its own origin, in its frame.
    pub inertia: Inertia,
}

impl Body {
    /// The motion subspace `S` of the joint (constant in the body frame):
    /// `[a; 0]` for a revolute joint, `[0; a]` for a prismatic one.
    #[inline]
    pub fn subspace(&self) -> Motion {
        match self.kind {
            JointKind::Revolute => Motion {
                ang: self.axis,
                lin: Vec3::zeros(),
            },
            JointKind::Prismatic => Motion {
                ang: Vec3::zeros(),
                lin: self.axis,
            },
        }
    }

    /// `i_X_λ(q) = X_J(q) X_T` (Featherstone Eq. 4.6 and Table 4.1).
    #[inline]
    pub fn transform_from_parent(&self, q: f64) -> Transform {
        match self.kind {
            JointKind::Revolute => Transform {
                rot: axis_rotation(&self.axis, -q) * self.tree.rot,
                pos: self.tree.pos,
            },
            JointKind::Prismatic => Transform {
                rot: self.tree.rot,
                pos: self.tree.pos + self.tree.rot.tr_mul(&(self.axis * q)),
            },
        }
    }
}

/// A kinematic tree on a fixed base, with gravity (Pinocchio's `Model`).
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBodyTree {
    /// The bodies, every parent before its children.
    pub bodies: Vec<Body>,
    /// Gravitational acceleration in the base frame (m/s^2).
    pub gravity: Vec3,
}

/// The workspace of one evaluation (Pinocchio's `Data`): per body, the
/// transform from the parent, velocity, acceleration, force, composite
/// inertia, and the reference velocity and acceleration and the ancestors'
/// motion subspaces of the regressor. Made
/// once by [`RigidBodyTree::data`] (or [`RigidBodyTree::regressor_data`]
/// for the regressor); the algorithms do not allocate.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeData {
    /// `i_X_λ(q)` per body.
    pub up: Vec<Transform>,
    /// Spatial velocities `v_i`.
    pub v: Vec<Motion>,
    /// Spatial accelerations `a_i`.
    pub a: Vec<Motion>,
    /// Spatial forces `f_i` transmitted by the joints.
    pub f: Vec<Force>,
    /// Composite inertias `I^c_i` of the subtrees.
    pub composite: Vec<Inertia>,
    /// Reference velocities `v_ri` of the regressor's and the Coriolis
    /// matrix's passes ([`mod@super::regressor`], [`mod@super::coriolis`]).
    pub vr: Vec<Motion>,
    /// Reference accelerations `a_ri` of those passes.
    pub ar: Vec<Motion>,
    /// `n x n`, row-major: entry `(i, j)` is `i_X_j S_j`, the motion
    /// subspace of an ancestor-or-self `j` of body `i` in `i`'s frame (the
    /// regressor's; other entries are not read). Empty unless made by
    /// [`RigidBodyTree::regressor_data`]: 48 n^2 bytes, 1.2 GB for a chain
    /// of 5,000 bodies, that only the regressor reads.
    pub subspaces: Vec<Motion>,
}

impl RigidBodyTree {
    /// Number of bodies (= degrees of freedom).
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// Whether the tree has no movable body.
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }

    /// A workspace for this tree.
    pub fn data(&self) -> TreeData {
        let n = self.len();
        TreeData {
            up: vec![Transform::identity(); n],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            composite: vec![Inertia::zero(); n],
            vr: vec![Motion::zero(); n],
            ar: vec![Motion::zero(); n],
            subspaces: Vec::new(),
        }
    }

    /// A workspace for this tree with the regressor's `n x n` motion
    /// subspaces ([`TreeData::subspaces`]) as well, so that
    /// [`super::regressor::regressor`] does not allocate.
    pub fn regressor_data(&self) -> TreeData {
        let n = self.len();
        TreeData {
            subspaces: vec![Motion::zero(); n * n],
            ..self.data()
        }
    }

    /// The transforms `i_X_λ(q)` of every body into `data.up`: the part of
    /// the forward pass that CRBA and RNEA share.
    pub fn joint_transforms(&self, q: &[f64], data: &mut TreeData) {
        for (b, up) in self.bodies.iter().zip(&mut data.up) {
            *up = b.transform_from_parent(q[b.coordinate]);
        }
    }
}
