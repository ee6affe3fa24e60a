//! Tests of `src/blocks/kinematic`.

use approx::assert_relative_eq;
use fpiac::blocks::{Base, Kinematic};
use fpiac::engine::{Block, Kind, ParamProblem, Probe, Signal};
use proptest::prelude::*;

/// A probe for `block` with `n` components per input, each input of the
/// kind its port declares.
fn probe(block: Kinematic, n: usize, dt: f64) -> Probe<Kinematic> {
    let signals: Vec<Signal> = block
        .inputs()
        .iter()
        .map(|p| Signal::new(n, p.kind.unwrap()))
        .collect();
    Probe::new(block, &signals, dt).unwrap()
}

fn names(block: &Kinematic) -> Vec<String> {
    block.inputs().into_iter().map(|p| p.name).collect()
}

#[test]
fn ports_are_only_those_the_law_reads() {
    let b = Kinematic::eq9a(4.0);
    assert_eq!(names(&b), ["nominal_qd", "nominal_qdd", "qd"]);
    let b = Kinematic::eq9b(6.0);
    assert_eq!(
        names(&b),
        ["nominal_q", "nominal_qd", "nominal_qdd", "q", "qd"]
    );
    let b = Kinematic::eq16(12.0, 4.0);
    assert_eq!(
        names(&b),
        [
            "nominal_q",
            "nominal_qd",
            "nominal_qdd",
            "nominal_qddd",
            "q",
            "qd",
            "qdd"
        ]
    );
    let b = Kinematic::new(vec![1.0], Base::Error);
    assert_eq!(names(&b), ["nominal_q", "nominal_qd", "q"]);
    let kinds: Vec<Kind> = Kinematic::eq16(12.0, 4.0)
        .inputs()
        .iter()
        .map(|p| p.kind.unwrap())
        .collect();
    use Kind::*;
    assert_eq!(
        kinds,
        [
            Position,
            Velocity,
            Acceleration,
            Jerk,
            Position,
            Velocity,
            Acceleration
        ]
    );
    assert!(b.inputs().iter().all(|p| p.dim.is_none()));
}

#[test]
fn output_is_the_prescribed_derivative() {
    let p = probe(Kinematic::eq9b(6.0), 3, 1e-3);
    assert_eq!(p.ports().len(), 1);
    assert_eq!(p.ports()[0].name, "desired");
    assert_eq!(
        p.ports()[0].signal,
        Some(Signal::new(3, Kind::Acceleration))
    );
    assert!(p.ports()[0].feedthrough);
    let p = probe(Kinematic::eq16(12.0, 4.0), 1, 1e-3);
    assert_eq!(p.ports()[0].signal, Some(Signal::new(1, Kind::Jerk)));
    let p = probe(Kinematic::new(vec![2.0], Base::Error), 2, 1e-3);
    assert_eq!(p.ports()[0].signal, Some(Signal::new(2, Kind::Velocity)));
    // the dimension comes from the first known input
    let b = Kinematic::eq9a(4.0);
    let out = b
        .outputs(&[None, Some(Signal::new(2, Kind::Acceleration)), None])
        .unwrap();
    assert_eq!(out[0].signal, Some(Signal::new(2, Kind::Acceleration)));
    assert_eq!(b.outputs(&[None, None, None]).unwrap()[0].signal, None);
}

#[test]
fn dimension_mismatch_names_the_port() {
    let b = Kinematic::eq9a(4.0);
    let e = b
        .outputs(&[
            Some(Signal::new(2, Kind::Velocity)),
            Some(Signal::new(2, Kind::Acceleration)),
            Some(Signal::new(3, Kind::Velocity)),
        ])
        .unwrap_err();
    assert_eq!(e.port, "qd");
    assert_eq!(
        e.message,
        "has dimension 3 but `nominal_qd` has 2: all inputs of a kinematic block have one dimension"
    );
}

#[test]
fn coefficients_expand_the_product() {
    assert_eq!(Kinematic::eq9a(4.0).coefficients(), vec![4.0]);
    assert_eq!(Kinematic::eq9b(2.0).coefficients(), vec![8.0, 12.0, 6.0]);
    let (l, big) = (12.0, 4.0);
    assert_eq!(
        Kinematic::eq16(l, big).coefficients(),
        vec![
            l * l * l * big,
            l * l * l + 3.0 * l * l * big,
            3.0 * l * l + 3.0 * l * big,
            3.0 * l + big
        ]
    );
    // (s + 1)(s + 2) = s^2 + 3 s + 2
    assert_eq!(
        Kinematic::new(vec![1.0, 2.0], Base::Error).coefficients(),
        vec![2.0, 3.0]
    );
    assert_eq!(Kinematic::eq9b(2.0).order(), 2);
    assert_eq!(Kinematic::eq16(1.0, 2.0).order(), 3);
}

#[test]
fn parameter_problems() {
    assert_eq!(Kinematic::eq16(12.0, 4.0).check_parameters(), vec![]);
    assert_eq!(
        Kinematic::new(vec![], Base::Derivative).check_parameters(),
        vec![ParamProblem::new("poles", "must have at least one pole")]
    );
    assert_eq!(
        Kinematic::new(vec![4.0, -1.0], Base::Error).check_parameters(),
        vec![ParamProblem::new(
            "poles",
            "poles must be positive for a decaying error, got -1"
        )]
    );
    assert_eq!(
        Kinematic::new(vec![0.0], Base::Derivative).check_parameters(),
        vec![ParamProblem::new(
            "poles",
            "poles must be positive for a decaying error, got 0"
        )]
    );
    assert_eq!(
        Kinematic::new(vec![f64::NAN], Base::Derivative).check_parameters(),
        vec![ParamProblem::new("poles", "must be finite, got NaN")]
    );
    assert_eq!(
        Kinematic::new(vec![1.0; 3], Base::Derivative).check_parameters(),
        vec![ParamProblem::new(
            "poles",
            "the prescribed derivative order r = b + m must be 1, 2 or 3, got 4 (base Derivative \
             has b = 1, with m = 3 poles)"
        )]
    );
    assert_eq!(
        Kinematic::new(vec![1.0], Base::Integral).check_parameters(),
        vec![ParamProblem::new(
            "poles",
            "the prescribed derivative order r = b + m must be 1, 2 or 3, got 0 (base Integral \
             has b = -1, with m = 1 poles)"
        )]
    );
    // declaring the ports of an invalid block does not panic
    assert!(Kinematic::new(vec![1.0], Base::Integral).inputs().len() == 1);
    assert_eq!(
        Kinematic::new(vec![1.0; 5], Base::Derivative)
            .inputs()
            .len(),
        11 // r = 6: nominal 1..=6, measured 1..6
    );
}

#[test]
fn serde_names() {
    let b: Kinematic = ron::from_str("(poles: [6.0, 6.0, 6.0], base: Integral)").unwrap();
    assert_eq!(b.base, Base::Integral);
    let b: Kinematic = ron::from_str("(poles: [4.0], base: Derivative)").unwrap();
    assert_eq!(b.base, Base::Derivative);
    let b: Kinematic = ron::from_str("(poles: [4.0], base: Error)").unwrap();
    assert_eq!(b.base, Base::Error);
    assert!(ron::from_str::<Kinematic>("(poles: [4.0], base: Error, gain: 1)").is_err());
    let b: Box<dyn Block> =
        ron::from_str("{\"Kinematic\": (poles: [4.0], base: Derivative)}").unwrap();
    assert_eq!(b.inputs().len(), 3);
}

#[test]
fn eq9a_by_hand() {
    // qdd_des = qdd_N + L1 (qd_N - qd)
    let mut p = probe(Kinematic::eq9a(4.0), 2, 1e-3);
    let y = p
        .step(&[&[1.0, -2.0], &[0.5, 0.25], &[0.75, -1.0]])
        .unwrap();
    assert_eq!(y[0], vec![0.5 + 4.0 * 0.25, 0.25 - 4.0 * 1.0]);
    // no state: the same inputs give the same output later
    let y = p
        .step(&[&[1.0, -2.0], &[0.5, 0.25], &[0.75, -1.0]])
        .unwrap();
    assert_eq!(y[0], vec![1.5, -3.75]);
    assert!(p.block.e_int.is_empty());
}

#[test]
fn eq9b_by_hand_with_integral_accumulation() {
    // qdd_des = qdd_N + 3 L e' + 3 L^2 e + L^3 e_int, L = 2, dt = 0.5
    let mut p = probe(Kinematic::eq9b(2.0), 1, 0.5);
    // inputs: nominal_q, nominal_qd, nominal_qdd, q, qd
    let u = |qn: f64, q: f64| [vec![qn], vec![1.0], vec![0.1], vec![q], vec![0.75]];
    let step = |p: &mut Probe<Kinematic>, qn: f64, q: f64| {
        let u = u(qn, q);
        let r: Vec<&[f64]> = u.iter().map(|v| v.as_slice()).collect();
        p.step(&r).unwrap()[0][0]
    };
    // e' = 0.25 throughout; e(0) = 1, e(1) = 2, e(2) = -0.5
    // k = 0: e_int = 0
    assert_relative_eq!(step(&mut p, 3.0, 2.0), 0.1 + 6.0 * 0.25 + 12.0 * 1.0);
    assert_relative_eq!(p.block.e_int[0], 0.5);
    // k = 1: e_int = 0.5 * 1 = 0.5
    assert_relative_eq!(step(&mut p, 2.0, 0.0), 0.1 + 1.5 + 12.0 * 2.0 + 8.0 * 0.5);
    // k = 2: e_int = 0.5 * (1 + 2) = 1.5
    assert_relative_eq!(step(&mut p, 0.0, 0.5), 0.1 + 1.5 + 12.0 * -0.5 + 8.0 * 1.5);
    assert_relative_eq!(p.block.e_int[0], 1.25);
    // output does not change the state; reset clears it
    let uu = u(0.0, 0.0);
    let r: Vec<&[f64]> = uu.iter().map(|v| v.as_slice()).collect();
    p.output(&r).unwrap();
    p.output(&r).unwrap();
    assert_relative_eq!(p.block.e_int[0], 1.25);
    p.reset();
    assert_eq!(p.block.e_int, vec![0.0]);
    assert_relative_eq!(step(&mut p, 3.0, 2.0), 0.1 + 1.5 + 12.0);
}

#[test]
fn eq16_by_hand() {
    // qddd_des = qddd_N + (3l + L) e'' + (3l^2 + 3lL) e' + (l^3 + 3l^2 L) e + l^3 L e_int
    let (l, big, dt) = (12.0, 4.0, 1e-3);
    let mut p = probe(Kinematic::eq16(l, big), 1, dt);
    // nominal_q, nominal_qd, nominal_qdd, nominal_qddd, q, qd, qdd
    let (qn, qdn, qddn, qdddn) = (2.5, 0.3, -0.2, 1.5);
    let (q, qd, qdd) = (2.4, 0.1, 0.3);
    let (e, ed, edd) = (qn - q, qdn - qd, qddn - qdd);
    let inputs: [&[f64]; 7] = [&[qn], &[qdn], &[qddn], &[qdddn], &[q], &[qd], &[qdd]];
    let expected = |e_int: f64| {
        qdddn
            + (3.0 * l + big) * edd
            + (3.0 * l * l + 3.0 * l * big) * ed
            + (l * l * l + 3.0 * l * l * big) * e
            + l * l * l * big * e_int
    };
    assert_relative_eq!(
        p.step(&inputs).unwrap()[0][0],
        expected(0.0),
        max_relative = 1e-14
    );
    assert_relative_eq!(
        p.step(&inputs).unwrap()[0][0],
        expected(dt * e),
        max_relative = 1e-14
    );
    assert_relative_eq!(
        p.step(&inputs).unwrap()[0][0],
        expected(2.0 * dt * e),
        max_relative = 1e-14
    );
}

#[test]
fn integral_accumulates_per_component() {
    let mut p = probe(Kinematic::new(vec![1.0, 1.0], Base::Integral), 2, 0.1);
    // r = 1: inputs nominal_q, nominal_qd, q
    for _ in 0..10 {
        p.step(&[&[1.0, -1.0], &[0.0, 0.0], &[0.0, 1.0]]).unwrap();
    }
    assert_relative_eq!(p.block.e_int[0], 1.0, epsilon = 1e-12);
    assert_relative_eq!(p.block.e_int[1], -2.0, epsilon = 1e-12);
    // qd_des = qd_N + 2 e + e_int
    let y = p.output(&[&[1.0, -1.0], &[0.0, 0.0], &[0.0, 1.0]]).unwrap();
    assert_relative_eq!(y[0][0], 2.0 + 1.0, epsilon = 1e-12);
    assert_relative_eq!(y[0][1], -4.0 - 2.0, epsilon = 1e-12);
}

/// The nominal trajectory of the property tests and its derivatives
/// `0..=3` at `t`: a sine, so that nothing depends on it being simple.
fn nominal(t: f64, a: f64, w: f64) -> [f64; 4] {
    let (s, c) = (w * t).sin_cos();
    [a * s, a * w * c, -a * w * w * s, -a * w * w * w * c]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The prescription is satisfied by the solutions of the characteristic
    /// equation. Base `Error`, poles `[p1, p2]`: the block prescribes
    /// `qdd_des = qdd_N + (p1 + p2) e' + p1 p2 e`. An error that solves
    /// `e'' + (p1 + p2) e' + p1 p2 e = 0`, i.e. `e = A exp(-p1 t) +
    /// B exp(-p2 t)`, has `qdd = qdd_N - e'' = qdd_N + (p1 + p2) e' + p1 p2 e`:
    /// so if the measured motion `q = q_N - e` is fed in with its exact
    /// derivatives, `desired` must equal its second derivative `qdd` at
    /// every time (no discretisation is involved for this base).
    #[test]
    fn error_base_is_satisfied_by_the_decaying_modes(
        p1 in 0.1..20.0f64, p2 in 0.1..20.0f64,
        ca in -1.0..1.0f64, cb in -1.0..1.0f64,
        amp in -2.0..2.0f64, w in 0.1..5.0f64, t in 0.0..3.0f64,
    ) {
        let e = |j: i32| ca * (-p1).powi(j) * (-p1 * t).exp() + cb * (-p2).powi(j) * (-p2 * t).exp();
        let n = nominal(t, amp, w);
        let (q, qd, qdd) = (n[0] - e(0), n[1] - e(1), n[2] - e(2));
        let mut pr = probe(Kinematic::new(vec![p1, p2], Base::Error), 1, 1e-3);
        // inputs: nominal_q, nominal_qd, nominal_qdd, q, qd
        let y = pr.output(&[&[n[0]], &[n[1]], &[n[2]], &[q], &[qd]]).unwrap()[0][0];
        let scale = 1.0 + n[2].abs() + (p1 + p2) * e(1).abs() + p1 * p2 * e(0).abs();
        prop_assert!((y - qdd).abs() <= 1e-12 * scale, "desired {y}, qdd {qdd}");
    }

    /// The same in the continuous limit for base `Integral` with three poles
    /// (order r = 2), where the block integrates e with a left Riemann sum.
    /// Take e_int = sum_i C_i exp(-p_i t) with sum_i C_i = 0 (so e_int(0) = 0,
    /// matching the block's initial state): it solves the prescribed
    /// dynamics, so with q = q_N - e fed in exactly, `desired` should be
    /// qdd = qdd_N - e''. The discrete e_int differs from the integral by at
    /// most t dt/2 max|e'| (left Riemann sum), and `desired` by c_0 times
    /// that; the test asserts this bound along a run of T = 1 s.
    #[test]
    fn integral_base_is_satisfied_in_the_continuous_limit(
        p in prop::array::uniform3(0.5..5.0f64),
        c in prop::array::uniform2(-1.0..1.0f64),
        amp in -2.0..2.0f64, w in 0.1..5.0f64,
    ) {
        let cs = [c[0], c[1], -c[0] - c[1]];
        // derivative j of e_int (j = 1 is e)
        let ei = |j: i32, t: f64| (0..3).map(|i| cs[i] * (-p[i]).powi(j) * (-p[i] * t).exp()).sum::<f64>();
        let (dt, steps) = (1e-3, 1000);
        let block = Kinematic::new(p.to_vec(), Base::Integral);
        let c0 = block.coefficients()[0];
        let max_de: f64 = (0..3).map(|i| cs[i].abs() * p[i] * p[i]).sum();
        let mut pr = probe(block, 1, dt);
        for k in 0..steps {
            let t = k as f64 * dt;
            let n = nominal(t, amp, w);
            let (q, qd, qdd) = (n[0] - ei(1, t), n[1] - ei(2, t), n[2] - ei(3, t));
            let y = pr.step(&[&[n[0]], &[n[1]], &[n[2]], &[q], &[qd]]).unwrap()[0][0];
            let bound = c0 * t * dt / 2.0 * max_de + 1e-10;
            prop_assert!((y - qdd).abs() <= bound, "t = {t}: desired {y}, qdd {qdd}, bound {bound}");
        }
    }
}
