//! Slotine and Li's regressor of a kinematic tree: `Y(q, qd, v, a)` with
//! `Y theta = M(q) a + C(q, qd) v + g(q)`, linear in the 10 standard
//! inertial parameters of every body (Atkeson, An and Hollerbach 1986;
//! the Coriolis factorisation of Echeandia and Wensing 2021, the one of
//! Pinocchio's `computeCoriolisMatrix`).
//!
//! The forward pass ([`reference_pass`]) gives, for every body `i` with
//! parent `λ(i)`, the body velocity `v_i` (from `qd`), the reference
//! velocity `v_ri` (from `v`) and the reference acceleration `a_ri` (from
//! `a`, with gravity as the base's upward acceleration `a_r0 = -[0; g]`, as
//! in [`super::rnea()`]):
//!
//! ```text
//! v_i  = i_X_λ v_λ  + S_i qd_i
//! v_ri = i_X_λ v_rλ + S_i v_i
//! a_ri = i_X_λ a_rλ + S_i a_i + v_i × (S_i v_i)
//! ```
//!
//! and the body's force is `f_i = I_i a_ri + B(I_i, v_i) v_ri` with
//!
//! ```text
//! B(I, v) = 1/2 [ (v ×*) I + (I v) x̄* - I (v ×) ],   (f x̄*) u = u ×* f,
//! ```
//!
//! so that `B(I, v) v = v ×* I v` (at `v = qd`, `a = qdd` the pass is RNEA)
//! and the joint-space `C` it gives makes `Mdot - 2C` skew-symmetric.
//! `f_i` is linear in body `i`'s parameters `π_i`
//! ([`super::spatial::Inertia::parameters`]): `f_i = Y_i π_i` with the
//! `6 x 10` matrix
//!
//! ```text
//! Y_i = K(a_ri - 1/2 v_i × v_ri) + 1/2 [ v_i ×* K(v_ri) + v_ri ×* K(v_i) ]
//! ```
//!
//! where `K(w)` is the map `π -> I(π) w` ([`parameter_map`]). The joints
//! carry the forces of their subtrees, so the rows of `Y` for body `i`'s
//! columns are `Y[j, i] = S_j^T (j_X_i^* Y_i) = (i_X_j S_j)^T Y_i` for
//! every ancestor-or-self `j` of `i`, zero elsewhere.

use super::spatial::{Force, Motion, Vec3};
use super::tree::{RigidBodyTree, TreeData};
use nalgebra::DMatrix;

/// The number of inertial parameters of a body.
pub const PARAMETERS: usize = 10;

/// The columns of the `6 x 10` matrix `K(w)` of the linear map
/// `π -> I(π) w`, `π = [m, h_x, h_y, h_z, Ī_xx, Ī_xy, Ī_yy, Ī_xz, Ī_yz, Ī_zz]`
/// and `w = [ω; u]`, from `I w = [Ī ω + h × u; m u - h × ω]`:
///
/// ```text
///          m    h               Ī (xx, xy, yy, xz, yz, zz)
/// ang  [   0   -u×    ωx ωy 0  ωz 0  0  ]
///      [              0  ωx ωy 0  ωz 0  ]
///      [              0  0  0  ωx ωy ωz ]
/// lin  [   u    ω×    0                 ]
/// ```
#[inline]
pub fn parameter_map(w: &Motion) -> [Force; PARAMETERS] {
    let (o, u) = (&w.ang, &w.lin);
    let z = Vec3::zeros();
    let f = |ang: Vec3, lin: Vec3| Force { ang, lin };
    [
        f(z, *u),
        f(Vec3::new(0.0, -u.z, u.y), Vec3::new(0.0, o.z, -o.y)),
        f(Vec3::new(u.z, 0.0, -u.x), Vec3::new(-o.z, 0.0, o.x)),
        f(Vec3::new(-u.y, u.x, 0.0), Vec3::new(o.y, -o.x, 0.0)),
        f(Vec3::new(o.x, 0.0, 0.0), z),
        f(Vec3::new(o.y, o.x, 0.0), z),
        f(Vec3::new(0.0, o.y, 0.0), z),
        f(Vec3::new(o.z, 0.0, o.x), z),
        f(Vec3::new(0.0, o.z, o.y), z),
        f(Vec3::new(0.0, 0.0, o.z), z),
    ]
}

/// The forward pass: `v_i`, `v_ri`, `a_ri` of every body into `data.v`,
/// `data.vr`, `data.ar` (module docs), from `qd`, `v`, `a`; with gravity
/// (the base's upward acceleration `-[0; g]`) when `gravity` is true. The
/// transforms `data.up` must be those of `q`
/// ([`RigidBodyTree::joint_transforms`]). Does not allocate.
pub fn reference_pass(
    tree: &RigidBodyTree,
    data: &mut TreeData,
    qd: &[f64],
    v: &[f64],
    a: &[f64],
    gravity: bool,
) {
    let base = Motion {
        ang: Vec3::zeros(),
        lin: if gravity {
            -tree.gravity
        } else {
            Vec3::zeros()
        },
    };
    for (i, b) in tree.bodies.iter().enumerate() {
        let x = &data.up[i];
        let s = b.subspace();
        let c = b.coordinate;
        let (vp, vrp, arp) = match b.parent {
            Some(p) => (
                x.apply_motion(&data.v[p]),
                x.apply_motion(&data.vr[p]),
                x.apply_motion(&data.ar[p]),
            ),
            None => (Motion::zero(), Motion::zero(), x.apply_motion(&base)),
        };
        let vi = vp.plus(&s.scaled(qd[c]));
        let sv = s.scaled(v[c]);
        data.vr[i] = vrp.plus(&sv);
        data.ar[i] = arp.plus(&s.scaled(a[c])).plus(&vi.cross_motion(&sv));
        data.v[i] = vi;
    }
}

/// The `6 x 10` regressor `Y_i` of body `i`'s force
/// `f_i = I_i a_ri + B(I_i, v_i) v_ri` (module docs), as its 10 columns.
#[inline]
pub fn body_regressor(v: &Motion, vr: &Motion, ar: &Motion) -> [Force; PARAMETERS] {
    let mut y = parameter_map(&ar.plus(&v.cross_motion(vr).scaled(-0.5)));
    let k_vr = parameter_map(vr);
    let k_v = parameter_map(v);
    for ((y, kr), kv) in y.iter_mut().zip(&k_vr).zip(&k_v) {
        let g = v.cross_force(kr).plus(&vr.cross_force(kv));
        y.ang += g.ang * 0.5;
        y.lin += g.lin * 0.5;
    }
    y
}

/// Writes Slotine and Li's regressor `Y(q, qd, v, a)` into `y`
/// (`n x 10 n`, every entry written): row `k` is coordinate `k`, columns
/// `10 i .. 10 i + 10` are body `i`'s parameters
/// ([`super::spatial::Inertia::parameters`], bodies in the tree's order),
/// so that `Y theta = M(q) a + C(q, qd) v + g(q)`. The transforms
/// `data.up` must be those of `q`. Instead of moving body `i`'s 10 columns
/// up its path (`j_X_i^* Y_i`), each ancestor's `S_j` is moved down once,
/// `i_X_j S_j = i_X_λ (λ_X_j S_j)` (`data.subspaces`), and
/// `Y[j, i] = (i_X_j S_j)^T Y_i`: per pair of a body and an ancestor one
/// motion transform and 10 dot products. Does not allocate when `data`
/// was made by [`RigidBodyTree::regressor_data`]; a workspace made by
/// [`RigidBodyTree::data`] gets its `n x n` subspaces at the first call.
pub fn regressor(
    tree: &RigidBodyTree,
    data: &mut TreeData,
    qd: &[f64],
    v: &[f64],
    a: &[f64],
    y: &mut DMatrix<f64>,
) {
    reference_pass(tree, data, qd, v, a, true);
    let n = tree.len();
    if data.subspaces.len() < n * n {
        data.subspaces.resize(n * n, Motion::zero());
    }
    y.fill(0.0);
    for (i, b) in tree.bodies.iter().enumerate() {
        // i_X_j S_j for every ancestor-or-self j, from the parent's row
        let (before, after) = data.subspaces.split_at_mut(i * n);
        let mine = &mut after[..n];
        mine[i] = b.subspace();
        if let Some(p) = b.parent {
            let parent = &before[p * n..(p + 1) * n];
            let mut up = Some(p);
            while let Some(j) = up {
                mine[j] = data.up[i].apply_motion(&parent[j]);
                up = tree.bodies[j].parent;
            }
        }
        let cols = body_regressor(&data.v[i], &data.vr[i], &data.ar[i]);
        let mut at = Some(i);
        while let Some(j) = at {
            let (s, row) = (&mine[j], tree.bodies[j].coordinate);
            for (p, f) in cols.iter().enumerate() {
                y[(row, PARAMETERS * i + p)] = s.dot(f);
            }
            at = tree.bodies[j].parent;
        }
    }
}
