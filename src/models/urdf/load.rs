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

/// A loaded robot.
pub struct Loaded {
    /// The tree of movable bodies.
    pub tree: RigidBodyTree,
    /// The movable joints in file order: the coordinates.
    pub joints: Vec<String>,
    /// Every link of the file, in file order.
    pub links: Vec<String>,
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
) -> Result<Loaded, String> {
    let at_joint = |name: &str| match joint_line(text, name) {
        Some(l) => format!("{file}:{l}: joint `{name}`"),
        None => format!("{file}: joint `{name}`"),
    };
    let mut index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if index.insert(&l.name, i).is_some() {
            let line = link_line(text, &l.name).map_or(String::new(), |l| format!(":{l}"));
            return Err(format!("{file}{line}: link `{}` is defined twice", l.name));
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
                let ty = format!("{other:?}").to_lowercase();
                return Err(format!(
                    "{} is a `{ty}` joint, which fpiac does not support: a model has a fixed \
                     base and revolute, continuous, prismatic and fixed joints",
                    at_joint(name)
                ));
            }
        };
        if let Some(m) = &joint.mimic {
            let line = joint_child_line(text, name, "mimic")
                .or_else(|| joint_line(text, name))
                .map_or(String::new(), |l| format!(":{l}"));
            return Err(format!(
                "{file}{line}: joint `{name}` has a <mimic> element (it follows joint `{}`): \
                 mimic joints are not supported; remove the element to make it a coordinate \
                 of its own",
                m.joint
            ));
        }
        let find = |link: &str, role: &str| {
            index.get(link).copied().ok_or_else(|| {
                format!(
                    "{}: its {role} link `{link}` is not defined in the file",
                    at_joint(name)
                )
            })
        };
        let p = find(&joint.parent.link, "parent")?;
        let c = find(&joint.child.link, "child")?;
        if let Some(other) = parent_joint[c] {
            return Err(format!(
                "{}: link `{}` is already the child of joint `{}`: a closed chain, which fpiac \
                 does not support (in a kinematic tree every link has one parent joint)",
                at_joint(name),
                joint.child.link,
                robot.joints[other].name
            ));
        }
        parent_joint[c] = Some(j);
        children[p].push(j);
        if kind {
            let a = Vec3::from(joint.axis.xyz.0);
            if !(a.norm() > 0.0 && a.iter().all(|x| x.is_finite())) {
                return Err(format!(
                    "{}: the axis {:?} has no direction",
                    at_joint(name),
                    joint.axis.xyz.0
                ));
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
        [] => {
            return Err(format!(
                "{file}: every link is the child of a joint: the joints form a closed loop \
                 (fpiac needs a tree whose root link is the fixed base)"
            ));
        }
        [a, b, ..] => {
            let (a, b) = (&robot.links[*a].name, &robot.links[*b].name);
            let line = link_line(text, b).map_or(String::new(), |l| format!(":{l}"));
            return Err(format!(
                "{file}{line}: link `{b}` is the child of no joint, and neither is link `{a}`: \
                 fpiac needs one tree (one root link, the fixed base)"
            ));
        }
    };
    // depth first from the root: every link's body and its pose there
    let mut bodies: Vec<Body> = Vec::new();
    let mut placed = vec![false; robot.links.len()];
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
            stack.push((c, Some(bodies.len() - 1), Mat3::identity(), Vec3::zeros()));
        }
    }
    if let Some(l) = placed.iter().position(|p| !p) {
        return Err(format!(
            "{file}: link `{}` is not connected to the root link `{}`: the joints around it \
             form a closed loop",
            robot.links[l].name, robot.links[root].name
        ));
    }
    Ok(Loaded {
        tree: RigidBodyTree { bodies, gravity },
        joints,
        links: robot.links.iter().map(|l| l.name.clone()).collect(),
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
