//! The regressor form of [`PlanarArm`]: with the lengths, `g` and
//! `link_mass` known, `M` and `h` are linear in the masses,
//! `theta = [m_0, ..., m_{N-1}]`.
//!
//! In absolute angles (`phi = S q`, [`PlanarArm`]'s docs) the Christoffel
//! symbols of `D(phi)`, `D_ij = C_ij cos(phi_i - phi_j) + delta_ij I_i`,
//! give `C^phi_ij = C_ij sin(phi_i - phi_j) phid_j`, and in the joint
//! coordinates `C = S^T C^phi S` (`S` is constant): `C qd + g = h` and
//! `Mdot - 2C` is skew-symmetric. Per unit mass `m_k`, with the levers
//! `a_ki` (`l_i` for `i < k`, `c l_k` for `i = k`, 0 beyond),
//! `alpha = S a`, `beta = S v` and `w_j = phid_j beta_j`, the generalised
//! force on the absolute angles is
//!
//! ```text
//! f^k_i = a_ki [ cos(phi_i) (P_k + g) + sin(phi_i) Q_k ] + delta_ik l_k^2/12 alpha_k (rods)
//! P_k = sum_j a_kj (cos(phi_j) alpha_j - sin(phi_j) w_j)
//! Q_k = sum_j a_kj (sin(phi_j) alpha_j + cos(phi_j) w_j)
//! ```
//!
//! and column `k` of `Y` is `S^T f^k` (suffix sums): `O(N^2)` in all, as
//! `C` (one entry each, then the two-dimensional suffix sums of `M`).

use super::planar_arm::{AbsoluteAngles, STACK_LINKS, suffix_sums};
use super::{LinkMass, Model, PlanarArm};
use nalgebra::DMatrix;

impl PlanarArm {
    /// `C(q, qd)` into `c` (`N x N`): `S^T C^phi S` (module docs).
    pub(super) fn coriolis_into(&self, q: &[f64], qd: &[f64], cm: &mut DMatrix<f64>) {
        let n = self.dof();
        // sin, cos and rate of the absolute angles, on the stack as for M
        let mut cache = [(0.0_f64, 0.0_f64, 0.0_f64); STACK_LINKS];
        let cached = n <= STACK_LINKS;
        if cached {
            let (mut phi, mut phid) = (0.0, 0.0);
            for ((e, q), qd) in cache.iter_mut().zip(q).zip(qd) {
                phi += q;
                phid += qd;
                let (s, c) = f64::sin_cos(phi);
                *e = (s, c, phid);
            }
        }
        let angle = |i: usize| {
            if cached {
                cache[i]
            } else {
                let (s, c) = q[..=i].iter().sum::<f64>().sin_cos();
                (s, c, qd[..=i].iter().sum::<f64>())
            }
        };
        let (l, ms, c) = (&self.lengths, &self.masses, self.own_lever());
        let data = cm.as_mut_slice();
        // C_ij = l_i l_j (c m_j + T_j) for i < j, T_j the mass beyond link j
        let mut tail = 0.0;
        for j in (0..n).rev() {
            let (sj, cj, wj) = angle(j);
            let carried = c * ms[j] + tail;
            for i in 0..j {
                let (si, ci, wi) = angle(i);
                let cij = l[i] * l[j] * carried;
                let sin_ij = si * cj - ci * sj;
                data[j * n + i] = cij * sin_ij * wj;
                data[i * n + j] = -cij * sin_ij * wi;
            }
            data[j * n + j] = 0.0;
            tail += ms[j];
        }
        suffix_sums(n, data);
    }

    /// `Y(q, qd, v, a)` into `y` (`N x N`, column `k` the mass `m_k`;
    /// module docs).
    pub(super) fn regressor_into(
        &self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    ) {
        let n = self.dof();
        let angles = AbsoluteAngles::of(q);
        let angle = |i: usize| angles.sin_cos(q, i);
        let (l, c, g) = (&self.lengths, self.own_lever(), self.g);
        let rod = self.link_mass == LinkMass::Rod;
        let data = y.as_mut_slice();
        let (mut alpha, mut beta, mut phid) = (0.0, 0.0, 0.0);
        // sum_{j<k} l_j (cos(phi_j) alpha_j - sin(phi_j) w_j), and with sin
        let (mut below_p, mut below_q) = (0.0, 0.0);
        for k in 0..n {
            alpha += a[k];
            beta += v[k];
            phid += qd[k];
            let w = phid * beta;
            let (sk, ck) = angle(k);
            let (tp, tq) = (ck * alpha - sk * w, sk * alpha + ck * w);
            let pk = below_p + c * l[k] * tp + g;
            let qk = below_q + c * l[k] * tq;
            let col = &mut data[k * n..(k + 1) * n];
            col[k + 1..].fill(0.0);
            let mut sum = c * l[k] * (ck * pk + sk * qk);
            if rod {
                sum += l[k] * l[k] / 12.0 * alpha;
            }
            col[k] = sum;
            for r in (0..k).rev() {
                let (sr, cr) = angle(r);
                sum += l[r] * (cr * pk + sr * qk);
                col[r] = sum;
            }
            below_p += l[k] * tp;
            below_q += l[k] * tq;
        }
    }
}
