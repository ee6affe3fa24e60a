//! The recursive Newton-Euler algorithm (Featherstone Table 5.1):
//! `tau = M(q) qdd + h(q, qd)` in `O(n)`.

use super::spatial::{Motion, Vec3};
use super::tree::{RigidBodyTree, TreeData};

/// Inverse dynamics by RNEA: writes `tau = M(q) qdd + h(q, qd)` into `tau`
/// (one component per coordinate), with `qdd = 0` when `qdd` is `None`
/// (then `tau = h`, Pinocchio's `nonLinearEffects`). The transforms
/// `data.up` must be those of `q` ([`RigidBodyTree::joint_transforms`]).
///
/// Gravity enters as a fictitious upward acceleration of the base,
/// `a_0 = -[0; g]`. Forward pass, for every body `i` with parent `λ(i)`:
///
/// ```text
/// v_J = S_i qd_i
/// v_i = i_X_λ v_λ + v_J
/// a_i = i_X_λ a_λ + S_i qdd_i + v_i × v_J
/// f_i = I_i a_i + v_i ×* I_i v_i
/// ```
///
/// backward pass, children first: `tau_i = S_i^T f_i`,
/// `f_λ += λ_X_i^* f_i`. Does not allocate.
pub fn rnea(
    tree: &RigidBodyTree,
    data: &mut TreeData,
    qd: &[f64],
    qdd: Option<&[f64]>,
    tau: &mut [f64],
) {
    let base = Motion {
        ang: Vec3::zeros(),
        lin: -tree.gravity,
    };
    for (i, b) in tree.bodies.iter().enumerate() {
        let x = &data.up[i];
        let s = b.subspace();
        let vj = s.scaled(qd[b.coordinate]);
        let (v_parent, a_parent) = match b.parent {
            Some(p) => (x.apply_motion(&data.v[p]), x.apply_motion(&data.a[p])),
            None => (Motion::zero(), x.apply_motion(&base)),
        };
        let v = v_parent.plus(&vj);
        let mut a = a_parent.plus(&v.cross_motion(&vj));
        if let Some(qdd) = qdd {
            a = a.plus(&s.scaled(qdd[b.coordinate]));
        }
        let f = b
            .inertia
            .apply(&a)
            .plus(&v.cross_force(&b.inertia.apply(&v)));
        data.v[i] = v;
        data.a[i] = a;
        data.f[i] = f;
    }
    for (i, b) in tree.bodies.iter().enumerate().rev() {
        tau[b.coordinate] = b.subspace().dot(&data.f[i]);
        if let Some(p) = b.parent {
            let f = data.up[i].inv_apply_force(&data.f[i]);
            data.f[p] = data.f[p].plus(&f);
        }
    }
}
