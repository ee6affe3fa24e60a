//! The blocks' fast paths (fixed sizes, scalar signals, diagonal and
//! constant mass matrices, the chain filter's reuse of its output step) give
//! exactly the values of the general code.

use fpiac::blocks::{AbstractRotation, ChainFilter, InverseDynamics, Kinematic, Plant, Sum};
use fpiac::engine::{Block, Kind, Probe, ProbeError, Signal};
use fpiac::linalg::{pivots_pass, solve_diagonal, solve_in_place, solve_stack};
use fpiac::models::{Arm3, CoupledSprings, DomainError, Dynamics, MassStructure, Model, Terms};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

const DT: f64 = 1e-3;

/// The coupled springs, but not declaring their mass matrix diagonal or
/// constant: the blocks take the general elimination path, evaluating `M`
/// in every cycle.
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
    fn reference_state(&self) -> Vec<f64> {
        self.0.reference_state()
    }
}

impl Dynamics for DenseSprings {
    type Workspace = ();
    fn workspace(&self) {}
    fn evaluate(&self, _: &mut (), q: &[f64], qd: &[f64], t: Terms<'_>) -> Result<(), DomainError> {
        self.0.evaluate(&mut (), q, qd, t)
    }
}

/// A model with the springs' `h` and the constant diagonal mass matrix
/// `diag(d)`, declaring it constant and diagonal or not (`declared`).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct ConstantMass {
    d: [f64; 2],
    declared: bool,
}

#[typetag::serde]
impl Model for ConstantMass {
    fn dof(&self) -> usize {
        2
    }
    fn check_parameters(&self) -> Vec<fpiac::engine::ParamProblem> {
        Vec::new()
    }
    fn mass_structure(&self) -> MassStructure {
        if self.declared {
            MassStructure::ConstantDiagonal
        } else {
            MassStructure::General
        }
    }
    fn reference_state(&self) -> Vec<f64> {
        vec![1.0, 2.5]
    }
}

impl Dynamics for ConstantMass {
    type Workspace = ();
    fn workspace(&self) {}
    fn evaluate(&self, _: &mut (), q: &[f64], qd: &[f64], t: Terms<'_>) -> Result<(), DomainError> {
        let mass = |m: &mut DMatrix<f64>| {
            m.fill(0.0);
            (m[(0, 0)], m[(1, 1)]) = (self.d[0], self.d[1]);
        };
        let springs = CoupledSprings::exact();
        match t {
            Terms::Mass(m) => mass(m),
            Terms::Bias(h) => springs.evaluate(&mut (), q, qd, Terms::Bias(h))?,
            Terms::MassAndBias(m, h) => {
                mass(m);
                springs.evaluate(&mut (), q, qd, Terms::Bias(h))?;
            }
            Terms::InverseDynamics { .. } => {
                return Err(DomainError::no_recursive_inverse_dynamics());
            }
            Terms::Coriolis(_) | Terms::Regressor { .. } => {
                return Err(DomainError::no_regressor());
            }
        }
        Ok(())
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
    try_inverse(model).unwrap()
}

/// `Q1` and `qdd_2` of a two-coordinate model from `qdd_1`, if it can be
/// prepared.
fn try_inverse(model: Box<dyn Model>) -> Result<Probe<InverseDynamics>, ProbeError> {
    let block = InverseDynamics::new(model, vec![0], vec![0]);
    let types = [
        Signal::new(2, Kind::Position),
        Signal::new(2, Kind::Velocity),
        Signal::new(1, Kind::Acceleration),
    ];
    Probe::new(block, &types, DT)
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
fn a_constant_mass_matrix_gives_the_values_and_faults_of_the_general_path() {
    // evaluated once when prepared; with failing pivot tests the blocks
    // keep the general path, and fault in the cycle as it does
    for d in [[1.5, 2.0], [1.0, 0.0], [1.0, 1e-300], [f64::NAN, 1.0]] {
        let model = |declared| Box::new(ConstantMass { d, declared });
        // a plant whose M(q0) is not positive definite is refused when it
        // is built (the same refusal on both paths); one that is (even
        // with a pivot too small for the elimination) faults in the cycle
        // as the general path does
        let plant = |declared| {
            let p = Plant::new(model(declared), vec![0], vec![1.0, 2.5], vec![0.0, 0.3]);
            Probe::new(p, &[Signal::new(1, Kind::Force)], DT)
                .map(|mut p| (0..3).map(|_| p.step(&[&[4.0]])).collect::<Vec<_>>())
                .map_err(|e| format!("{e:?}"))
        };
        let (declared, general) = (plant(true), plant(false));
        assert_eq!(declared, general, "plant, M = diag({d:?})");
        let definite = d.iter().all(|m| *m > 0.0);
        match &declared {
            Ok(_) => assert!(definite, "M = diag({d:?}) built"),
            Err(e) => assert!(
                !definite && e.contains("is not positive definite"),
                "M = diag({d:?}): {e}"
            ),
        }
        if d.iter().any(|m| m.is_nan()) {
            // the decoupled rows give the NaN only to `u`, the elimination
            // (0 * NaN in its back substitution) to `qdd_free` too: either
            // way the first non-finite output is `u[0]`, the same fault
            continue;
        }
        match (try_inverse(model(true)), try_inverse(model(false))) {
            (Ok(mut a), Ok(mut b)) => {
                for (q, qd, qdd) in states() {
                    let u: [&[f64]; 3] = [&q, &qd, &[qdd]];
                    let (ya, yb) = (a.output(&u), b.output(&u));
                    assert_eq!(ya, yb, "inverse dynamics, M = diag({d:?})");
                }
            }
            // a singular system is refused when it is checked, alike
            (a, b) => assert_eq!(a.err(), b.err(), "M = diag({d:?})"),
        }
    }
}

#[test]
fn pivots_pass_is_whether_the_division_succeeds() {
    for d in [
        &[2.0, 0.5][..],
        &[1e-3, 7.0, -3.0],
        &[1e300, 1e-300, 1.0],
        &[1.0, 0.0],
        &[1.0, f64::INFINITY],
    ] {
        let n = d.len();
        let a = DMatrix::from_fn(n, n, |r, c| if r == c { d[r] } else { 0.0 });
        let ok = solve_diagonal(&a, &mut vec![1.0; n]).is_ok();
        assert_eq!(pivots_pass(d.iter().copied(), d), ok, "diagonal {d:?}");
    }
    // the entries set the threshold: a divisor far below the largest fails
    assert!(!pivots_pass([1e300, 1.0], &[1.0]));
    assert!(pivots_pass([-1.0, 2.0], &[2.0]));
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

/// A few arm states (radians, rad/s) and accelerations.
fn arm_states() -> Vec<([f64; 3], [f64; 3], [f64; 2])> {
    vec![
        ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0]),
        ([0.3, -0.7, 1.1], [0.5, -0.2, 0.9], [1.5, -2.0]),
        ([2.0, 1.2, -2.5], [-1.0, 3.0, 0.1], [-0.3, 4.0]),
    ]
}

#[test]
fn small_inverse_dynamics_equals_solve_in_place_bit_for_bit() {
    // n = 3 runs on stack arrays; the reference is the system of the block's
    // docs solved by solve_in_place
    let model = Arm3::approximate();
    let block = InverseDynamics::new(Box::new(model.clone()), vec![0, 2], vec![0, 1]);
    let types = [
        Signal::new(3, Kind::Position),
        Signal::new(3, Kind::Velocity),
        Signal::new(2, Kind::Acceleration),
    ];
    let mut p = Probe::new(block, &types, DT).unwrap();
    for (q, qd, qdd) in arm_states() {
        let y = p.output(&[&q, &qd, &qdd]).unwrap();
        let mut m = DMatrix::zeros(3, 3);
        let mut h = vec![0.0; 3];
        model.mass_and_bias(&q, &qd, &mut m, &mut h).unwrap();
        let mut x: Vec<f64> = (0..3)
            .map(|r| {
                let mut s = -h[r];
                s -= m[(r, 0)] * qdd[0];
                s -= m[(r, 2)] * qdd[1];
                s
            })
            .collect();
        // unknowns: qdd of coordinate 1, then u on coordinates 0 and 1
        let mut a = DMatrix::zeros(3, 3);
        for r in 0..3 {
            a[(r, 0)] = m[(r, 1)];
        }
        a[(0, 1)] = -1.0;
        a[(1, 2)] = -1.0;
        solve_in_place(&mut a, &mut x).unwrap();
        assert_eq!(y[0], x[1..].to_vec(), "u at q = {q:?}");
        assert_eq!(y[1], vec![x[0]], "qdd_free at q = {q:?}");
    }
}

#[test]
fn small_plant_equals_solve_in_place_bit_for_bit() {
    let model = Arm3::exact();
    for (q, qd, u) in arm_states() {
        let plant = Plant::new(Box::new(model.clone()), vec![0, 1], q.to_vec(), qd.to_vec());
        let mut p = Probe::new(plant, &[Signal::new(2, Kind::Force)], DT).unwrap();
        p.step(&[&u]).unwrap();
        let qdd = p.output(&[&u]).unwrap()[2].clone();
        let mut m = DMatrix::zeros(3, 3);
        let mut acc = vec![0.0; 3];
        model.mass_and_bias(&q, &qd, &mut m, &mut acc).unwrap();
        for a in &mut acc {
            *a = -*a;
        }
        acc[0] += u[0];
        acc[1] += u[1];
        solve_in_place(&mut m, &mut acc).unwrap();
        assert_eq!(qdd, acc, "q0 = {q:?}");
    }
}

#[test]
fn solve_stack_equals_solve_in_place_and_fails_alike() {
    let matrices: [&[f64]; 4] = [
        &[4.0, 1.0, 2.0, 3.0],
        &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.5, 7.0, 1.0],
        &[1.0, 2.0, 2.0, 4.0],
        &[
            3.0, 0.1, 0.0, 2.0, 0.1, 5.0, 1.0, 0.0, 0.0, 1.0, 4.0, 0.3, 2.0, 0.0, 0.3, 6.0,
        ],
    ];
    for v in matrices {
        let n = (v.len() as f64).sqrt() as usize;
        let a = DMatrix::from_column_slice(n, n, v);
        let b: Vec<f64> = (0..n).map(|i| 0.5 + i as f64).collect();
        let (mut x1, mut x2) = (b.clone(), b.clone());
        let r1 = match n {
            2 => solve_stack::<2>(&a, &mut x1),
            3 => solve_stack::<3>(&a, &mut x1),
            _ => solve_stack::<4>(&a, &mut x1),
        };
        let r2 = solve_in_place(&mut a.clone(), &mut x2);
        assert_eq!(r1, r2, "{v:?}");
        if r1.is_ok() {
            assert_eq!(x1, x2, "{v:?}");
        }
    }
}
