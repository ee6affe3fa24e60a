//! `PlanarArm`: a serial arm of `N` links in a vertical plane.

use super::{DomainError, Dynamics, Model, Terms, check_finite, check_positive};
use crate::engine::ParamProblem;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Where the mass of a link is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LinkMass {
    /// A point mass at the far end of the link.
    Point,
    /// A uniform thin rod (centre of mass at mid-length, moment of inertia
    /// `m l^2 / 12` about it).
    Rod,
}

fn default_link_mass() -> LinkMass {
    LinkMass::Point
}

/// A serial planar arm of `N` revolute joints in a vertical plane (docs/SPECIFICATION.md
/// §4.4 extended; used to measure how the cost grows with the degrees of
/// freedom). `q_i` is the angle of link `i` relative to link `i - 1` (link
/// 0 relative to the horizontal), so the absolute angle of link `i` is
/// `phi_i = q_0 + ... + q_i`; gravity `g` points down.
///
/// - Coordinates (rad, counter-clockwise positive; 0-based `q_0 .. q_{N-1}`
///   in graph files): `q = 0` is the arm stretched horizontally, `q_0 = pi/2`
///   points link 0 straight up. Forces are joint torques (N m), torque `i`
///   acting between link `i - 1` (the base for `i = 0`) and link `i`.
/// - Gravity: `g` acts downwards in the plane, towards `phi = -pi/2`
///   (`V` grows with `sin phi_i`).
/// - Parameters: `lengths` (m, each > 0, at least one: the number of links
///   is `N`), `masses` (kg, each > 0, one per link), `g` (m/s^2, finite),
///   `link_mass` (`Point`: the link's mass at its far end, no inertia about
///   it; `Rod`: a uniform thin rod, mass at mid-length with inertia
///   `m l^2/12`; default `Point`).
/// - No domain restriction.
///
/// With `a_ki` the lever of link `i` for the mass of link `k`
/// (`a_ki = l_i` for `i < k`; `a_kk = c l_k` with `c = 1` for point masses,
/// `1/2` for rods; 0 for `i > k`), `C_ij = sum_k m_k a_ki a_kj`,
/// `G_i = sum_k m_k a_ki` and `I_i = m_i l_i^2 / 12` for rods (0 for point
/// masses), the energies in absolute angles are
///
/// ```text
/// T = 1/2 sum_ij (C_ij cos(phi_i - phi_j) + delta_ij I_i) phid_i phid_j
/// V = g sum_i G_i sin(phi_i)
/// ```
///
/// and the Euler-Lagrange equations, with `phi = S q` (`S` lower triangular
/// of ones), are exactly
///
/// ```text
/// M(q)    = S^T D S,  D_ij = C_ij cos(phi_i - phi_j) + delta_ij I_i
/// h(q,qd) = S^T [ sum_j C_ij sin(phi_i - phi_j) phid_j^2 + g G_i cos(phi_i) ]_i
/// ```
///
/// computed in `O(N^2)` (one `sin_cos` per link; `cos(phi_i - phi_j)` from
/// the angle-difference identities; `S^T D S` by two-dimensional suffix
/// sums). Coordinates in rad, forces in N m. No domain restriction.
///
/// Serialised as `PlanarArm(lengths: [..], masses: [..], g: 9.81, link_mass: Point)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanarArm {
    /// Link lengths `l_i` (m), one per link.
    pub lengths: Vec<f64>,
    /// Link masses `m_i` (kg), one per link.
    pub masses: Vec<f64>,
    /// Gravitational acceleration `g` (m/s^2).
    pub g: f64,
    /// Point masses at the link ends (default) or uniform rods.
    #[serde(default = "default_link_mass")]
    pub link_mass: LinkMass,
}

impl PlanarArm {
    /// An arm of `n` equal links of length `length` and mass `mass`.
    pub fn uniform(n: usize, length: f64, mass: f64, g: f64, link_mass: LinkMass) -> Self {
        PlanarArm {
            lengths: vec![length; n],
            masses: vec![mass; n],
            g,
            link_mass,
        }
    }

    /// Fraction of its own length at which a link's mass sits.
    pub(super) fn own_lever(&self) -> f64 {
        match self.link_mass {
            LinkMass::Point => 1.0,
            LinkMass::Rod => 0.5,
        }
    }

    /// For every link, `sum_{k > i} m_k` (the mass carried beyond it),
    /// written into `tail`.
    fn tail_masses(&self, tail: &mut [f64]) {
        let mut s = 0.0;
        for (t, m) in tail.iter_mut().zip(&self.masses).rev() {
            *t = s;
            s += m;
        }
    }

    /// Potential energy `V(q)`.
    pub fn potential(&self, q: &[f64]) -> f64 {
        let n = self.dof();
        let mut tail = vec![0.0; n];
        self.tail_masses(&mut tail);
        let c = self.own_lever();
        let mut phi = 0.0;
        let mut v = 0.0;
        for i in 0..n {
            phi += q[i];
            v += self.g * self.lengths[i] * (c * self.masses[i] + tail[i]) * phi.sin();
        }
        v
    }
}

crate::register_model!(
    PlanarArm,
    path: "fpiac::models::PlanarArm",
    summary: "a serial arm of N revolute joints in a vertical plane (docs/SPECIFICATION.md §4.4 extended): M(q) qdd + h(q, qd) = tau, N = lengths.len()",
    coordinates: "q_i (rad, i = 0..N-1) the angle of link i relative to link i-1, q_0 relative to the horizontal, counter-clockwise positive; the absolute angle of link i is phi_i = q_0 + ... + q_i; q = 0 is the arm stretched horizontally; forces are joint torques (N m)",
    gravity: "downwards in the plane, towards phi = -pi/2 (q_0 = pi/2 with the other q_i = 0 is the arm pointing straight up)",
    domain: "no restriction",
    params: [
        crate::engine::ParamInfo::new("lengths", "m", "at least one, each > 0 (finite)", "`l_i`, one per link: their number is the number of links N"),
        crate::engine::ParamInfo::new("masses", "kg", "one per link, each > 0 (finite)", "`m_i`, the mass of each link"),
        crate::engine::ParamInfo::new("g", "m/s^2", "finite", "gravitational acceleration"),
        crate::engine::ParamInfo::new("link_mass", "", "Point or Rod", "where a link's mass is: Point = at the link's far end (the next joint), no inertia of its own; Rod = a uniform thin rod, centre of mass at mid-length, inertia m l^2/12 about it").or("Point"),
    ],
    example: r#"{"PlanarArm": (lengths: [0.5, 0.5], masses: [1.0, 1.0], g: 9.81, link_mass: Rod)}"#,
);

#[typetag::serde]
impl Model for PlanarArm {
    fn dof(&self) -> usize {
        self.lengths.len()
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        if self.lengths.is_empty() {
            p.push(ParamProblem::new("lengths", "must have at least one link"));
        }
        if self.masses.len() != self.lengths.len() {
            p.push(ParamProblem::new(
                "masses",
                format!(
                    "has {} values but `lengths` has {}: one mass per link",
                    self.masses.len(),
                    self.lengths.len()
                ),
            ));
        }
        for (i, &l) in self.lengths.iter().enumerate() {
            check_positive(&format!("lengths[{i}]"), l, "a link length", &mut p);
        }
        for (i, &m) in self.masses.iter().enumerate() {
            check_positive(&format!("masses[{i}]"), m, "a mass", &mut p);
        }
        check_finite("g", self.g, &mut p);
        p
    }

    /// The masses `[m_0, ..., m_{N-1}]` (kg): `M` and `h` are linear in
    /// them with the lengths, `g` and `link_mass` known
    /// (`planar_arm_regressor.rs`).
    fn regressor_parameters(&self) -> Option<Vec<f64>> {
        Some(self.masses.clone())
    }

    /// `masses[0]`, `masses[1]`, ...
    fn regressor_parameter_names(&self) -> Vec<String> {
        (0..self.masses.len())
            .map(|i| format!("masses[{i}]"))
            .collect()
    }
}

impl Dynamics for PlanarArm {
    type Workspace = ();

    fn workspace(&self) {}

    #[inline(always)]
    fn evaluate(
        &self,
        _: &mut (),
        q: &[f64],
        qd: &[f64],
        terms: Terms<'_>,
    ) -> Result<(), DomainError> {
        match terms {
            Terms::Mass(m) => self.mass_into(q, m),
            Terms::Bias(h) => self.bias_into(q, qd, h),
            Terms::MassAndBias(m, h) => {
                self.mass_into(q, m);
                self.bias_into(q, qd, h);
            }
            Terms::InverseDynamics { .. } => {
                return Err(DomainError::no_recursive_inverse_dynamics());
            }
            Terms::Coriolis(c) => self.coriolis_into(q, qd, c),
            Terms::Regressor { v, a, y } => self.regressor_into(q, qd, v, a, y),
        }
        Ok(())
    }
}

impl PlanarArm {
    /// `M(q) = S^T D S`.
    fn mass_into(&self, q: &[f64], m: &mut DMatrix<f64>) {
        let n = self.dof();
        let angles = AbsoluteAngles::of(q);
        let angle = |i: usize| angles.sin_cos(q, i);
        let (l, ms, c) = (&self.lengths, &self.masses, self.own_lever());
        let rod = self.link_mass == LinkMass::Rod;
        let data = m.as_mut_slice();
        // D, column-major and symmetric: D_ij for i <= j, mirrored, with
        // T_j (the mass beyond link j) accumulated from the last link
        let mut tail = 0.0;
        for j in (0..n).rev() {
            let (sj, cj) = angle(j);
            let carried = c * ms[j] + tail;
            for i in 0..j {
                let (si, ci) = angle(i);
                let d = l[i] * l[j] * carried * (ci * cj + si * sj);
                data[j * n + i] = d;
                data[i * n + j] = d;
            }
            let mut d = l[j] * l[j] * (c * c * ms[j] + tail);
            if rod {
                d += ms[j] * l[j] * l[j] / 12.0;
            }
            data[j * n + j] = d;
            tail += ms[j];
        }
        suffix_sums(n, data);
    }

    /// `h(q, qd) = S^T f`.
    fn bias_into(&self, q: &[f64], qd: &[f64], h: &mut [f64]) {
        let n = self.dof();
        let c = self.own_lever();
        // tail masses into h first (h_i <- T_i), used and overwritten below
        self.tail_masses(h);
        // absolute angle rates and the force terms, per link i:
        // f_i = sum_j C_ij sin(phi_i - phi_j) phid_j^2 + g G_i cos(phi_i)
        // computed as sum_j C_ij (s_i c_j - c_i s_j) w_j, w_j = phid_j^2,
        // using prefix sums over j < i and j > i of the separable parts.
        // C_ij = l_i l_j (c m_k + T_k), k = max(i, j): for j < i it is
        // l_i (c m_i + T_i) * l_j, for j > i it is l_i * l_j (c m_j + T_j).
        // So f_i = s_i A_i - c_i B_i with
        //   A_i = l_i (c m_i + T_i) sum_{j<i} l_j c_j w_j + l_i sum_{j>i} l_j (c m_j + T_j) c_j w_j
        //   B_i likewise with s_j.
        // Two sweeps over the links give all A_i, B_i in O(N).
        let mut below_c = 0.0; // sum_{j<i} l_j cos(phi_j) w_j
        let mut below_s = 0.0;
        let mut phi = 0.0;
        let mut phid = 0.0;
        // forward sweep: the j < i part and gravity; h_i holds T_i until
        // it is overwritten by f_i
        for i in 0..n {
            phi += q[i];
            phid += qd[i];
            let (si, ci) = phi.sin_cos();
            let w = phid * phid;
            let li = self.lengths[i];
            let gi = li * (c * self.masses[i] + h[i]);
            // j < i part, and gravity
            let f = gi * (si * below_c - ci * below_s) + self.g * gi * ci;
            below_c += li * ci * w;
            below_s += li * si * w;
            h[i] = f;
        }
        // backward sweep: the j > i part, T_i recomputed from the masses
        let mut above_c = 0.0; // sum_{j>i} l_j (c m_j + T_j) cos(phi_j) w_j
        let mut above_s = 0.0;
        let mut tail = 0.0;
        let total_phi: f64 = q.iter().sum();
        let total_phid: f64 = qd.iter().sum();
        let (mut phi, mut phid) = (total_phi, total_phid);
        for i in (0..n).rev() {
            let (si, ci) = phi.sin_cos();
            let w = phid * phid;
            let li = self.lengths[i];
            h[i] += li * (si * above_c - ci * above_s);
            let gi = li * (c * self.masses[i] + tail);
            above_c += gi * ci * w;
            above_s += gi * si * w;
            tail += self.masses[i];
            phi -= q[i];
            phid -= qd[i];
        }
        // h_q = S^T f: suffix sums
        let mut s = 0.0;
        for v in h.iter_mut().rev() {
            s += *v;
            *v = s;
        }
    }
}

/// Number of links up to which the mass matrix keeps the links' `sin_cos`
/// on the stack.
pub(super) const STACK_LINKS: usize = 256;

/// The sine and cosine of every link's absolute angle `phi_i = q_1 + ... +
/// q_i`, on the stack (no allocation in a cycle) up to [`STACK_LINKS`]
/// links; beyond that they are recomputed at each use.
pub(super) struct AbsoluteAngles {
    sc: [(f64, f64); STACK_LINKS],
    cached: bool,
}

impl AbsoluteAngles {
    /// The angles of `q`, kept when there are at most [`STACK_LINKS`].
    #[inline]
    pub(super) fn of(q: &[f64]) -> Self {
        let mut sc = [(0.0_f64, 0.0_f64); STACK_LINKS];
        let cached = q.len() <= STACK_LINKS;
        if cached {
            let mut phi = 0.0;
            for (sc, q) in sc.iter_mut().zip(q) {
                phi += q;
                *sc = phi.sin_cos();
            }
        }
        AbsoluteAngles { sc, cached }
    }

    /// `(sin phi_i, cos phi_i)` of link `i` of `q` (the `q` they were made of).
    #[inline]
    pub(super) fn sin_cos(&self, q: &[f64], i: usize) -> (f64, f64) {
        if self.cached {
            self.sc[i]
        } else {
            q[..=i].iter().sum::<f64>().sin_cos()
        }
    }
}

/// `S^T D S` in place for a column-major `D` (the mass matrix's, symmetric,
/// or the Coriolis matrix's): entry `(a, b)` becomes
/// `sum_{i >= a, j >= b} D_ij`.
pub(super) fn suffix_sums(n: usize, d: &mut [f64]) {
    // along rows (i), within each column: d[j][a] <- sum_{i >= a} d[j][i]
    for col in d.chunks_exact_mut(n) {
        let mut s = 0.0;
        for v in col.iter_mut().rev() {
            s += *v;
            *v = s;
        }
    }
    // along columns (j): column b <- sum_{j >= b} column j
    for b in (0..n.saturating_sub(1)).rev() {
        let (left, right) = d.split_at_mut((b + 1) * n);
        let next = &right[..n];
        for (v, w) in left[b * n..].iter_mut().zip(next) {
            *v += w;
        }
    }
}
