//! `Arm3`: the 3-DOF arm of Eq. 8.

use super::{DomainError, Dynamics, Model, Terms, check_finite, check_positive};
use crate::engine::ParamProblem;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The 3-DOF arm (Eq. 8, docs/SPECIFICATION.md §4.4; parameters of Table 1): a base rotating
/// about the vertical axis (`q1`, moment of inertia `Theta`) carrying two
/// links of lengths `L2`, `L3` and masses `m2`, `m3` (`q2`, `q3`, in the
/// vertical plane). With `c2 = cos q2`, `s2 = sin q2`, `c3`, `s3` likewise,
/// `c23 = cos(q2+q3)`, `s23 = sin(q2+q3)`:
///
/// ```text
/// M11 = Theta + m2 L2^2 c2^2/4 + m3 L3^2 c23^2/4 + m3 L2^2 c2^2 + m3 L2 L3 c23 c2/2
/// M22 = m2 L2^2/4 + m3 L3^2/4 + m3 L2^2 + m3 L3 L2 c3/2
/// M23 = M32 = m3 L3^2/4 + m3 L3 L2 c3/4
/// M33 = m3 L3^2/4
/// M12 = M21 = M13 = M31 = 0
/// h1 = [ -m2 L2^2 c2 s2 qd2/2 - m3 L3^2 c23 s23 (qd2+qd3)/2 - 2 m3 L2^2 c2 s2 qd2
///        - m3 L2 L3 s23 c2 (qd2+qd3)/2 - m3 L2 L3 c23 s2 qd2/2 ] qd1
/// h2 = -m3 L3 L2 s3 qd3 qd2/2 - m3 L3 L2 s3 qd3^2/4
///      + [ m2 L2^2 c2 s2/4 + m3 L3^2 c23 s23/4 + m3 L2^2 c2 s2
///          + m3 L2 L3 s23 c2/4 + m3 L2 L3 c23 s2/4 ] qd1^2
///      + m2 L2 g c2/2 + m3 g L2 c2 + m3 L3 g c23/2
/// h3 = [ m3 L3^2 c23 s23/4 + m3 L3 L2 s23 c2/4 ] qd1^2 + m3 L3 L2 s3 qd2^2/4
///      + m3 g L3 c23/2
/// ```
///
/// These are the Euler-Lagrange equations of the kinetic energy
/// `qd^T M qd / 2` and the potential `m2 g L2 s2/2 + m3 g (L2 s2 + L3 s23/2)`
/// (each link's mass at its middle).
///
/// - Coordinates (rad): `q1` the rotation of the base about the vertical
///   axis; `q2` the elevation of link 2 above the horizontal plane (up is
///   positive); `q3` the angle of link 3 relative to link 2, so link 3's
///   elevation is `q2 + q3`. `q = 0` is the arm stretched horizontally.
///   Forces `Q1`, `Q2`, `Q3` are the joint torques (N m).
/// - Gravity: `g` acts vertically downwards, towards negative elevations
///   (`h2`, `h3` hold its torques; none on `q1`).
/// - Parameters: `l2`, `l3` (m, > 0), `m2`, `m3` (kg, > 0), `theta` (kg m^2,
///   > 0), `g` (m/s^2, finite).
/// - No domain restriction.
///
/// Serialised as `Arm3(l2, l3, m2, m3, g, theta)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arm3 {
    /// Length of link 2, `L2` (m).
    pub l2: f64,
    /// Length of link 3, `L3` (m).
    pub l3: f64,
    /// Mass of link 2, `m2` (kg).
    pub m2: f64,
    /// Mass of link 3, `m3` (kg).
    pub m3: f64,
    /// Gravitational acceleration `g` (m/s^2).
    pub g: f64,
    /// Moment of inertia of the base about the vertical axis, `Theta`
    /// (kg m^2).
    pub theta: f64,
}

impl Arm3 {
    /// The exact parameters of Table 1: `L2 = 1`, `L3 = 2`, `m2 = 10`,
    /// `m3 = 20`, `g = 9.81`, `Theta = 50`.
    pub fn exact() -> Self {
        Arm3 {
            l2: 1.0,
            l3: 2.0,
            m2: 10.0,
            m3: 20.0,
            g: 9.81,
            theta: 50.0,
        }
    }

    /// The approximate parameters of Table 1: `m2 = 15`, `m3 = 25`,
    /// `Theta = 60`, the rest as [`Arm3::exact`].
    pub fn approximate() -> Self {
        Arm3 {
            m2: 15.0,
            m3: 25.0,
            theta: 60.0,
            ..Arm3::exact()
        }
    }
}

crate::register_model!(
    Arm3,
    path: "fpiac::models::Arm3",
    summary: "the 3-DOF arm of Eq. 8 (Table 1): a rotating base carrying two links in a vertical plane; M(q) qdd + h(q, qd) = Q",
    coordinates: "q1 rotation of the base about the vertical axis; q2 elevation of link 2 above the horizontal (up positive); q3 angle of link 3 relative to link 2 (its elevation is q2 + q3); all rad, q = 0 stretched horizontally; forces Q1..Q3 are joint torques (N m)",
    gravity: "vertically down, towards negative elevations: it acts on q2 and q3, not on q1",
    domain: "no restriction",
    params: [
        crate::engine::ParamInfo::new("l2", "m", "> 0 (finite)", "`L2`, length of link 2 (its mass at mid-length)"),
        crate::engine::ParamInfo::new("l3", "m", "> 0 (finite)", "`L3`, length of link 3 (its mass at mid-length)"),
        crate::engine::ParamInfo::new("m2", "kg", "> 0 (finite)", "`m2`, mass of link 2"),
        crate::engine::ParamInfo::new("m3", "kg", "> 0 (finite)", "`m3`, mass of link 3"),
        crate::engine::ParamInfo::new("g", "m/s^2", "finite", "gravitational acceleration"),
        crate::engine::ParamInfo::new("theta", "kg m^2", "> 0 (finite)", "`Theta`, moment of inertia of the base about the vertical axis"),
    ],
    example: r#"{"Arm3": (l2: 1.0, l3: 2.0, m2: 10.0, m3: 20.0, g: 9.81, theta: 50.0)}"#,
);

#[typetag::serde]
impl Model for Arm3 {
    #[inline]
    fn dof(&self) -> usize {
        3
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        check_positive("l2", self.l2, "a link length", &mut p);
        check_positive("l3", self.l3, "a link length", &mut p);
        check_positive("m2", self.m2, "a mass", &mut p);
        check_positive("m3", self.m3, "a mass", &mut p);
        check_finite("g", self.g, &mut p);
        check_positive(
            "theta",
            self.theta,
            "a moment of inertia: M11 = Theta at c2 = c23 = 0",
            &mut p,
        );
        p
    }

    /// `[Theta, m2, m3]` (kg m^2, kg, kg): `M` and `h` are linear in them
    /// with `L2`, `L3` and `g` known (`arm3_regressor.rs`).
    fn regressor_parameters(&self) -> Option<Vec<f64>> {
        Some(vec![self.theta, self.m2, self.m3])
    }

    /// `theta`, `m2`, `m3`.
    fn regressor_parameter_names(&self) -> Vec<String> {
        ["theta", "m2", "m3"].map(String::from).to_vec()
    }
}

impl Dynamics for Arm3 {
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
            Terms::Mass(m) => self.mass_into([q[1].cos(), q[2].cos(), (q[1] + q[2]).cos()], m),
            Terms::Bias(h) => self.bias_alone(q, qd, h),
            Terms::MassAndBias(m, h) => {
                // h first: the two share only the angles, so the values
                // are those of M then h, and a compiled plant schedules
                // this order in fewer instructions
                let a = Angles::of(q);
                self.bias_into(&a, qd, h);
                self.mass_into([a.c2, a.c3, a.c23], m);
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

/// The sines and cosines of `q2`, `q3` and `q2 + q3` that `M` (the
/// cosines) and `h` use, computed once for both by [`Terms::MassAndBias`];
/// `sin_cos` gives the same cosine as `cos`.
struct Angles {
    s2: f64,
    c2: f64,
    s3: f64,
    c3: f64,
    s23: f64,
    c23: f64,
}

impl Angles {
    #[inline]
    fn of(q: &[f64]) -> Self {
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        Angles {
            s2,
            c2,
            s3,
            c3,
            s23,
            c23,
        }
    }
}

impl Arm3 {
    /// `h(q, qd)` alone. Out of line: the arm's mass matrix is not constant,
    /// so no block asks for `h` alone in its cycle, and inlined next to
    /// [`Terms::MassAndBias`] (a plant has both paths) the compiler would
    /// share the sine of `q3` between them and split that path's `sin_cos`
    /// of `q3` into a `sin` and a `cos` call (the same values, more work).
    #[inline(never)]
    fn bias_alone(&self, q: &[f64], qd: &[f64], h: &mut [f64]) {
        self.bias_into(&Angles::of(q), qd, h);
    }

    /// `M(q)` of Eq. 8 from the cosines of `q2`, `q3` and `q2 + q3`.
    #[inline]
    fn mass_into(&self, [c2, c3, c23]: [f64; 3], m: &mut DMatrix<f64>) {
        let Arm3 {
            l2,
            l3,
            m2,
            m3,
            theta,
            ..
        } = *self;
        let m11 = theta
            + m2 * l2 * l2 * c2 * c2 / 4.0
            + m3 * l3 * l3 * c23 * c23 / 4.0
            + m3 * l2 * l2 * c2 * c2
            + m3 * l2 * l3 * c23 * c2 / 2.0;
        let m22 = m2 * l2 * l2 / 4.0 + m3 * l3 * l3 / 4.0 + m3 * l2 * l2 + m3 * l3 * l2 * c3 / 2.0;
        let m23 = m3 * l3 * l3 / 4.0 + m3 * l3 * l2 * c3 / 4.0;
        let m33 = m3 * l3 * l3 / 4.0;
        // column-major 3 x 3 (symmetric), written in one pass
        let entries = [m11, 0.0, 0.0, 0.0, m22, m23, 0.0, m23, m33];
        m.as_mut_slice().copy_from_slice(&entries);
    }

    /// `h(q, qd)` of Eq. 8 from the angles.
    #[inline]
    fn bias_into(&self, a: &Angles, qd: &[f64], h: &mut [f64]) {
        let Arm3 {
            l2, l3, m2, m3, g, ..
        } = *self;
        let (s2, c2, s3, s23, c23) = (a.s2, a.c2, a.s3, a.s23, a.c23);
        let (qd1, qd2, qd3) = (qd[0], qd[1], qd[2]);
        h[0] = (-m2 * l2 * l2 * c2 * s2 * qd2 / 2.0
            - m3 * l3 * l3 * c23 * s23 * (qd2 + qd3) / 2.0
            - 2.0 * m3 * l2 * l2 * c2 * s2 * qd2
            - m3 * l2 * l3 * s23 * c2 * (qd2 + qd3) / 2.0
            - m3 * l2 * l3 * c23 * s2 * qd2 / 2.0)
            * qd1;
        h[1] = -m3 * l3 * l2 * s3 * qd3 * qd2 / 2.0 - m3 * l3 * l2 * s3 * qd3 * qd3 / 4.0
            + (m2 * l2 * l2 * c2 * s2 / 4.0
                + m3 * l3 * l3 * c23 * s23 / 4.0
                + m3 * l2 * l2 * c2 * s2
                + m3 * l2 * l3 * s23 * c2 / 4.0
                + m3 * l2 * l3 * c23 * s2 / 4.0)
                * qd1
                * qd1
            + m2 * l2 * g * c2 / 2.0
            + m3 * g * l2 * c2
            + m3 * l3 * g * c23 / 2.0;
        h[2] = (m3 * l3 * l3 * c23 * s23 / 4.0 + m3 * l3 * l2 * s23 * c2 / 4.0) * qd1 * qd1
            + m3 * l3 * l2 * s3 * qd2 * qd2 / 4.0
            + m3 * g * l3 * c23 / 2.0;
    }
}
