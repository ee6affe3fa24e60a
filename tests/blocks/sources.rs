//! Tests of `src/blocks/sources`: each source driven alone; derivatives are
//! checked against closed forms and against central differences of the
//! block's own `q` (a check of the analytic jets, not how they are made).

use approx::assert_relative_eq;
use fpiac::blocks::{Constant, Ramp, Sine, TanhSine};
use fpiac::engine::{Block, Kind, Probe, Setup, Signal};

fn at<B: Block + Clone>(b: &B, t: f64) -> Vec<Vec<f64>> {
    // a probe with dt = t reaches time t after one update
    let dt = if t > 0.0 { t } else { 1.0 };
    let mut p = Probe::new(b.clone(), &[], dt).unwrap();
    if t > 0.0 {
        p.update(&[]).unwrap();
    }
    p.output(&[]).unwrap()
}

#[test]
fn constant_ramp_and_sine_closed_forms() {
    let c = at(&Constant::new(vec![1.5, -2.0]), 3.0);
    assert_eq!(
        c,
        vec![vec![1.5, -2.0], vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]]
    );
    let r = at(&Ramp::new(vec![1.0, 0.0], vec![0.0, -0.3]), 2.5);
    assert_eq!(
        r,
        vec![vec![2.5, -0.3], vec![1.0, 0.0], vec![0.0; 2], vec![0.0; 2]]
    );
    let mut s = Sine::new(vec![0.5], vec![1.3]);
    s.phase = vec![0.2];
    s.offset = vec![1.0];
    let t = 0.7;
    let y = at(&s, t);
    let a = 1.3 * t + 0.2;
    assert_relative_eq!(y[0][0], 1.0 + 0.5 * a.sin(), max_relative = 1e-15);
    assert_relative_eq!(y[1][0], 0.5 * 1.3 * a.cos(), max_relative = 1e-15);
    assert_relative_eq!(y[2][0], -0.5 * 1.69 * a.sin(), max_relative = 1e-14);
    assert_relative_eq!(
        y[3][0],
        -0.5 * 1.3f64.powi(3) * a.cos(),
        max_relative = 1e-14
    );
}

#[test]
fn source_ports_have_shifted_kinds() {
    let p = Probe::new(Constant::new(vec![0.0]), &[], 0.1).unwrap();
    let kinds: Vec<Kind> = p.ports().iter().map(|o| o.signal.unwrap().kind).collect();
    assert_eq!(
        kinds,
        [
            Kind::Position,
            Kind::Velocity,
            Kind::Acceleration,
            Kind::Jerk
        ]
    );
    assert!(p.ports().iter().all(|o| !o.feedthrough));
    assert_eq!(p.ports()[0].signal, Some(Signal::new(1, Kind::Position)));
}

fn paper_tanh_sine() -> TanhSine {
    TanhSine::new(3.0, 0.5, 2.0, 2.0, 2.5)
}

#[test]
fn tanh_sine_value_is_eq_18() {
    let b = paper_tanh_sine();
    for t in [0.0, 0.4, 1.7, 5.0] {
        let q = (t / 3.0f64).tanh() * 0.5 * (2.0 * (2.0 * t).sin()).tanh() + 2.5;
        assert_relative_eq!(b.jet(t)[0], q, max_relative = 1e-15);
    }
    // at t = 0: q'' = 2 f' g' = 2 (1/T) (A_o A_i Omega) = 4/3, the rest 0
    assert_eq!(b.jet(0.0), [2.5, 0.0, 4.0 / 3.0, 0.0]);
}

#[test]
fn tanh_sine_derivatives_are_exact_to_order_3() {
    let b = paper_tanh_sine();
    let h = 1e-4;
    for t in [0.3, 1.1, 2.9, 6.4] {
        let j = b.jet(t);
        let (ahead, behind) = (b.jet(t + h), b.jet(t - h));
        for order in 1..4 {
            // central difference of the (order-1)-th derivative
            let d = (ahead[order - 1] - behind[order - 1]) / (2.0 * h);
            assert_relative_eq!(j[order], d, epsilon = 1e-6, max_relative = 1e-6);
        }
    }
}

#[test]
fn bad_source_parameters() {
    let mut s = Sine::new(vec![1.0, 2.0], vec![1.0]);
    s.offset = vec![f64::NAN, 0.0];
    let p: Vec<String> = s
        .check_parameters()
        .into_iter()
        .map(|p| format!("{}: {}", p.param, p.message))
        .collect();
    assert_eq!(
        p,
        [
            "omega: has 1 component but `amplitude` has 2",
            "offset: must be finite, got NaN"
        ]
    );
    let mut t = paper_tanh_sine();
    t.t_rise = 0.0;
    assert_eq!(t.check_parameters()[0].message, "must be positive, got 0");
}

#[test]
fn tanh_sine_outputs_are_its_jet_bit_for_bit() {
    // the block derives 1/T, A_i Omega, ... once in prepare; its outputs
    // must be exactly what `jet` computes on the fly
    let b = TanhSine::new(1.7, 0.3, 1.3, 3.1, -0.2);
    let mut p = Probe::new(b.clone(), &[], 0.01).unwrap();
    for k in 0..500 {
        let t = p.cycle().t;
        let y = p.step(&[]).unwrap();
        let want = b.jet(t);
        for (j, w) in want.iter().enumerate() {
            assert_eq!(y[j][0].to_bits(), w.to_bits(), "cycle {k}, derivative {j}");
        }
    }
}

#[test]
fn tanh_sine_equality_is_its_parameters() {
    // the constants derived in prepare are a cache, not part of the value
    let b = TanhSine::new(3.0, 0.5, 2.0, 2.0, 2.5);
    let mut prepared = b.clone();
    prepared
        .prepare(&Setup {
            dt: 0.001,
            inputs: &[],
        })
        .unwrap();
    assert_eq!(prepared, b);
    let same: TanhSine =
        ron::from_str("(t_rise: 3.0, a_o: 0.5, a_i: 2.0, omega: 2.0, shift: 2.5)").unwrap();
    assert_eq!(b, same);
    assert_ne!(b, TanhSine::new(3.0, 0.5, 2.0, 2.0, 2.6));
}
