//! Tests of `src/blocks/measurement`: noise, chain filter, backward
//! difference, each driven alone.

use approx::assert_relative_eq;
use fpiac::blocks::{BackwardDifference, ChainFilter, GaussianNoise};
use fpiac::engine::{Block, Kind, Probe, Signal};
use fpiac::rng::GaussianRng;

fn pos(n: usize) -> Signal {
    Signal::new(n, Kind::Position)
}

#[test]
fn noise_is_seeded_and_zero_sigma_passes_through() {
    let mut a = Probe::new(GaussianNoise::new(0.1, 3), &[pos(2)], 1e-3).unwrap();
    let mut rng = GaussianRng::new(3);
    for _ in 0..5 {
        let y = a.step(&[&[1.0, 2.0]]).unwrap();
        assert_eq!(
            y[0],
            vec![1.0 + 0.1 * rng.normal(), 2.0 + 0.1 * rng.normal()]
        );
    }
    a.reset();
    let mut rng = GaussianRng::new(3);
    assert_eq!(a.output(&[&[0.0, 0.0]]).unwrap()[0][0], 0.1 * rng.normal());
    let mut z = Probe::new(GaussianNoise::new(0.0, 3), &[pos(1)], 1e-3).unwrap();
    for u in [0.1, -3.7, 1e300] {
        assert_eq!(z.step(&[&[u]]).unwrap()[0][0].to_bits(), u.to_bits());
    }
    let e = GaussianNoise::new(-1.0, 1).check_parameters();
    assert_eq!(
        e[0].message,
        "a standard deviation cannot be negative, got -1"
    );
}

#[test]
fn output_does_not_change_the_state() {
    // calling output twice in a cycle gives the same noise
    let mut a = Probe::new(GaussianNoise::new(1.0, 9), &[pos(1)], 1e-3).unwrap();
    let y1 = a.output(&[&[0.0]]).unwrap();
    let y2 = a.output(&[&[0.0]]).unwrap();
    assert_eq!(y1, y2);
}

#[test]
fn filter_first_steps_by_hand() {
    // order 2, lambda = 10, dt = 0.01: C(2,0) l^2 = 100, C(2,1) l = 20
    let mut f = Probe::new(ChainFilter::new(2, 10.0, vec![1.0]), &[pos(1)], 0.01).unwrap();
    assert_eq!(f.block.z, vec![1.0, 0.0]);
    let y = f.step(&[&[2.0]]).unwrap();
    // z+ = [1 + 0.01*0, 0 + 0.01*(100*2 - 100*1 - 20*0)] = [1, 1]
    assert_eq!(y, vec![vec![1.0], vec![1.0]]);
    assert_eq!(f.block.z, vec![1.0, 1.0]);
    let y = f.step(&[&[2.0]]).unwrap();
    // z+ = [1 + 0.01*1, 1 + 0.01*(200 - 100 - 20)] = [1.01, 1.8]
    assert_relative_eq!(y[0][0], 1.01, max_relative = 1e-15);
    assert_relative_eq!(y[1][0], 1.8, max_relative = 1e-15);
    let kinds: Vec<Kind> = f.ports().iter().map(|p| p.signal.unwrap().kind).collect();
    assert_eq!(kinds, [Kind::Position, Kind::Velocity]);
}

#[test]
fn filter_step_response_approaches_the_continuous_one() {
    // (lambda + d/dt)^3 q = lambda^3 u with u = 1 from q = 0:
    // q(t) = 1 - e^{-lt} (1 + lt + (lt)^2/2); Euler error O(dt)
    let (l, dt) = (20.0, 1e-4);
    let mut f = Probe::new(ChainFilter::new(3, l, vec![0.0]), &[pos(1)], dt).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..5000 {
        let y = f.step(&[&[1.0]]).unwrap();
        let t = (k + 1) as f64 * dt;
        let x = l * t;
        let exact = 1.0 - (-x).exp() * (1.0 + x + x * x / 2.0);
        worst = worst.max((y[0][0] - exact).abs());
    }
    assert!(worst < 5e-3, "largest deviation {worst}");
}

#[test]
fn filter_is_a_finite_impulse_response_at_lambda_dt_one() {
    // lambda*dt = 1: the update matrix is nilpotent, so from any state a
    // constant input is reproduced exactly after n cycles.
    for n in 1..=4 {
        let mut f = Probe::new(ChainFilter::new(n, 1000.0, vec![0.3]), &[pos(1)], 1e-3).unwrap();
        f.block
            .z
            .iter_mut()
            .enumerate()
            .for_each(|(j, z)| *z = 7.0 - j as f64);
        for _ in 0..n {
            f.step(&[&[2.5]]).unwrap();
        }
        let mut expect = vec![0.0; n];
        expect[0] = 2.5;
        // z_j is of the order of lambda^j: compare at that scale
        for (j, (z, e)) in f.block.z.iter().zip(&expect).enumerate() {
            assert_relative_eq!(*z, *e, epsilon = 1e-13 * 1000f64.powi(j as i32 + 1));
        }
    }
}

#[test]
fn filter_parameter_problems() {
    let p = ChainFilter::new(0, -1.0, vec![]).check_parameters();
    let m: Vec<String> = p
        .iter()
        .map(|p| format!("{}: {}", p.param, p.message))
        .collect();
    assert_eq!(
        m,
        [
            "order: must be from 1 to 16 (the paper uses 3 for the arm, 4 for the springs), got 0",
            "lambda: must be positive (a non-positive cut-off makes the filter unstable), got -1",
        ]
    );
    // an empty `initial` is allowed (the first input), a non-finite one not
    let p = ChainFilter::new(2, 1.0, vec![f64::NAN]).check_parameters();
    assert_eq!(p[0].message, "must be finite, got NaN");
}

#[test]
fn filter_without_initial_starts_from_its_first_input() {
    // no `initial`: the dimension comes from the wire, q(0) = u(0), and the
    // run is the one of a filter given `initial: u(0)`
    let inputs: Vec<[f64; 2]> = (0..50)
        .map(|k| [2.0 + (k as f64 * 0.1).sin(), -1.0 + 0.01 * k as f64])
        .collect();
    let mut free = Probe::new(ChainFilter::new(3, 50.0, vec![]), &[pos(2)], 1e-3).unwrap();
    let mut given = Probe::new(
        ChainFilter::new(3, 50.0, inputs[0].to_vec()),
        &[pos(2)],
        1e-3,
    )
    .unwrap();
    for round in 0..2 {
        for (k, u) in inputs.iter().enumerate() {
            let (a, b) = (free.step(&[u]).unwrap(), given.step(&[u]).unwrap());
            assert_eq!(a, b, "round {round}, cycle {k}");
            if k == 0 {
                assert_eq!(a[0], u.to_vec());
                assert_eq!(a[1], vec![0.0, 0.0]);
            }
        }
        // a reset starts from the first input again
        free.block.reset();
        given.block.reset();
    }
    let dims: Vec<usize> = free.ports().iter().map(|p| p.signal.unwrap().dim).collect();
    assert_eq!(dims, [2, 2, 2]);
}

#[test]
fn backward_difference_by_hand() {
    let mut d = Probe::new(
        BackwardDifference::default(),
        &[Signal::new(1, Kind::Acceleration)],
        0.5,
    )
    .unwrap();
    assert_eq!(d.ports()[0].signal, Some(Signal::new(1, Kind::Jerk)));
    assert_eq!(d.step(&[&[3.0]]).unwrap()[0], vec![0.0]);
    assert_eq!(d.step(&[&[4.0]]).unwrap()[0], vec![2.0]);
    assert_eq!(d.step(&[&[3.0]]).unwrap()[0], vec![-2.0]);
    d.reset();
    assert_eq!(d.output(&[&[9.0]]).unwrap()[0], vec![0.0]);
    let e = Probe::new(
        BackwardDifference::default(),
        &[Signal::new(1, Kind::Jerk)],
        0.5,
    )
    .unwrap_err()
    .to_string();
    assert_eq!(e, "input `u`: a jerk signal has no named derivative");
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// For positive `lambda` (with the Euler step inside its stability
        /// region, `0 < lambda*dt < 2`; all the paper's settings have
        /// `lambda*dt <= 1`) the filter's response to a constant input stays
        /// bounded and settles on `[u, 0, ..., 0]`.
        #[test]
        fn filter_is_stable_for_positive_lambda(
            order in 1usize..=6,
            lambda in 1.0f64..2000.0,
            step in 0.05f64..1.5,
            q0 in -10.0f64..10.0,
            u in -10.0f64..10.0,
        ) {
            let dt = step / lambda;
            let mut f = Probe::new(ChainFilter::new(order, lambda, vec![q0]), &[pos(1)], dt).unwrap();
            // the error decays like k^(n-1) |1 - lambda dt|^k
            let r = (1.0 - step).abs();
            let cycles = ((40.0 + 10.0 * order as f64) / -r.ln().min(-1e-3)).ceil() as usize;
            let scale = 1.0 + q0.abs() + u.abs();
            for _ in 0..cycles.min(200_000) {
                let y = f.step(&[&[u]]).unwrap();
                prop_assert!(y[0][0].abs() < 1e6 * scale, "bounded");
            }
            prop_assert!((f.block.z[0] - u).abs() < 1e-6 * scale, "z0 = {} for u = {u}", f.block.z[0]);
            for (j, z) in f.block.z.iter().enumerate().skip(1) {
                prop_assert!(z.abs() < 1e-6 * scale * lambda.powi(j as i32), "z{j} = {z}");
            }
        }
    }
}
