//! From a parsed URDF robot to a [`RigidBodyTree`]: fixed joints merged,
//! masses perturbed, unsupported elements rejected with their line.

use super::lines::{joint_child_line, joint_line, link_line};
use crate::models::rigid_body::spatial::{Inertia, Mat3, Transform, Vec3, rpy_rotation};
use crate::models::rigid_body::{Body, JointKind, RigidBodyTree};
use std::collections::{BTreeMap, HashMap};
use urdf_rs::JointType;

/// How the link masses of the file are changed (an approximate model).
pub struct Perturbation<'a> {
    /// Factor on every link's mass (and inertia tensor).
    pub mass_scale: f64,
    /// Masses (kg) that replace those of the named links.
    pub masses: &'a BTreeMap<String, f64>,
}

/// A URDF file that is no tree fpiac can model: where, and what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {problem}", line.map_or(String::new(), |l| format!(":{l}")))]
pub struct TreeError {
    /// The URDF file.
    pub file: String,
    /// The line of the element at fault, where it is found.
    pub line: Option<usize>,
    /// What is wrong.
    pub problem: TreeProblem,
}

/// What makes a URDF robot no fixed-base kinematic tree of supported
/// joints.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TreeProblem {
    /// Two links of one name.
    #[error("link `{0}` is defined twice")]
    LinkTwice(String),
    /// A joint type other than revolute, continuous, prismatic or fixed.
    #[error(
        "joint `{joint}` is a `{kind}` joint, which fpiac does not support: a model has a fixed base and revolute, continuous, prismatic and fixed joints"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type, as URDF names it.
        kind: String,
    },
    /// A joint that mimics another.
    #[error(
        "joint `{joint}` has a <mimic> element (it follows joint `{follows}`): mimic joints are not supported; remove the element to make it a coordinate of its own"
    )]
    Mimic {
        /// The joint.
        joint: String,
        /// The joint it follows.
        follows: String,
    },
    /// A joint naming a link the file does not define.
    #[error("joint `{joint}`: its {role} link `{link}` is not defined in the file")]
    MissingLink {
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The link.
        link: String,
    },
    /// A link that is the child of two joints.
    #[error(
        "joint `{joint}`: link `{link}` is already the child of joint `{other}`: a closed chain, which fpiac does not support (in a kinematic tree every link has one parent joint)"
    )]
    ClosedChain {
        /// The second joint.
        joint: String,
        /// The link.
        link: String,
        /// The first joint.
        other: String,
    },
    /// A movable joint whose axis is zero or not finite.
    #[error("joint `{joint}`: the axis {axis:?} has no direction")]
    NoAxis {
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A number that is not finite (NaN or infinite).
    #[error("{what} holds {value}, which is not a finite number")]
    NotFinite {
        /// The element and attribute.
        what: String,
        /// The value.
        value: f64,
    },
    /// A link's mass that is negative or not finite.
    #[error("link `{link}`: its mass {mass} is not a mass (a finite number >= 0, kg)")]
    BadMass {
        /// The link.
        link: String,
        /// The mass as written.
        mass: f64,
    },
    /// A link's inertia that no rigid body has.
    #[error("link `{link}`: {why}")]
    BadInertia {
        /// The link.
        link: String,
        /// What is wrong with it.
        why: String,
    },
    /// A joint whose lower limit is above its upper one.
    #[error("joint `{joint}`: its lower limit {lower} is above its upper limit {upper}")]
    LimitsReversed {
        /// The joint.
        joint: String,
        /// The lower limit.
        lower: f64,
        /// The upper limit.
        upper: f64,
    },
    /// No root link.
    #[error(
        "every link is the child of a joint: the joints form a closed loop (fpiac needs a tree whose root link is the fixed base)"
    )]
    NoRoot,
    /// Two root links.
    #[error(
        "link `{second}` is the child of no joint, and neither is link `{first}`: fpiac needs one tree (one root link, the fixed base)"
    )]
    TwoRoots {
        /// The first root.
        first: String,
        /// The second.
        second: String,
    },
    /// A link the root does not reach.
    #[error(
        "link `{link}` is not connected to the root link `{root}`: the joints around it form a closed loop"
    )]
    Unconnected {
        /// The link.
        link: String,
        /// The root link.
        root: String,
    },
}

/// A loaded robot.
pub struct Loaded {
    /// The tree of movable bodies.
    pub tree: RigidBodyTree,
    /// The movable joints in file order: the coordinates.
    pub joints: Vec<String>,
    /// Every link of the file, in file order.
    pub links: Vec<String>,
    /// The link of every body (the child of its movable joint), in the
    /// tree's order: the names of the regressor's parameters.
    pub body_links: Vec<String>,
}

/// Builds the tree of `robot` (parsed from `text`, the file `file`).
///
/// Every link gets the pose of its frame in the frame of the movable body
/// it belongs to (fixed joints merge a child into its parent); each
/// movable joint starts a new body whose tree transform is the parent's
/// pose composed with the joint's origin, and every link's inertia is
/// moved into its body's frame and added (links fixed to the base carry
/// no dynamics).
pub fn build(
    robot: &urdf_rs::Robot,
    text: &str,
    file: &str,
    gravity: Vec3,
    perturbation: &Perturbation<'_>,
) -> Result<Loaded, TreeError> {
    let at = |line: Option<usize>, problem| TreeError {
        file: file.to_string(),
        line,
        problem,
    };
    let at_joint = |name: &str, problem| at(joint_line(text, name), problem);
    super::physical::check(robot, text, file)?;
    let mut index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if index.insert(&l.name, i).is_some() {
            let problem = TreeProblem::LinkTwice(l.name.clone());
            return Err(at(link_line(text, &l.name), problem));
        }
    }
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    let mut coordinate = vec![usize::MAX; robot.joints.len()];
    let mut joints = Vec::new();
    for (j, joint) in robot.joints.iter().enumerate() {
        let name = &joint.name;
        let kind = match joint.joint_type {
            JointType::Revolute | JointType::Continuous | JointType::Prismatic => true,
            JointType::Fixed => false,
            ref other => {
                let kind = format!("{other:?}").to_lowercase();
                let joint = name.clone();
                return Err(at_joint(
                    name,
                    TreeProblem::UnsupportedJoint { joint, kind },
                ));
            }
        };
        if let Some(m) = &joint.mimic {
            let line = joint_child_line(text, name, "mimic").or_else(|| joint_line(text, name));
            let problem = TreeProblem::Mimic {
                joint: name.clone(),
                follows: m.joint.clone(),
            };
            return Err(at(line, problem));
        }
        let find = |link: &str, role: &'static str| {
            index.get(link).copied().ok_or_else(|| {
                let problem = TreeProblem::MissingLink {
                    joint: name.clone(),
                    role,
                    link: link.to_string(),
                };
                at_joint(name, problem)
            })
        };
        let p = find(&joint.parent.link, "parent")?;
        let c = find(&joint.child.link, "child")?;
        if let Some(other) = parent_joint[c] {
            let problem = TreeProblem::ClosedChain {
                joint: name.clone(),
                link: joint.child.link.clone(),
                other: robot.joints[other].name.clone(),
            };
            return Err(at_joint(name, problem));
        }
        parent_joint[c] = Some(j);
        children[p].push(j);
        if kind {
            let a = Vec3::from(joint.axis.xyz.0);
            if !(a.norm() > 0.0 && a.iter().all(|x| x.is_finite())) {
                let problem = TreeProblem::NoAxis {
                    joint: name.clone(),
                    axis: joint.axis.xyz.0,
                };
                return Err(at_joint(name, problem));
            }
            coordinate[j] = joints.len();
            joints.push(name.clone());
        }
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => return Err(at(None, TreeProblem::NoRoot)),
        [a, b, ..] => {
            let (a, b) = (&robot.links[*a].name, &robot.links[*b].name);
            let problem = TreeProblem::TwoRoots {
                first: a.clone(),
                second: b.clone(),
            };
            return Err(at(link_line(text, b), problem));
        }
    };
    // depth first from the root: every link's body and its pose there
    let mut bodies: Vec<Body> = Vec::new();
    let mut placed = vec![false; robot.links.len()];
    let mut body_links: Vec<String> = Vec::new();
    let mut stack = vec![(root, None::<usize>, Mat3::identity(), Vec3::zeros())];
    while let Some((l, body, r, p)) = stack.pop() {
        placed[l] = true;
        if let Some(b) = body {
            let inertia = link_inertia(&robot.links[l], &r, &p, perturbation);
            bodies[b].inertia = bodies[b].inertia.plus(&inertia);
        }
        for &j in children[l].iter().rev() {
            let joint = &robot.joints[j];
            let rj = rpy_rotation(joint.origin.rpy.0);
            let pj = Vec3::from(joint.origin.xyz.0);
            let (rc, pc) = (r * rj, r * pj + p);
            let c = index[joint.child.link.as_str()];
            let kind = match joint.joint_type {
                JointType::Prismatic => JointKind::Prismatic,
                JointType::Fixed => {
                    stack.push((c, body, rc, pc));
                    continue;
                }
                _ => JointKind::Revolute,
            };
            bodies.push(Body {
                joint: joint.name.clone(),
                parent: body,
                coordinate: coordinate[j],
                kind,
                axis: Vec3::from(joint.axis.xyz.0).normalize(),
                tree: Transform::from_pose(&rc, &pc),
                inertia: Inertia::zero(),
            });
            body_links.push(joint.child.link.clone());
            stack.push((c, Some(bodies.len() - 1), Mat3::identity(), Vec3::zeros()));
        }
    }
    if let Some(l) = placed.iter().position(|p| !p) {
        let problem = TreeProblem::Unconnected {
            link: robot.links[l].name.clone(),
            root: robot.links[root].name.clone(),
        };
        return Err(at(None, problem));
    }
    Ok(Loaded {
        tree: RigidBodyTree { bodies, gravity },
        joints,
        links: robot.links.iter().map(|l| l.name.clone()).collect(),
        body_links,
    })
}

/// The inertia of a link whose frame has pose `(r, p)` in its body's
/// frame, about the body's origin, with the perturbed mass: `m' = m s`
/// (or the override), inertia tensor times `m' / m` (a change of density;
/// a massless link given a mass becomes a point mass at its inertial
/// origin).
fn link_inertia(
    link: &urdf_rs::Link,
    r: &Mat3,
    p: &Vec3,
    perturbation: &Perturbation<'_>,
) -> Inertia {
    let i = &link.inertial;
    let m = i.mass.value;
    let m_new = perturbation
        .masses
        .get(&link.name)
        .copied()
        .unwrap_or(m * perturbation.mass_scale);
    let scale = if m != 0.0 { m_new / m } else { 0.0 };
    let t = &i.inertia;
    let tensor = Mat3::new(
        t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
    ) * scale;
    let ri = r * rpy_rotation(i.origin.rpy.0);
    let c = r * Vec3::from(i.origin.xyz.0) + p;
    Inertia::from_com(m_new, &c, &(ri * tensor * ri.transpose()))
}
