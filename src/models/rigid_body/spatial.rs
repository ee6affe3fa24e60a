//! Spatial vectors (Featherstone, *Rigid Body Dynamics Algorithms*, ch. 2):
//! motion and force vectors, Plücker transforms and rigid-body inertias,
//! stored as pairs of 3-vectors and 3 x 3 matrices (never as 6 x 6
//! matrices).

use nalgebra::{Matrix3, Vector3};

/// A 3-vector.
pub type Vec3 = Vector3<f64>;
/// A 3 x 3 matrix.
pub type Mat3 = Matrix3<f64>;

/// The cross-product matrix `a×` (`a× b = a × b`).
pub fn skew(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// A spatial motion vector `m = [ω; v]` (angular part first, Featherstone
/// §2.3): a velocity, an acceleration or a joint's motion subspace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Angular part `ω`.
    pub ang: Vec3,
    /// Linear part `v` (of the point at the frame's origin).
    pub lin: Vec3,
}

/// A spatial force vector `f = [n; f]` (moment about the frame's origin
/// first, Featherstone §2.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Force {
    /// Moment `n` about the origin.
    pub ang: Vec3,
    /// Force `f`.
    pub lin: Vec3,
}

impl Motion {
    /// The zero motion.
    pub fn zero() -> Self {
        Motion {
            ang: Vec3::zeros(),
            lin: Vec3::zeros(),
        }
    }

    /// `self × m` (Featherstone Eq. 2.31, `crm`):
    /// `[ω × m_ω; ω × m_v + v × m_ω]`.
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.ang.cross(&m.ang),
            lin: self.ang.cross(&m.lin) + self.lin.cross(&m.ang),
        }
    }

    /// `self ×* f` (Featherstone Eq. 2.32, `crf`):
    /// `[ω × n + v × f; ω × f]`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
            lin: self.ang.cross(&f.lin),
        }
    }

    /// The scalar product `m · f` (power).
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.ang.dot(&f.ang) + self.lin.dot(&f.lin)
    }

    /// `self * s`.
    #[inline]
    pub fn scaled(&self, s: f64) -> Motion {
        Motion {
            ang: self.ang * s,
            lin: self.lin * s,
        }
    }

    /// `self + m`.
    #[inline]
    pub fn plus(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.ang + m.ang,
            lin: self.lin + m.lin,
        }
    }
}

impl Force {
    /// The zero force.
    pub fn zero() -> Self {
        Force {
            ang: Vec3::zeros(),
            lin: Vec3::zeros(),
        }
    }

    /// `self + f`.
    #[inline]
    pub fn plus(&self, f: &Force) -> Force {
        Force {
            ang: self.ang + f.ang,
            lin: self.lin + f.lin,
        }
    }
}

/// A Plücker transform `B_X_A` from frame `A` to frame `B` (Featherstone
/// Eq. 2.24): `E` rotates `A` coordinates into `B` coordinates and `r` is
/// the position of `B`'s origin in `A` coordinates, so
/// `B_X_A = [E 0; -E r× E]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Rotation `E` (`A` coordinates to `B` coordinates).
    pub rot: Mat3,
    /// Position `r` of `B`'s origin, in `A` coordinates.
    pub pos: Vec3,
}

impl Transform {
    /// The identity.
    pub fn identity() -> Self {
        Transform {
            rot: Mat3::identity(),
            pos: Vec3::zeros(),
        }
    }

    /// The transform into a frame `B` whose pose in `A` is `(R, p)`
    /// (`x_A = R x_B + p`, as a URDF origin gives it): `E = R^T`, `r = p`.
    pub fn from_pose(r: &Mat3, p: &Vec3) -> Self {
        Transform {
            rot: r.transpose(),
            pos: *p,
        }
    }

    /// `B_X_A m` for a motion: `[E ω; E (v - r × ω)]`.
    #[inline]
    pub fn apply_motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.rot * m.ang,
            lin: self.rot * (m.lin - self.pos.cross(&m.ang)),
        }
    }

    /// `A_X_B^* f = (B_X_A)^T f` for a force given in `B`: back into `A`,
    /// `[E^T n + r × E^T f; E^T f]`.
    #[inline]
    pub fn inv_apply_force(&self, f: &Force) -> Force {
        let lin = self.rot.tr_mul(&f.lin);
        Force {
            ang: self.rot.tr_mul(&f.ang) + self.pos.cross(&lin),
            lin,
        }
    }

    /// The composition `C_X_A = self ∘ inner` with `self = C_X_B` and
    /// `inner = B_X_A`: `E = E_CB E_BA`, `r = r_BA + E_BA^T r_CB`.
    pub fn after(&self, inner: &Transform) -> Transform {
        Transform {
            rot: self.rot * inner.rot,
            pos: inner.pos + inner.rot.tr_mul(&self.pos),
        }
    }
}

/// A rigid-body inertia about a frame's origin (Featherstone Eq. 2.63):
/// mass `m`, first moment `h = m c` (`c` the centre of mass) and the
/// rotational inertia about the origin `Ī = I_c - m c× c×`, so that
/// `I = [Ī h×; h×^T m 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass `m`.
    pub mass: f64,
    /// First moment `h = m c`.
    pub h: Vec3,
    /// Rotational inertia about the origin, `Ī`.
    pub rot: Mat3,
}

impl Inertia {
    /// No mass.
    pub fn zero() -> Self {
        Inertia {
            mass: 0.0,
            h: Vec3::zeros(),
            rot: Mat3::zeros(),
        }
    }

    /// The inertia of mass `m` with centre of mass `c` and rotational
    /// inertia `ic` about the centre of mass.
    pub fn from_com(m: f64, c: &Vec3, ic: &Mat3) -> Self {
        let cx = skew(c);
        Inertia {
            mass: m,
            h: c * m,
            rot: ic - cx * cx * m,
        }
    }

    /// The 10 standard inertial parameters, in Pinocchio's order
    /// (`Inertia::toDynamicParameters`):
    /// `[m, h_x, h_y, h_z, Ī_xx, Ī_xy, Ī_yy, Ī_xz, Ī_yz, Ī_zz]`, `h = m c` and
    /// `Ī` about the frame's origin. `I v` is linear in them
    /// ([`super::regressor::parameter_map`]).
    pub fn parameters(&self) -> [f64; 10] {
        let (h, r) = (&self.h, &self.rot);
        [
            self.mass,
            h.x,
            h.y,
            h.z,
            r[(0, 0)],
            r[(0, 1)],
            r[(1, 1)],
            r[(0, 2)],
            r[(1, 2)],
            r[(2, 2)],
        ]
    }

    /// The inertia of the 10 parameters of [`Inertia::parameters`] (`Ī`
    /// symmetric from its 6 entries).
    pub fn from_parameters(p: &[f64; 10]) -> Self {
        Inertia {
            mass: p[0],
            h: Vec3::new(p[1], p[2], p[3]),
            rot: Mat3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]),
        }
    }

    /// `I v` (a momentum): `[Ī ω + h × v; m v - h × ω]`.
    #[inline]
    pub fn apply(&self, v: &Motion) -> Force {
        Force {
            ang: self.rot * v.ang + self.h.cross(&v.lin),
            lin: v.lin * self.mass - self.h.cross(&v.ang),
        }
    }

    /// `self + other` (inertias about the same origin add).
    #[inline]
    pub fn plus(&self, other: &Inertia) -> Inertia {
        Inertia {
            mass: self.mass + other.mass,
            h: self.h + other.h,
            rot: self.rot + other.rot,
        }
    }

    /// The inertia expressed in frame `A`, given in frame `B`, with
    /// `x = B_X_A`: `A_X_B^* I B_X_A` (Featherstone Eq. 2.66):
    /// `m' = m`, `h' = E^T h + m r`,
    /// `Ī' = E^T Ī E - r× (E^T h)× - (E^T h + m r)× r×`.
    #[inline]
    pub fn inv_transform(&self, x: &Transform) -> Inertia {
        let y = x.rot.tr_mul(&self.h);
        let h = y + x.pos * self.mass;
        let rx = skew(&x.pos);
        Inertia {
            mass: self.mass,
            h,
            rot: x.rot.tr_mul(&(self.rot * x.rot)) - rx * skew(&y) - skew(&h) * rx,
        }
    }
}

/// The rotation of a URDF `rpy` (fixed axes: roll about x, then pitch
/// about y, then yaw about z): `R = Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rpy_rotation(rpy: [f64; 3]) -> Mat3 {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    Mat3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// The rotation by `angle` about the unit `axis` (Rodrigues):
/// `I + sin θ a× + (1 - cos θ) a× a×`.
#[inline]
pub fn axis_rotation(axis: &Vec3, angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    let ax = skew(axis);
    Mat3::identity() + ax * s + ax * ax * (1.0 - c)
}
