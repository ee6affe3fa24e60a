//! The composite-rigid-body algorithm (Featherstone Table 6.2): the joint
//! space inertia matrix `M(q)`.

use super::tree::{RigidBodyTree, TreeData};
use nalgebra::DMatrix;

/// Writes the mass matrix `M(q)` (`H` in Featherstone) into `m` (`n x n`,
/// every entry written, symmetric). The transforms `data.up` must be those
/// of `q` ([`RigidBodyTree::joint_transforms`]). Children first, every
/// body's composite inertia is passed to its parent,
/// `I^c_λ += λ_X_i^* I^c_i i_X_λ`, and
///
/// ```text
/// F = I^c_i S_i,   H_ii = S_i^T F,
/// then up the path to the base: F = λ_X_j^* F, j = λ(j), H_ij = H_ji = F^T S_j
/// ```
///
/// Entries of bodies on different branches are zero. Does not allocate.
pub fn crba(tree: &RigidBodyTree, data: &mut TreeData, m: &mut DMatrix<f64>) {
    m.fill(0.0);
    for (c, b) in data.composite.iter_mut().zip(&tree.bodies) {
        *c = b.inertia;
    }
    for (i, b) in tree.bodies.iter().enumerate().rev() {
        let ic = data.composite[i];
        if let Some(p) = b.parent {
            let moved = ic.inv_transform(&data.up[i]);
            data.composite[p] = data.composite[p].plus(&moved);
        }
        let s = b.subspace();
        let mut f = ic.apply(&s);
        let ci = b.coordinate;
        m[(ci, ci)] = s.dot(&f);
        let mut j = i;
        while let Some(p) = tree.bodies[j].parent {
            f = data.up[j].inv_apply_force(&f);
            j = p;
            let bj = &tree.bodies[j];
            let hij = bj.subspace().dot(&f);
            m[(ci, bj.coordinate)] = hij;
            m[(bj.coordinate, ci)] = hij;
        }
    }
}
