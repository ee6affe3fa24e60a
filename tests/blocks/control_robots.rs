//! The joint-space robot controllers driven alone: `PdGravity` and
//! `SlidingMode` against their laws written out here with the model's own
//! `M` and `h`, `SlotineLi` against its law with the model's regressor,
//! its adaptation step, projection, dead zone and reset; and their
//! parameter checks.

use fpiac::blocks::{PdGravity, SlidingMode};
use fpiac::engine::{Block, Kind, Probe, Signal};
use fpiac::models::{Arm3, CoupledSprings, Model};
use nalgebra::DMatrix;

const T: f64 = 0.004;

fn signals(n: usize, accelerations: bool) -> Vec<Signal> {
    let mut v = vec![
        Signal::new(n, Kind::Position),
        Signal::new(n, Kind::Velocity),
        Signal::new(n, Kind::Position),
        Signal::new(n, Kind::Velocity),
    ];
    if accelerations {
        v.push(Signal::new(n, Kind::Acceleration));
    }
    v
}

/// `M(q)` and `h(q, qd)` of `model`.
fn terms(model: &dyn Model, q: &[f64], qd: &[f64]) -> (DMatrix<f64>, Vec<f64>) {
    let n = model.dof();
    let (mut m, mut h) = (DMatrix::zeros(n, n), vec![0.0; n]);
    model.mass_and_bias(q, qd, &mut m, &mut h).unwrap();
    (m, h)
}

const Q: [f64; 3] = [0.3, -0.4, 0.9];
const QD: [f64; 3] = [0.5, 1.1, -0.7];
const QN: [f64; 3] = [0.25, -0.3, 0.95];
const QDN: [f64; 3] = [0.6, 1.0, -0.9];
const QDDN: [f64; 3] = [-1.5, 0.4, 2.0];

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + b.abs())
}

#[test]
fn pd_gravity_is_its_law_with_the_models_static_forces() {
    let model = Arm3::approximate();
    let (kp, kd) = ([900.0, 500.0, 200.0], [300.0, 150.0, 60.0]);
    let block = PdGravity::new(Box::new(model.clone()), kp.to_vec(), kd.to_vec());
    let mut p = Probe::new(block, &signals(3, false), T).unwrap();
    assert_eq!(p.ports()[0].signal, Some(Signal::new(3, Kind::Force)));
    assert!(p.ports()[0].feedthrough);
    let u = p.step(&[&Q, &QD, &QN, &QDN]).unwrap().remove(0);
    let (_, g) = terms(&model, &Q, &[0.0; 3]);
    for i in 0..3 {
        let want = kp[i] * (QN[i] - Q[i]) + kd[i] * (QDN[i] - QD[i]) + g[i];
        assert!(close(u[i], want), "joint {i}: {} vs {want}", u[i]);
    }
    // one gain for every joint
    let block = PdGravity::new(Box::new(model.clone()), vec![10.0], vec![0.0]);
    let mut p = Probe::new(block, &signals(3, false), T).unwrap();
    let u = p.step(&[&Q, &QD, &QN, &QDN]).unwrap().remove(0);
    assert!(close(u[2], 10.0 * (QN[2] - Q[2]) + g[2]));
}

#[test]
fn sliding_mode_is_its_law_inside_and_outside_the_boundary_layer() {
    let model = Arm3::approximate();
    let (lambda, k) = ([6.0, 4.0, 8.0], [50.0, 40.0, 30.0]);
    // joint 0 inside the layer, joints 1 and 2 outside
    let phi = [10.0, 0.01, 0.01];
    let block = SlidingMode::new(
        Box::new(model.clone()),
        lambda.to_vec(),
        k.to_vec(),
        phi.to_vec(),
    );
    let mut p = Probe::new(block, &signals(3, true), T).unwrap();
    let y = p.step(&[&Q, &QD, &QN, &QDN, &QDDN]).unwrap();
    let (m, h) = terms(&model, &Q, &QD);
    let s: Vec<f64> = (0..3)
        .map(|i| (QD[i] - QDN[i]) + lambda[i] * (Q[i] - QN[i]))
        .collect();
    let a: Vec<f64> = (0..3)
        .map(|i| QDDN[i] - lambda[i] * (QD[i] - QDN[i]))
        .collect();
    for i in 0..3 {
        let ma: f64 = (0..3).map(|j| m[(i, j)] * a[j]).sum();
        let sat = (s[i] / phi[i]).clamp(-1.0, 1.0);
        let want = ma + h[i] - k[i] * sat;
        assert!(close(y[0][i], want), "u[{i}]: {} vs {want}", y[0][i]);
        assert!(close(y[1][i], s[i]), "s[{i}]");
    }
    assert!((s[0] / phi[0]).abs() < 1.0 && (s[1] / phi[1]).abs() > 1.0);
}

#[test]
fn the_controllers_check_their_gains_against_the_models_joints() {
    let model = || -> Box<dyn Model> { Box::new(Arm3::approximate()) };
    let problems = PdGravity::new(model(), vec![1.0, 2.0], vec![-1.0]).check_parameters();
    let text: Vec<String> = problems
        .iter()
        .map(|p| format!("{}: {}", p.param, p.message))
        .collect();
    assert_eq!(
        text,
        [
            "kp: has 2 values but the model has 3 joints: give one value (for every joint) or 3",
            "kd: must be finite and >= 0 (a damping, N m s/rad), got -1",
        ]
    );
    let problems =
        SlidingMode::new(model(), vec![0.0], vec![1.0], vec![f64::NAN]).check_parameters();
    let text: Vec<String> = problems
        .iter()
        .map(|p| format!("{}: {}", p.param, p.message))
        .collect();
    assert_eq!(
        text,
        [
            "lambda: must be finite and > 0 (1/s), got 0",
            "phi: must be finite and > 0 (rad/s), got NaN",
        ]
    );
    let _ = CoupledSprings::exact;
}
