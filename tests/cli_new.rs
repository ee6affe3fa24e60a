//! `fpiac new`: every template writes a graph that loads and runs (through
//! the library), the robot template on every shipped URDF, and the
//! refusals (an existing file, a missing or invalid URDF) with their
//! messages.

use fpiac::engine::Graph;
use std::path::{Path, PathBuf};
use std::process::Command;

fn fpiac(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh folder under the system's temporary folder.
fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fpiac-new-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Writes `template` (with `urdf`) to `out`; panics unless it succeeds.
fn new(template: &str, urdf: Option<&str>, out: &Path) {
    let mut args = vec!["new", template];
    args.extend(urdf);
    args.extend(["--out", out.to_str().unwrap()]);
    let (code, stdout, err) = fpiac(&args);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.starts_with(&format!("wrote {} ({template} template)", out.display())),
        "{stdout}"
    );
}

/// Loads, builds and runs the graph for `duration` seconds, without a
/// fault; returns, if the graph has a tracking error, its largest
/// |component| after the first 0.5 s and at the end.
fn run(file: &Path, duration: f64) -> Option<(f64, f64)> {
    let mut g = Graph::load(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    g.duration = Some(duration);
    let mut sim = g
        .build()
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    sim.run()
        .unwrap_or_else(|e| panic!("{}: {e:?}", file.display()));
    let log = sim.log();
    let t = log.time();
    let columns: Vec<Vec<f64>> = (0..20)
        .filter_map(|i| log.column(&format!("tracking_error.y[{i}]")))
        .collect();
    if columns.is_empty() {
        return None;
    }
    let late = columns
        .iter()
        .flat_map(|v| {
            v.iter()
                .zip(&t)
                .filter(|(_, t)| **t >= 0.5)
                .map(|(e, _)| e.abs())
        })
        .fold(0.0, f64::max);
    let last = columns
        .iter()
        .map(|v| v.last().unwrap().abs())
        .fold(0.0, f64::max);
    Some((late, last))
}

#[test]
fn every_template_loads_and_runs() {
    let dir = temp_dir("templates");
    for template in ["pid", "figure13", "empty"] {
        let out = dir.join(format!("{template}.ron"));
        new(template, None, &out);
        let errors = run(&out, 3.0);
        match template {
            // the PID settles on the step of t = 1 s within 2 s
            "pid" => assert!(errors.unwrap().1 < 1e-3, "{errors:?}"),
            // the springs track within 1 cm after 0.5 s
            "figure13" => assert!(errors.unwrap().0 < 0.01, "{errors:?}"),
            _ => assert_eq!(errors, None),
        }
    }
}

#[test]
fn the_robot_template_runs_on_every_shipped_urdf() {
    let dir = temp_dir("robots");
    let mut urdfs: Vec<PathBuf> = std::fs::read_dir("robots")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    urdfs.sort();
    assert!(urdfs.len() >= 5, "{urdfs:?}");
    for urdf in &urdfs {
        let stem = urdf.file_stem().unwrap().to_str().unwrap();
        let out = dir.join(format!("{stem}.ron"));
        new("robot", Some(urdf.to_str().unwrap()), &out);
        let text = std::fs::read_to_string(&out).unwrap();
        // q0 stated once: in the plant, the filter without `initial`
        assert_eq!(text.matches("q0: [").count(), 1, "{stem}");
        assert!(text.contains(r#""filter": {"ChainFilter": (order: 3, lambda: 1000.0)}"#));
        assert!(text.contains("mass_scale: 1.3") && text.contains("// links: {\""));
        // tracks within 1 cm (or 10 mrad) after half a second, no fault
        let worst = run(&out, 1.0).unwrap().0;
        assert!(worst < 0.01, "{stem}: largest tracking error {worst}");
    }
}

#[test]
fn the_nominal_motion_stays_inside_the_joint_limits() {
    // panda_joint4 is limited to [-3.0718, -0.0698], joint 6 to
    // [-0.0175, 3.7525], the fingers to [0, 0.04] m
    let dir = temp_dir("limits");
    let out = dir.join("panda.ron");
    new("robot", Some("robots/panda.urdf"), &out);
    let mut g = Graph::load(&out).unwrap();
    g.duration = Some(20.0);
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    let limits = [
        (3, -3.0718, -0.0698),
        (5, -0.0175, 3.7525),
        (7, 0.0, 0.04),
        (8, 0.0, 0.04),
    ];
    for (j, lo, hi) in limits {
        let q = sim.log().column(&format!("nominal.q[{j}]")).unwrap();
        let (min, max) = q
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
        assert!(
            min > lo && max < hi,
            "joint {j}: [{min}, {max}] in [{lo}, {hi}]"
        );
        // well inside: a quarter of the half-range at most
        assert!(max - min <= 0.5 * (hi - lo) + 1e-9, "joint {j}");
    }
}

#[test]
fn the_urdf_path_is_relative_to_the_output_folder() {
    // the output in a folder of the working directory (the crate)
    let dir = Path::new("target").join(format!("fpiac-new-relative-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("sub").join("ur5.ron");
    new("robot", Some("robots/ur5.urdf"), &out);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains(r#"model: {"Urdf": (file: "../../../robots/ur5.urdf")},"#),
        "{text}"
    );
    run(&out, 0.1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_existing_file_is_kept_unless_forced() {
    let dir = temp_dir("exists");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("mine.ron");
    std::fs::write(&out, "keep me").unwrap();
    let o = out.to_str().unwrap();
    let (code, _, err) = fpiac(&["new", "empty", "--out", o]);
    assert_eq!(code, 2);
    assert_eq!(
        err,
        format!("error: --out {o}: the file exists; pass --force to overwrite it\n")
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me");
    let (code, _, err) = fpiac(&["new", "empty", "--out", o, "--force"]);
    assert_eq!(code, 0, "{err}");
    run(&out, 0.1);
}

#[test]
fn a_missing_or_invalid_urdf_is_named() {
    let dir = temp_dir("bad");
    let o = dir.join("r.ron");
    let o = o.to_str().unwrap();
    let cases = [
        (
            vec!["new", "robot", "robots/no_such.urdf", "--out", o],
            "error: fpiac new robot: cannot read the URDF file `robots/no_such.urdf`: No such file or directory (os error 2)\n",
        ),
        (
            vec![
                "new",
                "robot",
                "tests/robots_cli/urdf/floating.urdf",
                "--out",
                o,
            ],
            "error: fpiac new robot: tests/robots_cli/urdf/floating.urdf:18: joint `shoulder` is a `floating` joint, which fpiac does not support: a model has a fixed base and revolute, continuous, prismatic and fixed joints\n",
        ),
        (
            vec![
                "new",
                "robot",
                "tests/robots_cli/urdf/not_xml.urdf",
                "--out",
                o,
            ],
            "error: fpiac new robot: cannot parse the URDF file `tests/robots_cli/urdf/not_xml.urdf`: Elements not properly nested\n",
        ),
        (
            vec!["new", "robot", "--out", o],
            "error: `fpiac new robot` takes the robot's URDF file: `fpiac new robot robots/ur5.urdf --out my_robot.ron`\n",
        ),
        (
            vec!["new", "pid", "robots/ur5.urdf", "--out", o],
            "error: `fpiac new pid` takes no URDF file (got `robots/ur5.urdf`); only `fpiac new robot` does\n",
        ),
    ];
    for (args, expected) in cases {
        let (code, _, err) = fpiac(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err, expected, "{args:?}");
        assert!(!Path::new(o).exists(), "{args:?}");
    }
}
