//! Any byte string as a small tree of files: split at lines `%%` into a
//! top graph `top.ron`, the subsystem files `a.ron` and `b.ron` and a robot
//! `robot.urdf`, written into a scratch folder; the top file is loaded from
//! it (subsystems, their `set:` and rates resolved), built and run for 50
//! cycles.

use fpiac::engine::Graph;

/// The files of one input, in the order of its parts.
pub const FILES: [&str; 4] = ["top.ron", "a.ron", "b.ron", "robot.urdf"];

/// The separator of the parts.
pub const SEPARATOR: &[u8] = b"\n%%\n";

/// Runs one input; whether the tree loaded, was built and ran.
pub fn run(data: &[u8]) -> bool {
    let parts = split(data);
    let files: Vec<(&str, &[u8])> = FILES.iter().copied().zip(parts).collect();
    let dir = super::scratch::write(&FILES, &files);
    match Graph::load(dir.join("top.ron")) {
        Ok(graph) => super::load_run::build_and_run(graph, 50),
        Err(e) => {
            let _ = e.to_string();
            false
        }
    }
}

/// `data` cut at each [`SEPARATOR`], at most four parts.
fn split(data: &[u8]) -> Vec<&[u8]> {
    let mut parts = Vec::new();
    let mut rest = data;
    while parts.len() < FILES.len() - 1 {
        match rest.windows(SEPARATOR.len()).position(|w| w == SEPARATOR) {
            Some(i) => {
                parts.push(&rest[..i]);
                rest = &rest[i + SEPARATOR.len()..];
            }
            None => break,
        }
    }
    parts.push(rest);
    parts
}
