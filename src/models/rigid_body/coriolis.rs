//! The Coriolis matrix `C(q, qd)` of a kinematic tree, with `Mdot - 2C`
//! skew-symmetric and `C(q, qd) qd + g(q) = h(q, qd)`: the one of
//! Pinocchio's `computeCoriolisMatrix` (Echeandia and Wensing 2021), the
//! `C` of the regressor's factorisation ([`mod@super::regressor`]).

use super::spatial::{Force, Inertia, Motion, Vec3};
use super::tree::{RigidBodyTree, TreeData};
use nalgebra::DMatrix;

/// The force `I a_r + B(I, v) v_r` of a body of inertia `I`, velocity
/// `v`, reference velocity `v_r` and reference acceleration `a_r`, with
/// `B(I, v) u = 1/2 [ v ×* (I u) + u ×* (I v) - I (v × u) ]`
/// ([`mod@super::regressor`]'s module docs).
#[inline]
pub fn reference_force(inertia: &Inertia, v: &Motion, vr: &Motion, ar: &Motion) -> Force {
    let f = inertia.apply(&ar.plus(&v.cross_motion(vr).scaled(-0.5)));
    let g = v
        .cross_force(&inertia.apply(vr))
        .plus(&vr.cross_force(&inertia.apply(v)));
    Force {
        ang: f.ang + g.ang * 0.5,
        lin: f.lin + g.lin * 0.5,
    }
}

/// Writes `C(q, qd)` into `c` (`n x n`, every entry written). Column `k`
/// is the joint force of the reference pass ([`mod@super::regressor`]'s
/// module docs) with `v = e_k`, `a = 0` and no gravity: the body
/// velocities `v_i` once, then per column a forward pass
/// (`v_ri = i_X_λ v_rλ + S_i δ_ik`, `a_ri = i_X_λ a_rλ + v_i × S_i δ_ik`)
/// and a backward one (`f_λ += λ_X_i^* f_i`, `C_jk = S_j^T f_j`):
/// `O(n^2)` body operations. The transforms `data.up` must be those of `q`
/// ([`RigidBodyTree::joint_transforms`]). Does not allocate.
pub fn coriolis(tree: &RigidBodyTree, data: &mut TreeData, qd: &[f64], c: &mut DMatrix<f64>) {
    for (i, b) in tree.bodies.iter().enumerate() {
        let vp = match b.parent {
            Some(p) => data.up[i].apply_motion(&data.v[p]),
            None => Motion::zero(),
        };
        data.v[i] = vp.plus(&b.subspace().scaled(qd[b.coordinate]));
    }
    let zero = Motion::zero();
    for k in 0..tree.len() {
        for (i, b) in tree.bodies.iter().enumerate() {
            let x = &data.up[i];
            let (mut vr, mut ar) = match b.parent {
                Some(p) => (x.apply_motion(&data.vr[p]), x.apply_motion(&data.ar[p])),
                None => (zero, zero),
            };
            if b.coordinate == k {
                let s = b.subspace();
                vr = vr.plus(&s);
                ar = ar.plus(&data.v[i].cross_motion(&s));
            }
            data.vr[i] = vr;
            data.ar[i] = ar;
            data.f[i] = if vr.ang == Vec3::zeros()
                && vr.lin == Vec3::zeros()
                && ar.ang == Vec3::zeros()
                && ar.lin == Vec3::zeros()
            {
                Force::zero()
            } else {
                reference_force(&b.inertia, &data.v[i], &vr, &ar)
            };
        }
        for (i, b) in tree.bodies.iter().enumerate().rev() {
            c[(b.coordinate, k)] = b.subspace().dot(&data.f[i]);
            if let Some(p) = b.parent {
                let f = data.up[i].inv_apply_force(&data.f[i]);
                data.f[p] = data.f[p].plus(&f);
            }
        }
    }
}
