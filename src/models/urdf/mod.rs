//! `Urdf`: a robot described in URDF, as a model.

mod lines;
mod load;
mod nesting;
mod physical;
mod size;

use super::rigid_body::spatial::Vec3;
use super::rigid_body::{RigidBodyTree, TreeData, coriolis, crba, regressor, rnea};
use super::{DomainError, Dynamics, MassStructure, Model, Terms, check_finite, check_positive};
use crate::engine::ParamProblem;
use crate::engine::closest;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

pub use load::{TreeError, TreeProblem};
pub use size::BIG_ROBOT_BODIES;

/// A fixed-base robot from a URDF file (docs/SPECIFICATION.md §4.4 extended): `M(q)` by
/// the composite-rigid-body algorithm and `h(q, qd)` (Coriolis,
/// centrifugal and gravity terms) by recursive Newton-Euler, in
/// spatial-vector form (Featherstone; [`crate::models::rigid_body`]), with
///
/// ```text
/// M(q) qdd + h(q, qd) = tau
/// ```
///
/// - Joints: `revolute` and `continuous` (one coordinate, the angle, rad),
///   `prismatic` (m) and `fixed` (the child is merged into its parent).
///   The coordinates are the movable joints in the order of the file
///   ([`Model::coordinates`]; `fpiac dynamics` prints them).
/// - Joint origins and axes, inertial origins (`xyz`, `rpy`) and full
///   inertia tensors are used; `<dynamics>` damping and friction, limits,
///   visuals and collisions are ignored; so are `<transmission>`,
///   `<gazebo>` and `<ros2_control>` elements.
/// - Load-time errors, naming the file's line: `floating`, `planar` and
///   `spherical` joints, `<mimic>` joints, closed chains (a link that is
///   the child of two joints), several root links, undefined links.
///
/// Parameters (`{"Urdf": (file: "robots/ur5.urdf")}`): `file` (relative to
/// the graph or model file that names it; see [`crate::engine::PathField`]),
/// `gravity` (m/s^2 in the base frame, default `[0.0, 0.0, -9.81]`), and
/// for an approximate model `mass_scale` (every link's mass and inertia
/// tensor times this factor, default 1) and `links` (per link,
/// `{"wrist_1_link": (mass: 1.6)}`: that link's mass in kg, instead of the
/// scaled one; its inertia tensor is scaled by the same ratio, its centre
/// of mass stays). No domain restriction.
///
/// Serialised with `file` resolved (so a graph re-read from its
/// serialisation, by `--set` for instance, finds the same file).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "UrdfSpec", into = "UrdfSpec")]
pub struct Urdf {
    spec: UrdfSpec,
    tree: RigidBodyTree,
    joints: Vec<String>,
    links: Vec<String>,
    body_links: Vec<String>,
}

/// A per-link change of an approximate model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkOverride {
    /// The link's mass (kg).
    pub mass: f64,
}

/// The parameters of [`Urdf`] as written in a graph file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct UrdfSpec {
    file: String,
    #[serde(default = "default_gravity")]
    gravity: [f64; 3],
    #[serde(default = "one")]
    mass_scale: f64,
    #[serde(default)]
    links: BTreeMap<String, LinkOverride>,
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

fn one() -> f64 {
    1.0
}

// `file` is relative to the file that names it: the loader resolves it
// (fpiac::engine::PathField) before the model is read
crate::register_path_field!("Urdf", "file");

/// Why a URDF model cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum UrdfError {
    /// The file cannot be read.
    #[error("cannot read the URDF file `{file}`: {source}")]
    Read {
        /// The file.
        file: String,
        /// The system's error.
        source: std::io::Error,
    },
    /// The file is not URDF (XML) that urdf-rs reads.
    #[error("cannot parse the URDF file `{file}`: {source}")]
    Parse {
        /// The file.
        file: String,
        /// The parser's error.
        source: urdf_rs::UrdfError,
    },
    /// The file's elements nest deeper than a URDF's do
    /// (more than 64 levels); the XML parser is
    /// not asked to read it.
    #[error(
        "the URDF file `{file}` nests its elements more than {limit} levels deep at line {line}: a URDF nests a few (robot, link, visual, geometry, mesh)"
    )]
    Nesting {
        /// The file.
        file: String,
        /// The line of the first element too deep.
        line: usize,
        /// The limit.
        limit: usize,
    },
    /// The robot is no tree fpiac models.
    #[error("{0}")]
    Tree(#[from] TreeError),
}

impl TryFrom<UrdfSpec> for Urdf {
    type Error = UrdfError;

    fn try_from(spec: UrdfSpec) -> Result<Self, UrdfError> {
        Urdf::load(spec)
    }
}

impl From<Urdf> for UrdfSpec {
    fn from(u: Urdf) -> Self {
        u.spec
    }
}

impl Urdf {
    /// Loads `file` (relative to the working directory) with gravity
    /// `[0, 0, -9.81]` and its own masses.
    pub fn from_file(file: impl AsRef<Path>) -> Result<Self, UrdfError> {
        Urdf::load(UrdfSpec {
            file: file.as_ref().display().to_string(),
            gravity: default_gravity(),
            mass_scale: 1.0,
            links: BTreeMap::new(),
        })
    }

    /// This model with gravity `g` (m/s^2, base frame).
    pub fn with_gravity(self, g: [f64; 3]) -> Result<Self, UrdfError> {
        Urdf::load(UrdfSpec {
            gravity: g,
            ..self.spec
        })
    }

    /// This model with every link's mass times `s` and the masses of
    /// `links` replaced (an approximate model).
    pub fn perturbed(self, s: f64, links: &[(&str, f64)]) -> Result<Self, UrdfError> {
        let links = links
            .iter()
            .map(|&(l, mass)| (l.to_string(), LinkOverride { mass }))
            .collect();
        Urdf::load(UrdfSpec {
            mass_scale: s,
            links,
            ..self.spec
        })
    }

    fn load(spec: UrdfSpec) -> Result<Self, UrdfError> {
        let file = &spec.file;
        let text = std::fs::read_to_string(file).map_err(|source| UrdfError::Read {
            file: file.clone(),
            source,
        })?;
        if let Some(at) = nesting::too_deep(&text, nesting::MAX_NESTING) {
            return Err(UrdfError::Nesting {
                file: file.clone(),
                line: lines::line_of(&text, at),
                limit: nesting::MAX_NESTING,
            });
        }
        let robot = urdf_rs::read_from_string(&text).map_err(|source| UrdfError::Parse {
            file: file.clone(),
            source,
        })?;
        let masses = spec
            .links
            .iter()
            .map(|(l, o)| (l.clone(), o.mass))
            .collect();
        let perturbation = load::Perturbation {
            mass_scale: spec.mass_scale,
            masses: &masses,
        };
        let loaded = load::build(&robot, &text, file, Vec3::from(spec.gravity), &perturbation)?;
        Ok(Urdf {
            spec,
            tree: loaded.tree,
            joints: loaded.joints,
            links: loaded.links,
            body_links: loaded.body_links,
        })
    }

    /// The kinematic tree (bodies, joints, inertias, gravity).
    pub fn tree(&self) -> &RigidBodyTree {
        &self.tree
    }

    /// The links of the file, in file order.
    pub fn links(&self) -> &[String] {
        &self.links
    }

    /// Why `name` of `links:` is no link of the file: with the child link
    /// when it is a movable joint's name, or the closest link's name.
    fn not_a_link(&self, name: &str) -> String {
        let file = &self.spec.file;
        let body = self.tree.bodies.iter().position(|b| b.joint == name);
        if let Some(child) = body.and_then(|b| self.body_links.get(b)) {
            return format!(
                "`{name}` is a joint of `{file}`, not a link; did you mean its child link `{child}`?"
            );
        }
        let hint = closest(name, self.links.iter().map(String::as_str))
            .map(|c| format!("; did you mean `{c}`?"))
            .unwrap_or_default();
        format!(
            "`{name}` is not a link of `{file}`; its links are: {}{hint}",
            self.links.join(", ")
        )
    }

    /// The resolved path of the URDF file.
    pub fn file(&self) -> &str {
        &self.spec.file
    }
}

crate::register_model!(
    Urdf,
    path: "fpiac::models::Urdf",
    summary: "a fixed-base robot read from a URDF file: M(q) by the composite-rigid-body algorithm, h(q, qd) by recursive Newton-Euler; M(q) qdd + h(q, qd) = tau",
    coordinates: "one per movable joint, in the order of the file (`fpiac dynamics` prints their names): revolute and continuous joints an angle (rad), prismatic joints a displacement (m), about/along the joint's axis; forces are joint torques (N m) or forces (N); fixed joints merge their child into the parent",
    gravity: "the vector `gravity` in the base frame, by default [0.0, 0.0, -9.81]: down along the base's -z",
    domain: "no restriction (joint limits are ignored)",
    params: [
        crate::engine::ParamInfo::new("file", "", "a readable URDF with revolute, continuous, prismatic or fixed joints, one root link, no closed chains or mimic joints, at least one movable joint", "the robot; a relative path is relative to the graph (or model) file that names it"),
        crate::engine::ParamInfo::new("gravity", "m/s^2", "3 finite components", "gravitational acceleration in the base frame").or("[0.0, 0.0, -9.81]"),
        crate::engine::ParamInfo::new("mass_scale", "", "> 0 (finite)", "every link's mass and inertia tensor times this factor (an approximate model)").or("1.0"),
        crate::engine::ParamInfo::new("links", "kg", "a map from links of the file to `(mass: m)`, each m > 0 (finite)", "per link, its mass instead of the scaled one (its inertia scaled by the same ratio, its centre of mass kept): `{\"wrist_1_link\": (mass: 1.6)}`").or("{}"),
    ],
    example: r#"{"Urdf": (file: "robots/ur5.urdf", mass_scale: 1.2)}"#,
);

#[typetag::serde]
impl Model for Urdf {
    fn dof(&self) -> usize {
        self.tree.len()
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        check_positive(
            "mass_scale",
            self.spec.mass_scale,
            "a factor on the masses",
            &mut p,
        );
        for (i, g) in self.spec.gravity.iter().enumerate() {
            check_finite(&format!("gravity[{i}]"), *g, &mut p);
        }
        for (link, o) in &self.spec.links {
            if !self.links.contains(link) {
                p.push(ParamProblem::new("links", self.not_a_link(link)));
            }
            check_positive(&format!("links.{link}.mass"), o.mass, "a mass", &mut p);
        }
        if self.tree.is_empty() {
            p.push(ParamProblem::new(
                "file",
                format!("`{}` has no movable joint", self.spec.file),
            ));
        }
        p
    }

    fn coordinates(&self) -> Vec<String> {
        self.joints.clone()
    }

    /// [`Urdf::size_warning`].
    fn size_warning(&self) -> Option<String> {
        Urdf::size_warning(self)
    }

    /// `M` by CRBA, and [`Terms::InverseDynamics`] by one RNEA pass.
    fn mass_structure(&self) -> MassStructure {
        MassStructure::Recursive
    }

    /// The 10 inertial parameters of every body in the tree's order
    /// ([`crate::models::rigid_body`]): `[m, m c_x, m c_y, m c_z, I_xx,
    /// I_xy, I_yy, I_xz, I_yz, I_zz]` in the body's (joint's) frame, the
    /// inertia about its origin, with the links fixed to it merged and the
    /// masses perturbed (kg, kg m, kg m^2).
    fn regressor_parameters(&self) -> Option<Vec<f64>> {
        let p = self.tree.bodies.iter();
        Some(p.flat_map(|b| b.inertia.parameters()).collect())
    }

    /// `LINK.m`, `LINK.mc_x`, ..., `LINK.I_zz` per body, `LINK` the child
    /// link of its movable joint.
    fn regressor_parameter_names(&self) -> Vec<String> {
        const NAMES: [&str; 10] = [
            "m", "mc_x", "mc_y", "mc_z", "I_xx", "I_xy", "I_yy", "I_xz", "I_yz", "I_zz",
        ];
        let links = self.body_links.iter();
        links
            .flat_map(|l| NAMES.iter().map(move |n| format!("{l}.{n}")))
            .collect()
    }
}

impl Dynamics for Urdf {
    type Workspace = TreeData;

    /// The tree's per-body data ([`RigidBodyTree::data`]).
    fn workspace(&self) -> TreeData {
        self.tree.data()
    }

    /// With the regressor's motion subspaces ([`RigidBodyTree::regressor_data`]).
    fn regressor_workspace(&self) -> TreeData {
        self.tree.regressor_data()
    }

    /// The transforms of `q` ([`RigidBodyTree::joint_transforms`]), then
    /// `h` by RNEA with `qdd = 0` and `M` by CRBA, or `M qdd + h` by RNEA,
    /// `C` by [`coriolis()`], `Y` by [`regressor()`].
    /// `workspace` must be this model's (of its number of bodies).
    #[inline(always)]
    fn evaluate(
        &self,
        d: &mut TreeData,
        q: &[f64],
        qd: &[f64],
        terms: Terms<'_>,
    ) -> Result<(), DomainError> {
        self.tree.joint_transforms(q, d);
        match terms {
            Terms::Mass(m) => crba(&self.tree, d, m),
            Terms::Bias(h) => rnea(&self.tree, d, qd, None, h),
            Terms::MassAndBias(m, h) => {
                rnea(&self.tree, d, qd, None, h);
                crba(&self.tree, d, m);
            }
            Terms::InverseDynamics { qdd, tau } => rnea(&self.tree, d, qd, Some(qdd), tau),
            Terms::Coriolis(c) => coriolis(&self.tree, d, qd, c),
            Terms::Regressor { v, a, y } => regressor(&self.tree, d, qd, v, a, y),
        }
        Ok(())
    }
}
