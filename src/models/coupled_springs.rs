//! `CoupledSprings`: the coupled non-linear springs of Eqs. 11-14.

use super::{DomainError, Dynamics, MassStructure, Model, Terms, check_finite, check_positive};
use crate::engine::ParamProblem;
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Force of a spring-damper of stiffness `k`, damping `b` and rest length
/// `rest` at length `x` and length rate `xd` (Eq. 11): linear when stretched,
/// logarithmic when compressed,
///
/// ```text
/// F(x, xd) = -k (x - L) - b xd        if x >= L
/// F(x, xd) = -k L ln(x/L) - b xd      if 0 < x < L
/// ```
///
/// Continuous with a continuous derivative at `x = L`; it grows without
/// bound as `x -> 0+`. For `x <= 0` the result is not finite (`+inf` or
/// `NaN`): callers check the domain first ([`CoupledSprings::f1`] and
/// [`CoupledSprings::f2`] do).
#[inline]
pub fn spring_force(k: f64, b: f64, rest: f64, x: f64, xd: f64) -> f64 {
    let elastic = if x >= rest {
        -k * (x - rest)
    } else {
        -k * rest * (x / rest).ln()
    };
    elastic - b * xd
}

/// The derivative `F_x = dF/dx` of [`spring_force`]: `-k` if `x >= L`,
/// `-k L / x` otherwise (the derivative with respect to the rate is
/// `F_y = -b`).
#[inline]
pub fn spring_stiffness(k: f64, rest: f64, x: f64) -> f64 {
    if x >= rest { -k } else { -k * rest / x }
}

/// Two masses hanging on two springs (Eqs. 11-14, docs/SPECIFICATION.md §4.4; parameters of
/// Table 3). Coordinates `q1`, `q2` are the positions of the masses,
/// measured downwards (gravity is `+g`); spring 1 (length `q1`) holds mass 1
/// from the ceiling, spring 2 (length `q2 - q1`) holds mass 2 from mass 1.
/// With the spring force `F` of [`spring_force`] (Eq. 11),
/// `F1 = F(q1, qd1)` with `k1, b1, L1` and `F2 = F(q2 - q1, qd2 - qd1)` with
/// `k2, b2, L2`:
///
/// ```text
/// M  = diag(m1, m2)
/// h1 = -m1 g - F1 + F2           (Eq. 14a: m1 qdd1 = m1 g + F1 - F2 + Q1)
/// h2 = -m2 g - F2                (Eq. 14b: m2 qdd2 = m2 g + F2)
/// ```
///
/// Only `q1` is actuated (`tau = [Q1, 0]`). Differentiating Eq. 14b gives
/// Eq. 13, `m2 qddd2 = F2x (qd2 - qd1) + F2y (qdd2 - qdd1)` with
/// `F2x` = [`CoupledSprings::f2x`] and `F2y` = [`CoupledSprings::f2y`].
///
/// - Coordinates (m): `q1`, `q2` the positions of mass 1 and mass 2 below the
///   ceiling (down is positive); the spring lengths are `q1` and `q2 - q1`.
///   Forces in N (`Q1` on mass 1).
/// - Gravity: `+g` along `q`, downwards (towards larger `q`).
/// - Parameters: `l1`, `l2` (rest lengths, m, > 0), `m1`, `m2` (kg, > 0),
///   `k1`, `k2` (N/m, > 0), `b1`, `b2` (N s/m, >= 0), `g` (m/s^2, finite).
/// - Domain: both spring lengths must be positive; `h` at a length `<= 0` is
///   a [`DomainError`] naming the spring and its length.
///
/// No regressor form ([`Terms::Coriolis`] and [`Terms::Regressor`] answer
/// [`DomainError::no_regressor`]): the damping `b qd` is dissipative, no
/// `C(q, qd) qd` with `Mdot - 2C` skew-symmetric, and the rest lengths
/// enter non-linearly.
///
/// Serialised as `CoupledSprings(l1, l2, m1, m2, k1, k2, b1, b2, g)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoupledSprings {
    /// Rest length of spring 1, `L1` (m).
    pub l1: f64,
    /// Rest length of spring 2, `L2` (m).
    pub l2: f64,
    /// Mass 1, `m1` (kg).
    pub m1: f64,
    /// Mass 2, `m2` (kg).
    pub m2: f64,
    /// Stiffness of spring 1, `k1` (N/m).
    pub k1: f64,
    /// Stiffness of spring 2, `k2` (N/m).
    pub k2: f64,
    /// Damping of spring 1, `b1` (N s/m).
    pub b1: f64,
    /// Damping of spring 2, `b2` (N s/m).
    pub b2: f64,
    /// Gravitational acceleration `g` (m/s^2).
    pub g: f64,
}

fn domain_error(spring: u8, length: &str, x: f64) -> DomainError {
    DomainError::new(format!(
        "spring {spring} length {length} = {x} m is not positive: \
         the logarithmic spring (Eq. 11) is undefined"
    ))
}

/// The domain error for spring lengths `x1`, `x2`, not both positive: the
/// first spring that is not.
#[cold]
fn outside(x1: f64, x2: f64) -> DomainError {
    match CoupledSprings::domain1(x1) {
        Err(e) => e,
        Ok(()) => CoupledSprings::domain2(x2)
            .err()
            .unwrap_or_else(|| domain_error(2, "q2 - q1", x2)),
    }
}

impl CoupledSprings {
    /// The exact parameters of Table 3: `L1 = 1.0`, `L2 = 1.5`, `m1 = 1.5`,
    /// `m2 = 2.0`, `k1 = 100`, `k2 = 200`, `b1 = 2.5`, `b2 = 3.0`,
    /// `g = 9.81`.
    pub fn exact() -> Self {
        CoupledSprings {
            l1: 1.0,
            l2: 1.5,
            m1: 1.5,
            m2: 2.0,
            k1: 100.0,
            k2: 200.0,
            b1: 2.5,
            b2: 3.0,
            g: 9.81,
        }
    }

    /// The approximate parameters of Table 3: `L1 = 0.8`, `L2 = 1.3`,
    /// `m1 = 2.0`, `m2 = 2.5`, `k1 = 90`, `k2 = 190`, `b1 = 2.0`,
    /// `b2 = 2.5`, `g = 9.81`.
    pub fn approximate() -> Self {
        CoupledSprings {
            l1: 0.8,
            l2: 1.3,
            m1: 2.0,
            m2: 2.5,
            k1: 90.0,
            k2: 190.0,
            b1: 2.0,
            b2: 2.5,
            g: 9.81,
        }
    }

    /// Checks that spring 1's length `x1 = q1` is positive.
    fn domain1(x1: f64) -> Result<(), DomainError> {
        if x1 > 0.0 {
            Ok(())
        } else {
            Err(domain_error(1, "q1", x1))
        }
    }

    /// Checks that spring 2's length `x2 = q2 - q1` is positive.
    fn domain2(x2: f64) -> Result<(), DomainError> {
        if x2 > 0.0 {
            Ok(())
        } else {
            Err(domain_error(2, "q2 - q1", x2))
        }
    }

    /// Force of spring 1, `F1(x1, xd1)` with `x1 = q1`, `xd1 = qd1` (Eq. 11).
    /// A length `x1 <= 0` is a [`DomainError`].
    pub fn f1(&self, x1: f64, xd1: f64) -> Result<f64, DomainError> {
        Self::domain1(x1)?;
        Ok(spring_force(self.k1, self.b1, self.l1, x1, xd1))
    }

    /// Force of spring 2, `F2(x2, xd2)` with `x2 = q2 - q1`,
    /// `xd2 = qd2 - qd1` (Eq. 11). A length `x2 <= 0` is a [`DomainError`].
    pub fn f2(&self, x2: f64, xd2: f64) -> Result<f64, DomainError> {
        Self::domain2(x2)?;
        Ok(spring_force(self.k2, self.b2, self.l2, x2, xd2))
    }

    /// `F1x = dF1/dx1` at length `x1 = q1`: `-k1` if `x1 >= L1`, `-k1 L1/x1`
    /// otherwise. A length `x1 <= 0` is a [`DomainError`].
    pub fn f1x(&self, x1: f64) -> Result<f64, DomainError> {
        Self::domain1(x1)?;
        Ok(spring_stiffness(self.k1, self.l1, x1))
    }

    /// `F2x = dF2/dx2` at length `x2 = q2 - q1`: `-k2` if `x2 >= L2`,
    /// `-k2 L2/x2` otherwise. A length `x2 <= 0` is a [`DomainError`].
    pub fn f2x(&self, x2: f64) -> Result<f64, DomainError> {
        Self::domain2(x2)?;
        Ok(spring_stiffness(self.k2, self.l2, x2))
    }

    /// `F1y = dF1/dxd1 = -b1`.
    pub fn f1y(&self) -> f64 {
        -self.b1
    }

    /// `F2y = dF2/dxd2 = -b2`.
    pub fn f2y(&self) -> f64 {
        -self.b2
    }
}

crate::register_model!(
    CoupledSprings,
    path: "fpiac::models::CoupledSprings",
    summary: "two masses hanging on two non-linear springs, Eqs. 11-14 (Table 3): diag(m1, m2) qdd + h(q, qd) = [Q1, Q2]; the paper actuates q1 only",
    coordinates: "q1, q2 positions of mass 1 and mass 2 below the ceiling (m, down positive); spring 1 has length q1, spring 2 length q2 - q1; forces in N",
    gravity: "+g along q: downwards, towards larger q1 and q2",
    domain: "both spring lengths positive: q1 > 0 and q2 - q1 > 0 (the logarithmic spring of Eq. 11 is undefined otherwise); q0 must be inside",
    params: [
        crate::engine::ParamInfo::new("l1", "m", "> 0 (finite)", "`L1`, rest length of spring 1"),
        crate::engine::ParamInfo::new("l2", "m", "> 0 (finite)", "`L2`, rest length of spring 2"),
        crate::engine::ParamInfo::new("m1", "kg", "> 0 (finite)", "`m1`, mass 1"),
        crate::engine::ParamInfo::new("m2", "kg", "> 0 (finite)", "`m2`, mass 2"),
        crate::engine::ParamInfo::new("k1", "N/m", "> 0 (finite)", "`k1`, stiffness of spring 1 (linear when stretched, logarithmic when compressed)"),
        crate::engine::ParamInfo::new("k2", "N/m", "> 0 (finite)", "`k2`, stiffness of spring 2"),
        crate::engine::ParamInfo::new("b1", "N s/m", ">= 0 (finite)", "`b1`, damping of spring 1"),
        crate::engine::ParamInfo::new("b2", "N s/m", ">= 0 (finite)", "`b2`, damping of spring 2 (SpringsJerkInverse needs b2 != 0)"),
        crate::engine::ParamInfo::new("g", "m/s^2", "finite", "gravitational acceleration"),
    ],
    example: r#"{"CoupledSprings": (l1: 1.0, l2: 1.5, m1: 1.5, m2: 2.0, k1: 100.0, k2: 200.0, b1: 2.5, b2: 3.0, g: 9.81)}"#,
);

#[typetag::serde]
impl Model for CoupledSprings {
    #[inline]
    fn dof(&self) -> usize {
        2
    }

    /// Both springs at rest length: `q = [L1, L1 + L2]`.
    fn reference_state(&self) -> Vec<f64> {
        vec![self.l1, self.l1 + self.l2]
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        check_positive("l1", self.l1, "a rest length", &mut p);
        check_positive("l2", self.l2, "a rest length", &mut p);
        check_positive("m1", self.m1, "a mass", &mut p);
        check_positive("m2", self.m2, "a mass", &mut p);
        check_positive("k1", self.k1, "a stiffness", &mut p);
        check_positive("k2", self.k2, "a stiffness", &mut p);
        for (name, b) in [("b1", self.b1), ("b2", self.b2)] {
            if !b.is_finite() || b < 0.0 {
                p.push(ParamProblem::new(
                    name,
                    format!("must be finite and not negative (a damping), got {b}"),
                ));
            }
        }
        check_finite("g", self.g, &mut p);
        p
    }

    /// `M = diag(m1, m2)` at every `q`.
    #[inline]
    fn mass_structure(&self) -> MassStructure {
        MassStructure::ConstantDiagonal
    }
}

impl Dynamics for CoupledSprings {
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
            Terms::Mass(m) => self.mass_into(m),
            Terms::Bias(h) => self.bias_into(q, qd, h)?,
            Terms::MassAndBias(m, h) => {
                self.mass_into(m);
                self.bias_into(q, qd, h)?;
            }
            Terms::InverseDynamics { .. } => {
                return Err(DomainError::no_recursive_inverse_dynamics());
            }
            Terms::Coriolis(_) | Terms::Regressor { .. } => {
                return Err(DomainError::no_regressor());
            }
        }
        Ok(())
    }
}

impl CoupledSprings {
    /// `M = diag(m1, m2)`.
    #[inline(always)]
    fn mass_into(&self, m: &mut DMatrix<f64>) {
        // column-major 2 x 2
        if let [m11, m21, m12, m22] = m.as_mut_slice() {
            (*m11, *m21, *m12, *m22) = (self.m1, 0.0, 0.0, self.m2);
        }
    }

    /// `h` of Eq. 14; a spring length `<= 0` is a [`DomainError`].
    #[inline(always)]
    fn bias_into(&self, q: &[f64], qd: &[f64], h: &mut [f64]) -> Result<(), DomainError> {
        let (x1, x2) = (q[0], q[1] - q[0]);
        if !(x1 > 0.0 && x2 > 0.0) {
            return Err(outside(x1, x2));
        }
        let f1 = spring_force(self.k1, self.b1, self.l1, x1, qd[0]);
        let f2 = spring_force(self.k2, self.b2, self.l2, x2, qd[1] - qd[0]);
        h[0] = -self.m1 * self.g - f1 + f2;
        h[1] = -self.m2 * self.g - f2;
        Ok(())
    }
}
