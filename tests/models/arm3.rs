//! Tests of `src/models/arm3.rs`: Eq. 8.

use super::{Rng, bias_into, mass_into};
use approx::assert_relative_eq;
use fpiac::models::{Arm3, Model, rust_path};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

fn mass(model: &Arm3, q: &[f64]) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(3, 3);
    mass_into(model, q, &mut m).unwrap();
    m
}

fn bias(model: &Arm3, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let mut h = vec![0.0; 3];
    bias_into(model, q, qd, &mut h).unwrap();
    h
}

#[test]
fn table_1_parameters() {
    assert_eq!(
        Arm3::exact(),
        Arm3 {
            l2: 1.0,
            l3: 2.0,
            m2: 10.0,
            m3: 20.0,
            g: 9.81,
            theta: 50.0
        }
    );
    assert_eq!(
        Arm3::approximate(),
        Arm3 {
            l2: 1.0,
            l3: 2.0,
            m2: 15.0,
            m3: 25.0,
            g: 9.81,
            theta: 60.0
        }
    );
    assert_eq!(Arm3::exact().dof(), 3);
    assert!(Arm3::exact().check_parameters().is_empty());
    assert!(Arm3::approximate().check_parameters().is_empty());
}

#[test]
fn bad_parameters_are_named() {
    let arm = Arm3 {
        m2: -1.0,
        l3: f64::NAN,
        theta: 0.0,
        ..Arm3::exact()
    };
    let names: Vec<String> = arm
        .check_parameters()
        .into_iter()
        .map(|p| p.param)
        .collect();
    assert_eq!(names, ["l3", "m2", "theta"]);
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_on_a_grid() {
    for model in [Arm3::exact(), Arm3::approximate()] {
        for i in 0..=12 {
            for j in 0..=12 {
                let q = [0.3, -PI + i as f64 * PI / 6.0, -PI + j as f64 * PI / 6.0];
                let m = mass(&model, &q);
                assert_eq!(m, m.transpose(), "symmetric at {q:?}");
                let min = m.clone().symmetric_eigen().eigenvalues.min();
                assert!(min > 0.0, "eigenvalue {min} at {q:?}");
                assert!(m.cholesky().is_some(), "Cholesky at {q:?}");
            }
        }
    }
}

/// The gradient of `V = m2 g L2 s2/2 + m3 g (L2 s2 + L3 s23/2)`.
fn potential_gradient(a: &Arm3, q: &[f64]) -> [f64; 3] {
    let c2 = q[1].cos();
    let c23 = (q[1] + q[2]).cos();
    [
        0.0,
        a.m2 * a.g * a.l2 * c2 / 2.0 + a.m3 * a.g * (a.l2 * c2 + a.l3 * c23 / 2.0),
        a.m3 * a.g * a.l3 * c23 / 2.0,
    ]
}

/// `h_i = sum_jk (dM_ij/dq_k - dM_jk/dq_i / 2) qd_j qd_k + dV/dq_i`, with
/// `dM/dq_k` by central differences (step 1e-5: truncation ~1e-10 times the
/// third derivatives of M, round-off ~1e-16 * |M| / 1e-5 ~ 1e-9).
fn euler_lagrange_bias(a: &Arm3, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let step = 1e-5;
    let dm: Vec<DMatrix<f64>> = (0..3)
        .map(|k| {
            let mut qp = q.to_vec();
            let mut qm = q.to_vec();
            qp[k] += step;
            qm[k] -= step;
            (mass(a, &qp) - mass(a, &qm)) / (2.0 * step)
        })
        .collect();
    let dv = potential_gradient(a, q);
    (0..3)
        .map(|i| {
            let mut s = dv[i];
            for j in 0..3 {
                for k in 0..3 {
                    s += (dm[k][(i, j)] - 0.5 * dm[i][(j, k)]) * qd[j] * qd[k];
                }
            }
            s
        })
        .collect()
}

#[test]
fn bias_is_the_euler_lagrange_equation_of_the_kinetic_and_potential_energy() {
    let mut rng = Rng::new(2023);
    for model in [Arm3::exact(), Arm3::approximate()] {
        for _ in 0..200 {
            let q: Vec<f64> = (0..3).map(|_| rng.uniform(-PI, PI)).collect();
            let qd: Vec<f64> = (0..3).map(|_| rng.uniform(-3.0, 3.0)).collect();
            let h = bias(&model, &q, &qd);
            let el = euler_lagrange_bias(&model, &q, &qd);
            for i in 0..3 {
                // tolerance 1e-6 (absolute, N m; |h| is up to ~1e3)
                assert_relative_eq!(h[i], el[i], epsilon = 1e-6);
            }
        }
    }
}

#[test]
fn gravity_terms_alone_at_rest() {
    let a = Arm3::exact();
    let q = [0.1, 0.4, -0.9];
    let h = bias(&a, &q, &[0.0; 3]);
    let dv = potential_gradient(&a, &q);
    for i in 0..3 {
        assert_relative_eq!(h[i], dv[i], epsilon = 1e-12);
    }
}

fn qdd(a: &Arm3, x: &DVector<f64>) -> DVector<f64> {
    let (q, qd) = (&x.as_slice()[..3], &x.as_slice()[3..]);
    let m = mass(a, q);
    let h = DVector::from_vec(bias(a, q, qd));
    m.cholesky().unwrap().solve(&(-h))
}

fn rk4_energy_drift(a: &Arm3, dt: f64, t_end: f64) -> f64 {
    let f = |x: &DVector<f64>| {
        let acc = qdd(a, x);
        let mut d = DVector::zeros(6);
        d.rows_mut(0, 3).copy_from(&x.rows(3, 3));
        d.rows_mut(3, 3).copy_from(&acc);
        d
    };
    let energy = |x: &DVector<f64>| {
        let m = mass(a, &x.as_slice()[..3]);
        let v = x.rows(3, 3);
        0.5 * (v.transpose() * m * v)[(0, 0)]
    };
    let mut x = DVector::from_vec(vec![0.2, -0.3, 0.5, 1.0, -2.0, 3.0]);
    let e0 = energy(&x);
    let mut worst: f64 = 0.0;
    let steps = (t_end / dt).round() as usize;
    for _ in 0..steps {
        let k1 = f(&x);
        let k2 = f(&(&x + &k1 * (dt / 2.0)));
        let k3 = f(&(&x + &k2 * (dt / 2.0)));
        let k4 = f(&(&x + &k3 * dt));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        worst = worst.max((energy(&x) - e0).abs() / e0);
    }
    worst
}

#[test]
fn kinetic_energy_is_conserved_without_gravity_and_input() {
    // g = 0, tau = 0: T = qd^T M qd / 2 is a first integral. RK4 is of order
    // 4: the drift is small and shrinks ~16x when dt is halved.
    let arm = Arm3 {
        g: 0.0,
        ..Arm3::exact()
    };
    let coarse = rk4_energy_drift(&arm, 0.01, 2.0);
    let fine = rk4_energy_drift(&arm, 0.005, 2.0);
    assert!(coarse < 1e-5, "relative drift {coarse}");
    let ratio = coarse / fine;
    assert!(
        (10.0..25.0).contains(&ratio),
        "drift ratio {ratio} (fourth order: 16)"
    );
}

#[test]
fn serialises_as_an_externally_tagged_model() {
    let text = r#"{"Arm3": (l2: 1.0, l3: 2.0, m2: 15.0, m3: 25.0, g: 9.81, theta: 60.0)}"#;
    let m: Box<dyn Model> = ron::from_str(text).unwrap();
    assert_eq!(m.dof(), 3);
    assert_eq!(rust_path(m.as_ref()), Some("fpiac::models::Arm3"));
    let back: Box<dyn Model> = ron::from_str(&ron::to_string(&m).unwrap()).unwrap();
    let q = [0.1, 0.2, 0.3];
    let mut m1 = DMatrix::zeros(3, 3);
    let mut m2 = DMatrix::zeros(3, 3);
    m.evaluator().mass(&q, &mut m1).unwrap();
    back.clone().evaluator().mass(&q, &mut m2).unwrap();
    assert_eq!(m1, m2);
    assert_eq!(m1, mass(&Arm3::approximate(), &q));
    let bad =
        r#"{"Arm3": (l2: 1.0, l3: 2.0, m2: 15.0, m3: 25.0, g: 9.81, theta: 60.0, mass: 1.0)}"#;
    assert!(ron::from_str::<Box<dyn Model>>(bad).is_err());
}
