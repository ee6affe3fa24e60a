//! The joint-space robot controllers driven alone: `PdGravity` and
//! `SlidingMode` against their laws written out here with the model's own
//! `M` and `h`, `SlotineLi` against its law with the model's regressor,
//! its adaptation step, projection, dead zone and reset; and their
//! parameter checks.

use fpiac::blocks::{PdGravity, SlidingMode, SlotineLi};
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
    let springs = SlotineLi::new(
        Box::new(CoupledSprings::exact()),
        vec![1.0],
        vec![1.0],
        vec![1.0],
    );
    let text: Vec<String> = springs
        .check_parameters()
        .iter()
        .map(|p| format!("{}: {}", p.param, p.message))
        .collect();
    assert_eq!(text.len(), 1, "{text:?}");
    assert!(
        text[0].starts_with("model: the model `CoupledSprings`"),
        "{}",
        text[0]
    );
    assert!(text[0].contains("has no regressor form"), "{}", text[0]);
    let mut b = SlotineLi::new(model(), vec![6.0], vec![1.0], vec![1.0, 2.0]);
    b.upper = vec![100.0, 100.0, 10.0];
    let text: Vec<String> = b
        .check_parameters()
        .iter()
        .map(|p| format!("{}: {}", p.param, p.message))
        .collect();
    assert_eq!(
        text,
        [
            "upper: has 3 values but `gamma` has 2: give one value (for every component) or one per component",
            "gamma: has 2 values but the model has 3 parameters: give one value (for every parameter) or 3",
        ]
    );
    b.gamma = vec![1.0];
    let text: Vec<String> = b
        .check_parameters()
        .iter()
        .map(|p| format!("{}: {}", p.param, p.message))
        .collect();
    assert_eq!(
        text,
        [
            "upper: the model's parameter 2 (m3) = 25 is outside [-inf, 10]: the initial estimates must lie within the bounds (bound 10)"
        ]
    );
}

/// The model's regressor `Y(q, qd, v, a)`.
fn regressor(model: &dyn Model, q: &[f64], qd: &[f64], v: &[f64], a: &[f64]) -> DMatrix<f64> {
    let p = model.regressor_parameters().unwrap().len();
    let mut y = DMatrix::zeros(model.dof(), p);
    model.evaluator().regressor(q, qd, v, a, &mut y).unwrap();
    y
}

#[test]
fn slotine_li_on_the_nominal_motion_is_the_models_inverse_dynamics() {
    // q = q_n, qd = qd_n: e = 0, v = qd, a = qdd_n, s = 0 and
    // u = Y theta = M qdd_n + C qd qd + g = M qdd_n + h(q, qd)
    let model = Arm3::approximate();
    let block = SlotineLi::new(Box::new(model.clone()), vec![6.0], vec![500.0], vec![1.0]);
    let mut p = Probe::new(block, &signals(3, true), T).unwrap();
    let ports: Vec<_> = p
        .ports()
        .iter()
        .map(|o| (o.name.clone(), o.signal, o.feedthrough))
        .collect();
    assert_eq!(
        ports,
        [
            ("u".to_string(), Some(Signal::new(3, Kind::Force)), true),
            ("s".to_string(), Some(Signal::new(3, Kind::Velocity)), true),
            (
                "theta".to_string(),
                Some(Signal::new(3, Kind::Scalar)),
                false
            ),
        ]
    );
    let y = p.step(&[&Q, &QD, &Q, &QD, &QDDN]).unwrap();
    let (m, h) = terms(&model, &Q, &QD);
    for i in 0..3 {
        let want: f64 = (0..3).map(|j| m[(i, j)] * QDDN[j]).sum::<f64>() + h[i];
        assert!(close(y[0][i], want), "u[{i}]: {} vs {want}", y[0][i]);
        assert_eq!(y[1][i], 0.0);
    }
    assert_eq!(y[2], [60.0, 15.0, 25.0]);
}

#[test]
fn slotine_li_adapts_by_its_law_with_projection_dead_zone_and_reset() {
    let model = Arm3::approximate();
    let (lambda, kd, gamma) = ([6.0, 5.0, 4.0], [300.0, 200.0, 100.0], [2.0, 3.0, 4.0]);
    let make = || {
        SlotineLi::new(
            Box::new(model.clone()),
            lambda.to_vec(),
            kd.to_vec(),
            gamma.to_vec(),
        )
    };
    let v: Vec<f64> = (0..3)
        .map(|i| QDN[i] - lambda[i] * (Q[i] - QN[i]))
        .collect();
    let a: Vec<f64> = (0..3)
        .map(|i| QDDN[i] - lambda[i] * (QD[i] - QDN[i]))
        .collect();
    let s: Vec<f64> = (0..3).map(|i| QD[i] - v[i]).collect();
    let yr = regressor(&model, &Q, &QD, &v, &a);
    let theta0 = [60.0, 15.0, 25.0];
    let inputs: [&[f64]; 5] = [&Q, &QD, &QN, &QDN, &QDDN];
    let mut p = Probe::new(make(), &signals(3, true), T).unwrap();
    let first = p.step(&inputs).unwrap();
    for i in 0..3 {
        let want: f64 = (0..3).map(|j| yr[(i, j)] * theta0[j]).sum::<f64>() - kd[i] * s[i];
        assert!(
            close(first[0][i], want),
            "u[{i}]: {} vs {want}",
            first[0][i]
        );
        assert!(close(first[1][i], s[i]), "s[{i}]");
    }
    let next = p.step(&inputs).unwrap();
    let stepped: Vec<f64> = (0..3)
        .map(|j| theta0[j] - T * gamma[j] * (0..3).map(|i| yr[(i, j)] * s[i]).sum::<f64>())
        .collect();
    for j in 0..3 {
        assert!(
            close(next[2][j], stepped[j]),
            "theta[{j}]: {} vs {}",
            next[2][j],
            stepped[j]
        );
        assert_ne!(next[2][j], theta0[j]);
    }
    p.reset();
    assert_eq!(p.step(&inputs).unwrap()[2], theta0);
    // projection onto [lower, upper]: each estimate clamped
    let mut b = make();
    b.lower = stepped
        .iter()
        .zip(&theta0)
        .map(|(s, t)| s.max(*t) - 1e-9)
        .collect::<Vec<_>>();
    b.lower = b
        .lower
        .iter()
        .zip(&theta0)
        .map(|(l, t)| l.min(*t))
        .collect();
    b.upper = stepped
        .iter()
        .zip(&theta0)
        .map(|(s, t)| s.min(*t) + 1e-9)
        .collect::<Vec<_>>();
    b.upper = b
        .upper
        .iter()
        .zip(&theta0)
        .map(|(u, t)| u.max(*t))
        .collect();
    let (lo, hi) = (b.lower.clone(), b.upper.clone());
    let mut p = Probe::new(b, &signals(3, true), T).unwrap();
    p.step(&inputs).unwrap();
    let clamped = p.step(&inputs).unwrap().remove(2);
    for j in 0..3 {
        assert_eq!(clamped[j], stepped[j].clamp(lo[j], hi[j]), "theta[{j}]");
    }
    // the dead zone: |s| at or below it freezes the estimates
    let norm = s.iter().map(|x| x * x).sum::<f64>().sqrt();
    for (dead_zone, frozen) in [(norm, true), (norm * 0.999, false)] {
        let mut b = make();
        b.dead_zone = dead_zone;
        let mut p = Probe::new(b, &signals(3, true), T).unwrap();
        p.step(&inputs).unwrap();
        let theta = p.step(&inputs).unwrap().remove(2);
        assert_eq!(theta == theta0, frozen, "dead zone {dead_zone}");
    }
    // adaptive: false keeps the model's parameters
    let mut b = make();
    b.adaptive = false;
    let mut p = Probe::new(b, &signals(3, true), T).unwrap();
    for _ in 0..3 {
        assert_eq!(p.step(&inputs).unwrap()[2], theta0);
    }
}
