//! `fpiac dynamics` and URDF loading errors through the binary: the JSON
//! output, and a catalogue of bad inputs in `tests/robots_cli/cases/`
//! (`<case>.args`: the arguments, one per line; `<case>.expected`: `exit: N`
//! and the whole standard error). `UPDATE_EXPECTED=1 cargo test --test
//! robots_cli` rewrites the expected files; read the diff before committing.

use fpiac::models::{Arm3, Model, ModelObject, Urdf};
use nalgebra::DMatrix;
use std::collections::BTreeMap;
use std::process::Command;

fn fpiac(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(args)
        .output()
        .unwrap()
}

/// The JSON object printed by `fpiac dynamics` (read with ron, which
/// reads this JSON).
struct Dynamics {
    joints: Vec<String>,
    m: Vec<Vec<f64>>,
    h: Vec<f64>,
}

fn dynamics(model: &str, q: &str, qd: &str) -> Dynamics {
    let o = fpiac(&["dynamics", model, "--q", q, "--qd", qd]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = String::from_utf8(o.stdout).unwrap();
    assert_eq!(text.lines().count(), 1, "one line: {text}");
    let mut v: BTreeMap<String, ron::Value> = ron::from_str(&text).unwrap();
    let mut take = |k: &str| v.remove(k).unwrap();
    Dynamics {
        joints: take("joints").into_rust().unwrap(),
        m: take("M").into_rust().unwrap(),
        h: take("h").into_rust().unwrap(),
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// The printed numbers read back to the model's own values, bit for bit.
#[test]
fn dynamics_prints_the_models_values_at_full_precision() {
    let q = [0.3, -1.1, 2.2];
    let qd = [1.5, -0.25, 0.125];
    let d = dynamics(
        "tests/robots_cli/models/arm3.ron",
        "[0.3, -1.1, 2.2]",
        "[1.5, -0.25, 0.125]",
    );
    let a = Arm3::exact();
    let (mut m, mut h) = (DMatrix::zeros(3, 3), vec![0.0; 3]);
    a.mass_and_bias(&q, &qd, &mut m, &mut h).unwrap();
    assert_eq!(d.joints, ["q1", "q2", "q3"]);
    for r in 0..3 {
        let row: Vec<f64> = (0..3).map(|c| m[(r, c)]).collect();
        assert_eq!(bits(&d.m[r]), bits(&row));
    }
    assert_eq!(bits(&d.h), bits(&h));
}

#[test]
fn dynamics_of_a_urdf_names_its_joints_and_resolves_the_path_from_the_model_file() {
    let d = dynamics(
        "tests/robots_cli/models/two_link.ron",
        "[0.5, -0.5]",
        "[1.0, 2.0]",
    );
    assert_eq!(d.joints, ["shoulder", "elbow"]);
    let u = Urdf::from_file("tests/robots_cli/urdf/two_link.urdf").unwrap();
    let (mut m, mut h) = (DMatrix::zeros(2, 2), vec![0.0; 2]);
    u.mass_and_bias(&[0.5, -0.5], &[1.0, 2.0], &mut m, &mut h)
        .unwrap();
    assert_eq!(bits(&d.h), bits(&h));
    assert_eq!(bits(&d.m[1]), bits(&[m[(1, 0)], m[(1, 1)]]));
}

#[test]
fn bad_inputs_have_their_pinned_messages_and_exit_code_2() {
    let update = std::env::var("UPDATE_EXPECTED").is_ok_and(|v| v == "1");
    let mut cases: Vec<_> = std::fs::read_dir("tests/robots_cli/cases")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "args"))
        .collect();
    cases.sort();
    assert!(cases.len() >= 15);
    let mut failures = Vec::new();
    for case in cases {
        let text = std::fs::read_to_string(&case).unwrap();
        let args: Vec<&str> = text.lines().collect();
        let o = fpiac(&args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!stderr.contains("panicked"), "{case:?}: {stderr}");
        assert_eq!(o.status.code(), Some(2), "{case:?}: {stderr}");
        assert!(o.stdout.is_empty(), "{case:?}: nothing on stdout");
        let got = format!("exit: 2\n{stderr}");
        let expected = case.with_extension("expected");
        if update {
            std::fs::write(&expected, &got).unwrap();
        } else if std::fs::read_to_string(&expected).ok().as_deref() != Some(&got) {
            failures.push(format!("{case:?}:\n{got}"));
        }
    }
    assert!(
        failures.is_empty(),
        "messages differ (UPDATE_EXPECTED=1 rewrites them):\n{}",
        failures.join("\n")
    );
}

/// `g`, `C` and, with `--regressor`, `Y`, `theta` and `theta_names`: the
/// model's own values, bit for bit; `--v` defaults to `qd`, `--a` to 0.
#[test]
fn dynamics_prints_g_c_and_the_regressor() {
    let (q, qd, v, a) = (
        [0.3, -1.1, 2.2],
        [1.5, -0.25, 0.125],
        [0.5, 1.0, -2.0],
        [3.0, -1.0, 0.25],
    );
    let run = |extra: &[&str]| {
        let mut args = vec![
            "dynamics",
            "tests/robots_cli/models/arm3.ron",
            "--q",
            "[0.3, -1.1, 2.2]",
            "--qd",
            "[1.5, -0.25, 0.125]",
        ];
        args.extend_from_slice(extra);
        let o = fpiac(&args);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        ron::from_str::<BTreeMap<String, ron::Value>>(&String::from_utf8(o.stdout).unwrap())
            .unwrap()
    };
    let rows = |v: &ron::Value| -> Vec<Vec<f64>> { v.clone().into_rust().unwrap() };
    let flat = |m: &DMatrix<f64>| -> Vec<Vec<f64>> {
        (0..m.nrows())
            .map(|r| (0..m.ncols()).map(|c| m[(r, c)]).collect())
            .collect()
    };
    let arm = Arm3::exact();
    let mut e = arm.evaluator();
    let mut g = vec![0.0; 3];
    e.bias(&q, &[0.0; 3], &mut g).unwrap();
    let mut c = DMatrix::zeros(3, 3);
    e.coriolis(&q, &qd, &mut c).unwrap();
    let mut y = DMatrix::zeros(3, 3);
    let mut y0 = DMatrix::zeros(3, 3);
    e.regressor(&q, &qd, &v, &a, &mut y).unwrap();
    e.regressor(&q, &qd, &qd, &[0.0; 3], &mut y0).unwrap();
    let plain = run(&[]);
    let got_g: Vec<f64> = plain["g"].clone().into_rust().unwrap();
    assert_eq!(bits(&got_g), bits(&g));
    assert_eq!(rows(&plain["C"]), flat(&c));
    assert!(!plain.contains_key("Y") && !plain.contains_key("theta"));
    let full = run(&[
        "--regressor",
        "--v",
        "[0.5, 1.0, -2.0]",
        "--a",
        "[3.0, -1.0, 0.25]",
    ]);
    assert_eq!(rows(&full["Y"]), flat(&y));
    let theta: Vec<f64> = full["theta"].clone().into_rust().unwrap();
    assert_eq!(theta, [50.0, 10.0, 20.0]);
    let names: Vec<String> = full["theta_names"].clone().into_rust().unwrap();
    assert_eq!(names, ["theta", "m2", "m3"]);
    assert_eq!(rows(&run(&["--regressor"])["Y"]), flat(&y0));
    // a model without a regressor form prints g but no C
    let o = fpiac(&[
        "dynamics",
        "tests/robots_cli/models/springs.ron",
        "--q",
        "[1.0, 2.5]",
        "--qd",
        "[0.5, 0.0]",
    ]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("\"g\": [") && !text.contains("\"C\""),
        "{text}"
    );
}

/// A state whose values overflow: `fpiac dynamics` exits 3, names the
/// first quantity that is not finite, and prints no JSON (standard output
/// stays empty, so what it prints is always valid JSON).
#[test]
fn dynamics_refuses_to_print_a_value_that_is_not_finite() {
    let out = fpiac(&[
        "dynamics",
        "tests/robots_cli/models/two_link.ron",
        "--q",
        "[0.0, 0.0]",
        "--qd",
        "[1e200, 1e200]",
    ]);
    assert_eq!(out.status.code(), Some(3));
    assert!(out.stdout.is_empty());
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "error: tests/robots_cli/models/two_link.ron: h[0] = NaN is not finite at this state \
         (the model's values overflow); no JSON is printed\n"
    );
}
