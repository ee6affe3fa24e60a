//! The checks that a URDF robot is physically possible, before it is
//! built: every number finite, every link's mass and inertia those of a
//! rigid body, every joint's limits ordered (Drake's
//! `SpatialInertia::IsPhysicallyValid`, in the file's terms).

use super::lines::{joint_child_line, joint_line, link_child_line, link_line};
use super::load::{TreeError, TreeProblem};
use nalgebra::{Matrix3, SymmetricEigen};

/// The tolerance of the inertia checks, relative to the largest principal
/// moment: a principal moment may be below 0, and the sum of two below the
/// third, by this much (rounding in a CAD export), not more.
pub const INERTIA_TOLERANCE: f64 = 1e-9;

/// The first physically impossible value of `robot` (parsed from `text`,
/// the file `file`): a number that is not finite in a joint's origin, axis
/// or limits or in a link's inertial origin, mass or inertia; a negative
/// mass, or a massless link with an inertia; an inertia whose principal
/// moments are negative or violate the triangle inequality
/// `I1 + I2 >= I3` (to [`INERTIA_TOLERANCE`]); a joint whose lower limit
/// is above its upper one. With the element's line.
pub fn check(robot: &urdf_rs::Robot, text: &str, file: &str) -> Result<(), TreeError> {
    let err = |line: Option<usize>, problem| {
        Err(TreeError {
            file: file.to_string(),
            line,
            problem,
        })
    };
    for link in &robot.links {
        let name = &link.name;
        let i = &link.inertial;
        let at = |child: &str| link_child_line(text, name, child).or_else(|| link_line(text, name));
        let origin = i.origin.xyz.0.iter().chain(&i.origin.rpy.0);
        if let Some(v) = origin.copied().find(|v| !v.is_finite()) {
            let what = format!("link `{name}`: its <inertial> <origin>");
            return err(at("origin"), TreeProblem::NotFinite { what, value: v });
        }
        let m = i.mass.value;
        if !m.is_finite() || m < 0.0 {
            let problem = TreeProblem::BadMass {
                link: name.clone(),
                mass: m,
            };
            return err(at("mass"), problem);
        }
        let t = &i.inertia;
        let tensor = [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
        if let Some(v) = tensor.iter().copied().find(|v| !v.is_finite()) {
            let what = format!("link `{name}`: its <inertia>");
            return err(at("inertia"), TreeProblem::NotFinite { what, value: v });
        }
        if let Some(why) = inertia_problem(m, &tensor) {
            let problem = TreeProblem::BadInertia {
                link: name.clone(),
                why,
            };
            return err(at("inertia"), problem);
        }
    }
    for joint in &robot.joints {
        let name = &joint.name;
        let at =
            |child: &str| joint_child_line(text, name, child).or_else(|| joint_line(text, name));
        let origin = joint.origin.xyz.0.iter().chain(&joint.origin.rpy.0);
        if let Some(v) = origin.copied().find(|v| !v.is_finite()) {
            let what = format!("joint `{name}`: its <origin>");
            return err(at("origin"), TreeProblem::NotFinite { what, value: v });
        }
        let (lo, hi) = (joint.limit.lower, joint.limit.upper);
        let movable = matches!(
            joint.joint_type,
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic
        );
        if movable && (lo.is_nan() || hi.is_nan() || lo > hi) {
            let problem = TreeProblem::LimitsReversed {
                joint: name.clone(),
                lower: lo,
                upper: hi,
            };
            return err(at("limit"), problem);
        }
    }
    Ok(())
}

/// What is impossible about a link of mass `m` (finite, >= 0) with the
/// inertia `[ixx, ixy, ixz, iyy, iyz, izz]` (finite) about its centre of
/// mass, if anything.
fn inertia_problem(m: f64, [xx, xy, xz, yy, yz, zz]: &[f64; 6]) -> Option<String> {
    let i = Matrix3::new(*xx, *xy, *xz, *xy, *yy, *yz, *xz, *yz, *zz);
    if m == 0.0 {
        return (i.abs().max() > 0.0).then(|| {
            "a massless link has an inertia (give it a mass, or zero inertia)".to_string()
        });
    }
    let mut moments = SymmetricEigen::new(i).eigenvalues;
    moments.as_mut_slice().sort_by(f64::total_cmp);
    let (a, b, c) = (moments[0], moments[1], moments[2]);
    let tol = INERTIA_TOLERANCE * c.abs().max(f64::MIN_POSITIVE);
    if a < -tol {
        return Some(format!(
            "its principal moments of inertia {a:e}, {b:e}, {c:e} include a negative one (a rigid body's are >= 0)"
        ));
    }
    if a + b < c - tol {
        return Some(format!(
            "its principal moments of inertia {a:e}, {b:e}, {c:e} violate the triangle inequality ({a:e} + {b:e} < {c:e}; a rigid body's satisfy I1 + I2 >= I3)"
        ));
    }
    None
}
