//! `fpiac new robot URDF`: FPIAC on the robot of a URDF file (the structure
//! of graphs/ur5_fpiac.ron), every movable joint actuated, a slow sine
//! around the middle of each joint's range.

use crate::cli::error::CliError;
use fpiac::models::{Model, Urdf};
use std::fmt::Write;
use std::path::Path;

/// The nominal motion of one joint.
struct Joint {
    name: String,
    /// `revolute`, `continuous` or `prismatic`.
    kind: &'static str,
    /// The limits written in the file, if any.
    limits: Option<(f64, f64)>,
    offset: f64,
    amplitude: f64,
    omega: f64,
}

/// Rounded to 4 decimals, written as RON writes a float (`0.5`, `-1.0`).
fn num(x: f64) -> String {
    let r = (x * 1e4).round() / 1e4;
    format!("{:?}", if r == 0.0 { 0.0 } else { r })
}

fn list(v: impl Iterator<Item = String>) -> String {
    format!("[{}]", v.collect::<Vec<_>>().join(", "))
}

/// The joints of `urdf` (the model's coordinates, in its order) with their
/// nominal motions: the middle of the range, a quarter of the half-range
/// at most 0.5 rad (0.05 m for a prismatic joint), 0.6 to 1.2 rad/s.
fn joints(model: &Urdf, robot: &urdf_rs::Robot) -> Vec<Joint> {
    model
        .coordinates()
        .into_iter()
        .enumerate()
        .map(|(i, name)| {
            let j = robot.joints.iter().find(|j| j.name == name);
            let kind = match j.map(|j| &j.joint_type) {
                Some(urdf_rs::JointType::Prismatic) => "prismatic",
                Some(urdf_rs::JointType::Continuous) => "continuous",
                _ => "revolute",
            };
            let limits = j
                .filter(|j| kind != "continuous" && j.limit.upper > j.limit.lower)
                .map(|j| (j.limit.lower, j.limit.upper));
            let (cap, unbounded) = if kind == "prismatic" {
                (0.05, 0.1)
            } else {
                (0.5, std::f64::consts::PI)
            };
            let (lo, hi) = limits.unwrap_or((-unbounded, unbounded));
            Joint {
                name,
                kind,
                limits,
                offset: 0.5 * (lo + hi),
                amplitude: (0.25 * 0.5 * (hi - lo)).min(cap),
                omega: 0.6 + 0.1 * (i % 7) as f64,
            }
        })
        .collect()
}

/// The graph file's text: FPIAC on the robot of `urdf` (read from here),
/// named `file` in the graph (relative to the graph's folder).
pub fn graph(urdf: &Path, file: &str, name: &str, out: &Path) -> Result<String, CliError> {
    let bad = |e: String| CliError::Input(format!("fpiac new robot: {e}"));
    let model = Urdf::from_file(urdf).map_err(|e| bad(e.to_string()))?;
    let robot = urdf_rs::read_file(urdf).map_err(|e| {
        bad(format!(
            "cannot parse the URDF file `{}`: {e}",
            urdf.display()
        ))
    })?;
    let joints = joints(&model, &robot);
    if joints.is_empty() {
        return Err(bad(format!(
            "the URDF file `{}` has no movable joint: nothing to control",
            urdf.display()
        )));
    }
    let n = joints.len();
    // a link to name in the `links` example: the child of the middle joint
    let example_link = robot
        .joints
        .iter()
        .find(|j| j.name == joints[n / 2].name)
        .and_then(|j| robot.links.iter().find(|l| l.name == j.child.link))
        .map(|l| (l.name.clone(), l.inertial.mass.value));
    let zeros = list((0..n).map(|_| "0.0".to_string()));
    let indices = list((0..n).map(|i| i.to_string()));
    let q0 = list(joints.iter().map(|j| num(j.offset)));
    let mut s = String::new();
    let w = &mut s;
    // `write!` into a String cannot fail
    let _ = writeln!(
        w,
        "// FPIAC (the structure of graphs/ur5_fpiac.ron: Fig. 1, acceleration space) on\n\
         // the robot `{robot}` of {file}, written by `fpiac new robot`.\n\
         // Every movable joint is actuated; the nominal motion is a slow sine around\n\
         // the middle of each joint's range, a quarter of the half-range at most\n\
         // 0.5 rad (0.05 m), inside the limits of the file:\n\
         //",
        robot = robot.name
    );
    for (i, j) in joints.iter().enumerate() {
        let limits = j.limits.map_or("no limits".to_string(), |(lo, hi)| {
            format!("limits [{}, {}]", num(lo), num(hi))
        });
        let unit = if j.kind == "prismatic" { "m" } else { "rad" };
        let _ = writeln!(
            w,
            "//   {i}  {:<24} {:<10} {limits:<26} {} +- {} {unit} at {} rad/s",
            j.name,
            j.kind,
            num(j.offset),
            num(j.amplitude),
            num(j.omega)
        );
    }
    let _ = writeln!(
        w,
        "//\n\
         // The plant is the exact robot; the controller's model (`model`) is the same\n\
         // URDF with every link 30% heavier. The wrong-model knobs are `mass_scale`\n\
         // (every link's mass and inertia tensor times this factor; 1.0 for the exact\n\
         // model) and `links` (single links' masses in kg, see the comment there).\n\
         // q0 is stated once, in the plant: the filter starts from the first\n\
         // measurement (a ChainFilter without `initial`).\n\
         //\n\
         // Run:      fpiac run {out} --plots\n\
         // Variants: --set deformation.adaptive=false   (computed torque control with the wrong model)",
        out = out.display(),
    );
    let links = match &example_link {
        Some((link, mass)) => format!(
            "                // links: {{\"{link}\": (mass: {})}},   (its mass in the file: {} kg)\n",
            num(mass * 1.5),
            num(*mass)
        ),
        None => String::new(),
    };
    let _ = write!(
        w,
        r#"(
    name: "{name}",
    dt: 0.001,
    duration: 10.0,
    blocks: {{
        // the nominal motion, one component per joint (the table above)
        "nominal": {{"Sine": (
            amplitude: {amplitude},
            omega: {omega},
            offset: {q0},
        )}},
        // the exact robot, from its URDF; q0 (rad or m) is the nominal start
        "plant": {{"Plant": (
            model: {{"Urdf": (file: "{file}")}},
            actuated: {indices},
            q0: {q0},
            qd0: {zeros},
        )}},
        // measurement noise (rad or m); sigma: 0.0 for none
        "noise": {{"GaussianNoise": (sigma: 0.0, seed: 1)}},
        // no `initial`: the filter starts from its first input, the plant's q0
        "filter": {{"ChainFilter": (order: 3, lambda: 1000.0)}},
        "kinematic": {{"Kinematic": (poles: [6.0, 6.0, 6.0], base: Integral)}},
        "deformation": {{"AbstractRotation": (r_a: 1000.0, lambda_a: 0.9)}},
        "delay": {{"Delay": (initial: {zeros})}},
        // the approximate model: the same URDF, wrong on purpose
        "model": {{"InverseDynamics": (
            model: {{"Urdf": (
                file: "{file}",
                // every link's mass and inertia tensor times this factor
                mass_scale: 1.3,
                // a single link's mass (kg) instead of the scaled one, e.g.
{links}            )}},
            prescribed: {indices},
            actuated: {indices},
        )}},
        // helper for the tracking-error panel and sweep metrics: nominal - realised q
        "tracking_error": {{"Sum": (signs: [1.0, -1.0])}},
    }},
    wires: [
        ("plant.q", "noise.u"),
        ("noise.y", "filter.u"),
        ("nominal.q", "kinematic.nominal_q"),
        ("nominal.qd", "kinematic.nominal_qd"),
        ("nominal.qdd", "kinematic.nominal_qdd"),
        ("filter.q", "kinematic.q"),
        ("filter.qd", "kinematic.qd"),
        ("kinematic.desired", "deformation.desired"),
        ("delay.y", "deformation.previous"),
        ("plant.qdd", "deformation.response"),
        ("deformation.deformed", "delay.u"),
        ("filter.q", "model.q"),
        ("filter.qd", "model.qd"),
        ("deformation.deformed", "model.qdd"),
        ("model.u", "plant.u"),
        ("nominal.q", "tracking_error.u0"),
        ("plant.q", "tracking_error.u1"),
    ],
    // sweep metrics (fpiac sweep)
    metrics: (
        error: ["tracking_error.y"],
        force: ["model.u"],
        angle: "deformation.angle",
    ),
    // figure panels (fpiac run --plots)
    plots: [
        (file: "tracking_error", title: "Tracking errors of the joints",
         signals: ["tracking_error.y"],
         labels: ["error"],
         y_label: "nominal - realised (rad or m)"),
        (file: "torques", title: "Control torques and forces",
         signals: ["model.u"],
         labels: ["Q"],
         y_label: "Q (N m or N)"),
        (file: "angle", title: "Angle of the adaptive abstract rotation",
         signals: ["deformation.angle[0]"],
         labels: ["angle"],
         y_label: "angle (rad)"),
    ],
)
"#,
        amplitude = list(joints.iter().map(|j| num(j.amplitude))),
        omega = list(joints.iter().map(|j| num(j.omega))),
    );
    Ok(s)
}
