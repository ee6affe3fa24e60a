//! The blocks' fast paths (fixed sizes, scalar signals, diagonal mass
//! matrices, the chain filter's reuse of its output step) give exactly the
//! values of the general code.

use fpiac::blocks::{AbstractRotation, ChainFilter, InverseDynamics, Kinematic, Plant, Sum};
use fpiac::engine::{Block, Kind, Probe, Signal};
use fpiac::linalg::{solve_diagonal, solve_in_place};
use fpiac::models::{CoupledSprings, DomainError, Model};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

const DT: f64 = 1e-3;

/// The coupled springs, but not declaring their mass matrix diagonal: the
/// blocks take the general elimination path.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct DenseSprings(CoupledSprings);

#[typetag::serde]
impl Model for DenseSprings {
    fn dof(&self) -> usize {
        2
    }
    fn check_parameters(&self) -> Vec<fpiac::engine::ParamProblem> {
        self.0.check_parameters()
    }
    fn mass_matrix(&self, q: &[f64], m: &mut DMatrix<f64>) -> Result<(), DomainError> {
        self.0.mass_matrix(q, m)
    }
    fn bias(&self, q: &[f64], qd: &[f64], h: &mut [f64]) -> Result<(), DomainError> {
        self.0.bias(q, qd, h)
    }
    fn reference_state(&self) -> Vec<f64> {
        self.0.reference_state()
    }
}

/// A few states of the springs, compressed and stretched.
fn states() -> Vec<([f64; 2], [f64; 2], f64)> {
    vec![
        ([1.0, 2.5], [0.0, 0.0], 0.0),
        ([0.7, 1.4], [0.3, -1.2], 12.5),
        ([1.3, 3.1], [-2.0, 0.4], -7.25),
        ([0.05, 0.09], [10.0, -3.0], 1e3),
    ]
}

fn inverse(model: Box<dyn Model>) -> Probe<InverseDynamics> {
    let block = InverseDynamics::new(model, vec![0], vec![0]);
    let types = [
        Signal::new(2, Kind::Position),
        Signal::new(2, Kind::Velocity),
        Signal::new(1, Kind::Acceleration),
    ];
    Probe::new(block, &types, DT).unwrap()
}

#[test]
fn diagonal_inverse_dynamics_equals_elimination_bit_for_bit() {
    let mut diagonal = inverse(Box::new(CoupledSprings::approximate()));
    let mut dense = inverse(Box::new(DenseSprings(CoupledSprings::approximate())));
    for (q, qd, qdd) in states() {
        let u: [&[f64]; 3] = [&q, &qd, &[qdd]];
        let a = diagonal.output(&u).unwrap();
        let b = dense.output(&u).unwrap();
        assert_eq!(a, b, "q = {q:?}, qd = {qd:?}, qdd = {qdd}");
    }
}

#[test]
fn diagonal_plant_equals_elimination_bit_for_bit() {
    for (q, qd, u) in states() {
        let run = |model: Box<dyn Model>| {
            let plant = Plant::new(model, vec![0], q.to_vec(), qd.to_vec());
            let mut p = Probe::new(plant, &[Signal::new(1, Kind::Force)], DT).unwrap();
            let mut out = Vec::new();
            for _ in 0..3 {
                out.push(p.step(&[&[u]]).unwrap());
            }
            out
        };
        let a = run(Box::new(CoupledSprings::exact()));
        let b = run(Box::new(DenseSprings(CoupledSprings::exact())));
        assert_eq!(a, b, "q0 = {q:?}, qd0 = {qd:?}, u = {u}");
    }
}

#[test]
fn solve_diagonal_equals_solve_in_place_and_fails_alike() {
    let cases: [&[f64]; 4] = [
        &[2.0, 0.5],
        &[1e-3, 7.0, -3.0],
        &[1e300, 1e-300, 1.0, 3.0],
        &[1.0, 0.0, 2.0],
    ];
    for d in cases {
        let n = d.len();
        let a = DMatrix::from_fn(n, n, |r, c| if r == c { d[r] } else { 0.0 });
        let b: Vec<f64> = (0..n).map(|i| 1.5 - i as f64 * 0.7).collect();
        let (mut x1, mut x2) = (b.clone(), b.clone());
        let r1 = solve_diagonal(&a, &mut x1);
        let r2 = solve_in_place(&mut a.clone(), &mut x2);
        assert_eq!(r1, r2, "diagonal {d:?}");
        if r1.is_ok() {
            assert_eq!(x1, x2, "diagonal {d:?}");
        }
    }
    let mut bad = DMatrix::identity(2, 2);
    bad[(1, 1)] = f64::NAN;
    let r = solve_diagonal(&bad, &mut [1.0, 1.0]).unwrap_err();
    assert!(r.value.is_nan());
}

#[test]
fn chain_filter_update_with_another_input_recomputes_the_step() {
    let s = Signal::new(2, Kind::Position);
    let new = || Probe::new(ChainFilter::new(4, 1000.0, vec![1.0, 2.5]), &[s], DT).unwrap();
    let (mut reused, mut fresh) = (new(), new());
    for k in 0..6 {
        let u = [1.0 + 0.1 * k as f64, 2.5 - 0.05 * k as f64];
        let other = [u[0] + 1.0, u[1] - 2.0];
        // output for `u`, then update with another input: the state must be
        // the other input's step, not the cached one
        reused.output(&[&u]).unwrap();
        reused.update(&[&other]).unwrap();
        fresh.update(&[&other]).unwrap();
        assert_eq!(reused.block.z, fresh.block.z, "cycle {k}");
    }
}

#[test]
fn filters_of_every_order_follow_the_euler_step_bit_for_bit() {
    // orders 1-4 are compiled for their size, 5 and 6 use the generic loop:
    // all must give Eq. 17's Euler step as written out here
    for order in 1..=6 {
        let s = Signal::new(1, Kind::Position);
        let mut p = Probe::new(ChainFilter::new(order, 300.0, vec![0.5]), &[s], DT).unwrap();
        let lambda: f64 = 300.0;
        let binomial =
            |n: usize, k: usize| (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64);
        let mut z = vec![0.0; order];
        z[0] = 0.5;
        for k in 0..20 {
            let u = (k as f64 * 0.37).sin();
            let y = p.step(&[&[u]]).unwrap();
            let acc = (0..order).fold(lambda.powi(order as i32) * u, |acc, j| {
                acc - binomial(order, j) * lambda.powi((order - j) as i32) * z[j]
            });
            let mut next = z.clone();
            for j in 0..order - 1 {
                next[j] = z[j] + DT * z[j + 1];
            }
            next[order - 1] = z[order - 1] + DT * acc;
            let got: Vec<f64> = y.iter().map(|v| v[0]).collect();
            assert_eq!(got, next, "order {order}, cycle {k}");
            z = next;
        }
    }
}

#[test]
fn scalar_and_vector_kinematic_blocks_agree() {
    let block = || Kinematic::eq16(12.0, 4.0);
    let one = Signal::new(1, Kind::Position);
    let two = Signal::new(2, Kind::Position);
    let n_in = block().inputs().len();
    let mut scalar = Probe::new(block(), &vec![one; n_in], DT).unwrap();
    let mut vector = Probe::new(block(), &vec![two; n_in], DT).unwrap();
    for k in 0..5 {
        let v: Vec<f64> = (0..n_in).map(|i| (k * 7 + i) as f64 * 0.13 - 0.4).collect();
        let s_in: Vec<Vec<f64>> = v.iter().map(|x| vec![*x]).collect();
        let v_in: Vec<Vec<f64>> = v.iter().map(|x| vec![*x, *x]).collect();
        let s_ref: Vec<&[f64]> = s_in.iter().map(Vec::as_slice).collect();
        let v_ref: Vec<&[f64]> = v_in.iter().map(Vec::as_slice).collect();
        let a = scalar.step(&s_ref).unwrap()[0][0];
        let b = vector.step(&v_ref).unwrap()[0].clone();
        assert_eq!(b, vec![a, a], "cycle {k}");
    }
}

#[test]
fn scalar_and_vector_sums_agree() {
    let signs = vec![1.0, -1.0, 0.5];
    let one = Signal::new(1, Kind::Force);
    let two = Signal::new(2, Kind::Force);
    let mut scalar = Probe::new(Sum::new(signs.clone()), &[one; 3], DT).unwrap();
    let mut vector = Probe::new(Sum::new(signs), &[two; 3], DT).unwrap();
    let a = scalar.output(&[&[0.1], &[0.7], &[-3.3]]).unwrap()[0][0];
    let b = vector
        .output(&[&[0.1, 0.1], &[0.7, 0.7], &[-3.3, -3.3]])
        .unwrap();
    assert_eq!(b[0], vec![a, a]);
}

#[test]
fn fixed_size_rotations_equal_the_generic_rotation() {
    // the block uses stack arrays for n <= 3; `rotate` is the general code
    for n in 1..=5 {
        let x: Vec<f64> = (0..n).map(|i| 10.0 + i as f64).collect();
        let p: Vec<f64> = (0..n).map(|i| 9.5 - 0.3 * i as f64).collect();
        let r: Vec<f64> = (0..n).map(|i| 11.0 + 0.2 * i as f64).collect();
        let rot = AbstractRotation::new(1e3, 0.7);
        let (c, phi) = rot.rotate(&x, &p, &r).unwrap();
        let s = Signal::new(n, Kind::Force);
        let mut probe = Probe::new(rot, &[s, s, s], DT).unwrap();
        probe.step(&[&x, &p, &r]).unwrap(); // cycle 0: warm-up
        let y = probe.output(&[&x, &p, &r]).unwrap();
        assert_eq!(y[0], c[..n].to_vec(), "n = {n}");
        assert_eq!(y[1], vec![phi], "n = {n}");
    }
}
