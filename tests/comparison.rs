//! The controller comparison (`graphs/comparison/`, `docs/COMPARISON.md`):
//! golden files of every controller's graph on both robots, and the claims
//! of the comparison's verdict, computed from the same runs.
//!
//! Golden files: every graph is run as written, downsampled to every 50th
//! cycle, and compared with `tests/golden/comparison_<name>.csv` column by
//! column: `|actual - golden| <= abs + 1e-9 |golden|` with `abs` 1e-9 for
//! coordinates, errors, sliding variables and estimates and 1e-6 for
//! torques (the tolerances of `tests/robots.rs`: room for another
//! platform's `sin` and `cos`, not for a change of an equation); except
//! Slotine-Li on the UR5, whose adaptive loop amplifies rounding: a
//! reordered sum in the regressor (a change of 1e-16 relative) moved its
//! `q` by 1.5e-8 rad, `s` by 4.7e-7 rad/s, the estimates by 1.3e-7 and `u`
//! by 7.1e-7 N m over the 10 s, so its tolerances are 1e-6 and, for the
//! torques, 1e-4 (a change of an equation or a gain moves them by far
//! more).
//! `UPDATE_GOLDEN=1 cargo test --test comparison` rewrites the files
//! (inspect the diffs).

#[path = "common/golden.rs"]
mod golden_table;

use fpiac::engine::{Graph, SignalLog};

const LAWS: [&str; 6] = [
    "fpiac_measured_response",
    "computed_torque",
    "pd_gravity",
    "pid",
    "slotine_li",
    "sliding_mode",
];

const SIGNALS: &[&str] = &[
    "plant.q",
    "tracking_error.y",
    "controller.u",
    "controller.s",
    "controller.theta",
    "model.u",
    "deformation.angle",
];

const STRIDE: usize = 50;

fn run(graph: &str, set: &[(&str, &str)]) -> SignalLog {
    let mut g = Graph::load(graph).unwrap();
    for (p, v) in set {
        g.set(p, v).unwrap();
    }
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    sim.log().clone()
}

fn tolerance(column: &str) -> f64 {
    if column.contains(".u[") { 1e-6 } else { 1e-9 }
}

/// The tolerances of Slotine-Li on the UR5 (see the module's docs).
fn tolerance_adaptive(column: &str) -> f64 {
    if column.contains(".u[") { 1e-4 } else { 1e-6 }
}

#[test]
fn every_controller_on_both_robots_matches_its_golden_file() {
    for robot in ["ur5", "arm3"] {
        for law in LAWS {
            let name = format!("{robot}_{law}");
            let log = run(&format!("graphs/comparison/{name}.ron"), &[]);
            let actual = golden_table::table(&log, SIGNALS, STRIDE);
            assert!(actual.0.len() > 9, "{name}: signals logged");
            let path = format!("tests/golden/comparison_{name}.csv");
            let tol = if name == "ur5_slotine_li" {
                tolerance_adaptive
            } else {
                tolerance
            };
            if let Err(e) = golden_table::check_file(&path, &actual, tol) {
                panic!("{name}: {e}");
            }
        }
    }
}

/// RMS of the tracking error over the last half (`t >= 5 s`).
fn rms_last_half(log: &SignalLog) -> f64 {
    let t = log.time();
    let first = t.iter().position(|&t| t >= 5.0 - 1e-9).unwrap();
    let mut e = Vec::new();
    for c in log
        .columns()
        .iter()
        .filter(|c| c.starts_with("tracking_error.y["))
    {
        e.extend_from_slice(&log.column(c).unwrap()[first..]);
    }
    (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
}

fn rms_of(robot: &str, law: &str, set: &[(&str, &str)]) -> f64 {
    let graph = match law {
        "fpiac" if robot == "ur5" => "graphs/ur5_fpiac.ron".to_string(),
        "fpiac" => "graphs/fig01_fpiac_arm.ron".to_string(),
        _ => format!("graphs/comparison/{robot}_{law}.ron"),
    };
    rms_last_half(&run(&graph, set))
}

/// The verdict's first claim: without noise at 1 ms, FPIAC tracks better
/// than computed torque control with the same wrong model and the same
/// kinematic block on both robots (it is computed torque plus the
/// deformation), and both model-based laws with an integral beat PD with
/// gravity compensation, which has none.
#[test]
fn fpiac_improves_on_computed_torque_with_the_same_wrong_model() {
    for robot in ["ur5", "arm3"] {
        let fpiac = rms_of(robot, "fpiac", &[]);
        let ct = rms_of(robot, "computed_torque", &[]);
        let pd = rms_of(robot, "pd_gravity", &[]);
        assert!(
            fpiac < ct / 1.5,
            "{robot}: FPIAC {fpiac:.3e}, computed torque {ct:.3e}"
        );
        assert!(
            ct < pd,
            "{robot}: computed torque {ct:.3e}, PD + gravity {pd:.3e}"
        );
    }
}

/// Runs `graph` with `set`; its log, or `None` on a run-time fault.
fn try_run(graph: &str, set: &[(&str, &str)]) -> Option<SignalLog> {
    let mut g = Graph::load(graph).unwrap();
    for (p, v) in set {
        g.set(p, v).unwrap();
    }
    let mut sim = g.build().unwrap();
    sim.run().ok().map(|_| sim.log().clone())
}

/// The largest absolute torque and the torque's total variation per second
/// over the last half, of the columns `force[..]`.
fn torque(log: &SignalLog, force: &str) -> (f64, f64) {
    let t = log.time();
    let first = t.iter().position(|&t| t >= 5.0 - 1e-9).unwrap();
    let span = t[t.len() - 1] - t[first];
    let (mut max, mut variation) = (0.0f64, 0.0);
    for c in log
        .columns()
        .iter()
        .filter(|c| c.starts_with(&format!("{force}[")))
    {
        let v = log.column(c).unwrap();
        max = v.iter().fold(max, |m, x| m.max(x.abs()));
        variation += v[first..]
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .sum::<f64>();
    }
    (max, variation / span)
}

/// The verdict's model-error claim: from half to twice the true masses
/// FPIAC's error stays within 5 % of its error with the true masses on
/// both robots, while computed torque's is more than five times its own at
/// half the masses.
#[test]
fn fpiac_does_not_depend_on_the_models_error_and_computed_torque_does() {
    for (robot, scaled) in [
        (
            "ur5",
            [
                ["model.model.mass_scale", "0.5"],
                ["model.model.links", "{}"],
            ],
        ),
        (
            "arm3",
            [["model.model.m2", "5.0"], ["model.model.m3", "10.0"]],
        ),
    ] {
        let exact: &[(&str, &str)] = if robot == "ur5" {
            &[
                ("model.model.mass_scale", "1.0"),
                ("model.model.links", "{}"),
            ]
        } else {
            &[
                ("model.model.m2", "10.0"),
                ("model.model.m3", "20.0"),
                ("model.model.theta", "50.0"),
            ]
        };
        let mut half: Vec<(&str, &str)> = scaled.iter().map(|[p, v]| (*p, *v)).collect();
        if robot == "arm3" {
            half.push(("model.model.theta", "25.0"));
        }
        let reference = rms_of(robot, "fpiac", exact);
        let at_half = rms_of(robot, "fpiac", &half);
        assert!(
            (at_half / reference - 1.0).abs() < 0.05,
            "{robot}: FPIAC {at_half:.3e} at half the masses, {reference:.3e} with the true ones"
        );
        let ct_exact = rms_of(robot, "computed_torque", exact);
        let ct_half = rms_of(robot, "computed_torque", &half);
        assert!(
            ct_half > 5.0 * ct_exact,
            "{robot}: computed torque {ct_half:.3e} vs {ct_exact:.3e}"
        );
        // FPIAC with the wrong model is as good as computed torque with the exact one
        assert!(
            (reference / ct_exact - 1.0).abs() < 0.05,
            "{robot}: {reference:.3e} vs {ct_exact:.3e}"
        );
    }
}

/// The verdict's noise claims on the UR5 at 1e-3 rad and 1 ms: FPIAC's
/// tracking holds but its peak torque is over five times its noise-free
/// one and its torque varies over five times as much as the PID's;
/// Slotine-Li without a dead zone fails, with the dead zone and the box
/// it runs.
#[test]
fn noise_makes_fpiac_chatter_and_slotine_li_drift() {
    let noisy = [("noise.sigma", "1e-3")];
    let fpiac = try_run("graphs/ur5_fpiac.ron", &noisy).unwrap();
    let clean = try_run("graphs/ur5_fpiac.ron", &[]).unwrap();
    assert!(rms_last_half(&fpiac) < 1.1 * rms_last_half(&clean));
    let (peak, variation) = torque(&fpiac, "model.u");
    let (clean_peak, _) = torque(&clean, "model.u");
    assert!(peak > 5.0 * clean_peak, "{peak} vs {clean_peak}");
    let pid = try_run("graphs/comparison/ur5_pid.ron", &noisy).unwrap();
    let (_, pid_variation) = torque(&pid, "controller.u");
    assert!(
        variation > 5.0 * pid_variation,
        "{variation} vs {pid_variation}"
    );
    let slotine = "graphs/comparison/ur5_slotine_li.ron";
    assert!(
        try_run(slotine, &noisy).is_none(),
        "Slotine-Li without a dead zone fails"
    );
    // the box theta_0 +- (|theta_0| + 0.01) around the model's parameters
    // and the dead zone for 1e-3 rad (examples/comparison.rs)
    let mut g = Graph::load(slotine).unwrap();
    g.duration = Some(0.001);
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    let log = sim.log();
    let theta0: Vec<f64> = log
        .columns()
        .iter()
        .filter(|c| c.starts_with("controller.theta["))
        .map(|c| log.column(c).unwrap()[0])
        .collect();
    assert_eq!(theta0.len(), 60);
    let list = |sign: f64| {
        let v: Vec<String> = theta0
            .iter()
            .map(|t| format!("{:?}", t + sign * (t.abs() + 0.01)))
            .collect();
        format!("[{}]", v.join(", "))
    };
    let (lower, upper) = (list(-1.0), list(1.0));
    let robust = [
        ("noise.sigma", "1e-3"),
        ("controller.dead_zone", "5.2"),
        ("controller.lower", lower.as_str()),
        ("controller.upper", upper.as_str()),
    ];
    assert!(
        try_run(slotine, &robust).is_some(),
        "with the dead zone and the box it runs"
    );
}

/// FPIAC with its response measured by the chain filter: the paper's
/// lambda_a = 0.9 diverges within 0.1 s without noise, 0.5 (the graph's)
/// tracks as with the plant's exact acceleration.
#[test]
fn fpiac_with_a_measured_response_needs_a_smaller_lambda_a() {
    let graph = "graphs/comparison/ur5_fpiac_measured_response.ron";
    let mut g = Graph::load(graph).unwrap();
    g.set("deformation.lambda_a", "0.9").unwrap();
    g.set("deformation.r_a", "1000.0").unwrap();
    let mut sim = g.build().unwrap();
    let fault = sim.run().unwrap_err();
    assert!(fault.time < 0.1, "fault at {}", fault.time);
    let measured = rms_last_half(&try_run(graph, &[]).unwrap());
    let exact = rms_of("ur5", "fpiac", &[]);
    assert!(
        (measured / exact - 1.0).abs() < 0.01,
        "{measured:.4e} vs {exact:.4e}"
    );
}
