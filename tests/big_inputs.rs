//! Big inputs say what they cost before the work starts: a graph of
//! `BIG_GRAPH_BLOCKS` blocks or more (`fpiac check`, `fpiac run`) and a URDF
//! robot of `BIG_ROBOT_BODIES` bodies or more (`fpiac dynamics`, and a
//! graph whose plant holds it) print a warning on standard error, and the
//! command goes on. The inputs are
//! generated here, at the thresholds and one below.

use fpiac::models::urdf::BIG_ROBOT_BODIES;
use fpiac::run::BIG_GRAPH_BLOCKS;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fpiac-big-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn fpiac(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(args)
        .output()
        .unwrap()
}

/// A graph file of `chains` independent Sine -> Gain -> Delay chains.
fn chains(dir: &Path, chains: usize) -> String {
    let mut blocks = String::new();
    let mut wires = String::new();
    for i in 0..chains {
        blocks.push_str(&format!(
            "\"s{i}\": {{\"Sine\": (amplitude: [1.0], omega: [6.0])}},\n\
             \"g{i}\": {{\"Gain\": (k: 0.5)}},\n\
             \"d{i}\": {{\"Delay\": (initial: [0.0])}},\n"
        ));
        wires.push_str(&format!(
            "(\"s{i}.q\", \"g{i}.u\"), (\"g{i}.y\", \"d{i}.u\"),\n"
        ));
    }
    let path = dir.join(format!("chains_{chains}.ron"));
    let text = format!(
        "(name: \"chains\", dt: 0.001, duration: 0.002,\nblocks: {{\n{blocks}}},\nwires: [\n{wires}],\n)\n"
    );
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn a_graph_of_many_blocks_is_announced_and_still_checked_and_run() {
    let dir = temp_dir("graph");
    let n = BIG_GRAPH_BLOCKS.div_ceil(3);
    let big = chains(&dir, n);
    let o = fpiac(&["check", &big]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    let blocks = 3 * n;
    assert!(
        stderr.starts_with(&format!(
            "warning: the graph has {blocks} blocks: checking and building it takes about 2 s and 0.4 GB, and each cycle about 6 ms, its buffers at least 0.8 MB"
        )),
        "{stderr}"
    );
    assert!(stderr.contains("docs/PERFORMANCE.md"), "{stderr}");
    assert!(
        stdout.starts_with(&format!("chains: ok ({blocks} blocks")),
        "{stdout}"
    );
    // a run says it before the cycles, and runs them
    let out = dir.join("out");
    let o = fpiac(&["run", &big, "--log", "none", "--out", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.starts_with(&format!("warning: the graph has {blocks} blocks")),
        "{stderr}"
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("chains: 2 cycles"));
    // one chain fewer: below the threshold, nothing is said
    let small = chains(&dir, n - 1);
    let o = fpiac(&["check", &small]);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        !String::from_utf8_lossy(&o.stderr).contains("warning"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A model file of a URDF robot of `bodies` links, each on a revolute
/// joint to the base (a star: one level deep, so that it evaluates fast).
fn star(dir: &Path, bodies: usize) -> String {
    let mut urdf =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"star\">\n<link name=\"base\"/>\n");
    for i in 0..bodies {
        urdf.push_str(&format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"0 0 0.05\"/><mass value=\"1.0\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n\
             <joint name=\"j{i}\" type=\"revolute\"><origin xyz=\"0 0 0.1\"/><parent link=\"base\"/>\
             <child link=\"l{i}\"/><axis xyz=\"0 1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"1\"/></joint>\n"
        ));
    }
    urdf.push_str("</robot>\n");
    std::fs::write(dir.join(format!("star{bodies}.urdf")), urdf).unwrap();
    let model = dir.join(format!("star{bodies}.ron"));
    std::fs::write(
        &model,
        format!("{{\"Urdf\": (file: \"star{bodies}.urdf\")}}"),
    )
    .unwrap();
    model.display().to_string()
}

fn dynamics(model: &str, n: usize) -> Output {
    let q = format!("[{}]", vec!["0.1"; n].join(", "));
    fpiac(&["dynamics", model, "--q", &q, "--qd", &q])
}

#[test]
fn a_robot_of_many_bodies_is_announced_and_still_evaluated() {
    let dir = temp_dir("robot");
    let n = BIG_ROBOT_BODIES;
    let model = star(&dir, n);
    let o = dynamics(&model, n);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.starts_with(&format!(
            "warning: `{}` has 1000 bodies (1 deep): M(q) and C(q, qd) are 8 MB each (8 n^2 bytes), the regressor Y with its workspace 128 MB (128 n^2 bytes); one evaluation of M walks 1.0e3 body-ancestor pairs, and a Plant or InverseDynamics that solves with M factorises it every cycle, n^3/3 = 3.3e8 flops (about 0.3 s a cycle at 1 Gflop/s)",
            dir.join("star1000.urdf").display()
        )),
        "{stderr}"
    );
    assert!(stderr.contains("help: merge the links"), "{stderr}");
    // the JSON is still printed, whole
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.starts_with("{\"joints\": [\"j0\", \"j1\""),
        "{}",
        &stdout[..100]
    );
    assert!(
        stdout.ends_with("]]}\n"),
        "{}",
        &stdout[stdout.len() - 100..]
    );
    assert_eq!(stdout.matches('[').count(), stdout.matches(']').count());
    // one body fewer: nothing is said
    let model = star(&dir, n - 1);
    let o = dynamics(&model, n - 1);
    assert_eq!(o.status.code(), Some(0));
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A graph file with one `Plant` of the star robot of `bodies` bodies
/// (written by [`star`]), its input left unconnected.
fn plant_graph(dir: &Path, bodies: usize) -> String {
    star(dir, bodies);
    let list = |v: &str| vec![v.to_string(); bodies].join(", ");
    let actuated: Vec<String> = (0..bodies).map(|i| i.to_string()).collect();
    let text = format!(
        "(name: \"p\", dt: 0.001, duration: 0.002, blocks: {{\"plant\": {{\"Plant\": (model: {{\"Urdf\": (file: \"star{bodies}.urdf\")}}, actuated: [{}], q0: [{}], qd0: [{}])}}}}, wires: [])",
        actuated.join(", "),
        list("0.0"),
        list("0.0")
    );
    let path = dir.join(format!("plant{bodies}.ron"));
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn a_plant_of_a_robot_of_many_bodies_is_announced_before_the_graph_is_checked() {
    let dir = temp_dir("plant");
    let n = BIG_ROBOT_BODIES;
    let o = fpiac(&["check", &plant_graph(&dir, n)]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.starts_with(&format!(
            "warning: block `plant` (Plant), parameter `model`: `{}` has 1000 bodies (1 deep): M(q) and C(q, qd) are 8 MB each",
            dir.join("star1000.urdf").display()
        )),
        "{stderr}"
    );
    // then the graph is checked as ever: its unconnected input is refused
    let error = stderr.find("error: ").unwrap();
    assert!(
        stderr[error..].contains("input `plant.u` is not connected"),
        "{stderr}"
    );
    assert_eq!(o.status.code(), Some(2));
    // one body fewer: only the error
    let o = fpiac(&["check", &plant_graph(&dir, n - 1)]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.starts_with("error: ") && !stderr.contains("warning"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
