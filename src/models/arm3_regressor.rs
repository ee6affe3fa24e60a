//! The regressor form of [`Arm3`]: with `L2`, `L3` and `g` known, `M` and
//! `h` of Eq. 8 are linear in `theta = [Theta, m2, m3]`,
//!
//! ```text
//! M = Theta M_Theta + m2 M_m2 + m3 M_m3,   C likewise,   g = m2 g_m2 + m3 g_m3
//! Y(q, qd, v, a) = [ M_p a + C_p(q, qd) v + g_p ]   (one column per p)
//! ```
//!
//! `C` from the Christoffel symbols of `M`,
//! `C_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) qd_i`. Only
//! `M11` (of `q2`, `q3`), `M22` and `M23` (of `q3`) vary; with
//! `D2 = dM11/dq2`, `D3 = dM11/dq3`, `E = dM22/dq3`, `F = dM23/dq3`:
//!
//! ```text
//!     [ (D2 qd2 + D3 qd3)/2   D2 qd1/2   D3 qd1/2          ]
//! C = [ -D2 qd1/2             E qd3/2    E qd2/2 + F qd3   ]
//!     [ -D3 qd1/2             -E qd2/2   0                 ]
//! ```
//!
//! so that `Mdot - 2C` is skew-symmetric and `C qd + g = h`. Per unit mass
//! (`Theta` only adds `M11 = 1`):
//!
//! ```text
//! m2:  M11 = L2^2 c2^2/4,  M22 = L2^2/4,  D2 = -L2^2 c2 s2/2,  g2 = g L2 c2/2
//! m3:  M11 = L3^2 c23^2/4 + L2^2 c2^2 + L2 L3 c23 c2/2
//!      M22 = L3^2/4 + L2^2 + L2 L3 c3/2,  M23 = L3^2/4 + L2 L3 c3/4,  M33 = L3^2/4
//!      D2 = -L3^2 c23 s23/2 - 2 L2^2 c2 s2 - L2 L3 (s23 c2 + c23 s2)/2
//!      D3 = -L3^2 c23 s23/2 - L2 L3 s23 c2/2,  E = -L2 L3 s3/2,  F = -L2 L3 s3/4
//!      g2 = g (L2 c2 + L3 c23/2),  g3 = g L3 c23/2
//! ```

use super::Arm3;
use nalgebra::DMatrix;

/// The terms of one unit mass: `M`'s varying entries, their derivatives
/// and the gravity torques.
#[derive(Default)]
struct Part {
    m11: f64,
    m22: f64,
    m23: f64,
    m33: f64,
    d2: f64,
    d3: f64,
    e: f64,
    f: f64,
    g2: f64,
    g3: f64,
}

impl Part {
    /// `C(q, qd)` of this part's derivatives (module docs), column-major.
    fn coriolis(&self, qd: &[f64]) -> [f64; 9] {
        let Part { d2, d3, e, f, .. } = *self;
        let (qd1, qd2, qd3) = (qd[0], qd[1], qd[2]);
        [
            (d2 * qd2 + d3 * qd3) / 2.0,
            -d2 * qd1 / 2.0,
            -d3 * qd1 / 2.0,
            d2 * qd1 / 2.0,
            e * qd3 / 2.0,
            -e * qd2 / 2.0,
            d3 * qd1 / 2.0,
            e * qd2 / 2.0 + f * qd3,
            0.0,
        ]
    }

    /// `M_p a + C_p v + g_p`.
    fn column(&self, qd: &[f64], v: &[f64], a: &[f64]) -> [f64; 3] {
        let c = self.coriolis(qd);
        let cv = |r: usize| c[r] * v[0] + c[3 + r] * v[1] + c[6 + r] * v[2];
        [
            self.m11 * a[0] + cv(0),
            self.m22 * a[1] + self.m23 * a[2] + cv(1) + self.g2,
            self.m23 * a[1] + self.m33 * a[2] + cv(2) + self.g3,
        ]
    }

    /// `self * s + other * t`.
    fn combine(&self, s: f64, other: &Part, t: f64) -> Part {
        let mix = |x: f64, y: f64| x * s + y * t;
        Part {
            m11: mix(self.m11, other.m11),
            m22: mix(self.m22, other.m22),
            m23: mix(self.m23, other.m23),
            m33: mix(self.m33, other.m33),
            d2: mix(self.d2, other.d2),
            d3: mix(self.d3, other.d3),
            e: mix(self.e, other.e),
            f: mix(self.f, other.f),
            g2: mix(self.g2, other.g2),
            g3: mix(self.g3, other.g3),
        }
    }
}

impl Arm3 {
    /// The parts of `m2` and `m3` at `q` (module docs).
    fn parts(&self, q: &[f64]) -> (Part, Part) {
        let (l2, l3, g) = (self.l2, self.l3, self.g);
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        let m2 = Part {
            m11: l2 * l2 * c2 * c2 / 4.0,
            m22: l2 * l2 / 4.0,
            d2: -l2 * l2 * c2 * s2 / 2.0,
            g2: g * l2 * c2 / 2.0,
            ..Part::default()
        };
        let m3 = Part {
            m11: l3 * l3 * c23 * c23 / 4.0 + l2 * l2 * c2 * c2 + l2 * l3 * c23 * c2 / 2.0,
            m22: l3 * l3 / 4.0 + l2 * l2 + l2 * l3 * c3 / 2.0,
            m23: l3 * l3 / 4.0 + l2 * l3 * c3 / 4.0,
            m33: l3 * l3 / 4.0,
            d2: -l3 * l3 * c23 * s23 / 2.0
                - 2.0 * l2 * l2 * c2 * s2
                - l2 * l3 * (s23 * c2 + c23 * s2) / 2.0,
            d3: -l3 * l3 * c23 * s23 / 2.0 - l2 * l3 * s23 * c2 / 2.0,
            e: -l2 * l3 * s3 / 2.0,
            f: -l2 * l3 * s3 / 4.0,
            g2: g * (l2 * c2 + l3 * c23 / 2.0),
            g3: g * l3 * c23 / 2.0,
        };
        (m2, m3)
    }

    /// `C(q, qd)` into `c` (3 x 3), Christoffel symbols of `M` (module
    /// docs; `Theta` adds a constant to `M11` and nothing to `C`).
    pub(super) fn coriolis_into(&self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) {
        let (p2, p3) = self.parts(q);
        let total = p2.combine(self.m2, &p3, self.m3);
        c.as_mut_slice().copy_from_slice(&total.coriolis(qd));
    }

    /// `Y(q, qd, v, a)` into `y` (3 x 3): the columns of `Theta`, `m2`,
    /// `m3` (module docs).
    pub(super) fn regressor_into(
        &self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    ) {
        let (p2, p3) = self.parts(q);
        let (y2, y3) = (p2.column(qd, v, a), p3.column(qd, v, a));
        let entries = [a[0], 0.0, 0.0, y2[0], y2[1], y2[2], y3[0], y3[1], y3[2]];
        y.as_mut_slice().copy_from_slice(&entries);
    }
}
