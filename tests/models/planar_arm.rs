//! Tests of `src/models/planar_arm.rs`: the serial N-link planar arm.

use super::{Rng, bias_into, mass_into};
use approx::assert_relative_eq;
use fpiac::models::{LinkMass, Model, PlanarArm};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

fn mass(model: &PlanarArm, q: &[f64]) -> DMatrix<f64> {
    let n = model.dof();
    let mut m = DMatrix::zeros(n, n);
    mass_into(model, q, &mut m).unwrap();
    m
}

fn bias(model: &PlanarArm, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let mut h = vec![0.0; model.dof()];
    bias_into(model, q, qd, &mut h).unwrap();
    h
}

/// Arms of several sizes, with unequal links, both mass models.
fn arms() -> Vec<PlanarArm> {
    let mut v = Vec::new();
    for n in [1, 2, 3, 5, 8] {
        for link_mass in [LinkMass::Point, LinkMass::Rod] {
            v.push(PlanarArm {
                lengths: (0..n).map(|i| 0.5 + 0.3 * i as f64).collect(),
                masses: (0..n).map(|i| 2.0 - 0.2 * i as f64).collect(),
                g: 9.81,
                link_mass,
            });
        }
    }
    v
}

/// Kinetic energy from the velocities of the masses, computed directly
/// from the geometry (independent of the model's formulas).
fn kinetic_direct(a: &PlanarArm, q: &[f64], qd: &[f64]) -> f64 {
    let c = if a.link_mass == LinkMass::Point {
        1.0
    } else {
        0.5
    };
    let (mut phi, mut phid) = (0.0, 0.0);
    let (mut vx, mut vy) = (0.0, 0.0); // velocity of the current joint
    let mut t = 0.0;
    for i in 0..a.dof() {
        phi += q[i];
        phid += qd[i];
        let l = a.lengths[i];
        let (s, co) = phi.sin_cos();
        let (mx, my) = (vx - c * l * s * phid, vy + c * l * co * phid);
        t += 0.5 * a.masses[i] * (mx * mx + my * my);
        if a.link_mass == LinkMass::Rod {
            t += 0.5 * a.masses[i] * l * l / 12.0 * phid * phid;
        }
        vx -= l * s * phid;
        vy += l * co * phid;
    }
    t
}

/// Potential energy from the heights of the masses.
fn potential_direct(a: &PlanarArm, q: &[f64]) -> f64 {
    let c = if a.link_mass == LinkMass::Point {
        1.0
    } else {
        0.5
    };
    let (mut phi, mut y, mut v) = (0.0, 0.0, 0.0);
    for ((qi, &l), m) in q.iter().zip(&a.lengths).zip(&a.masses) {
        phi += qi;
        v += m * a.g * (y + c * l * phi.sin());
        y += l * phi.sin();
    }
    v
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_gives_the_kinetic_energy() {
    let mut rng = Rng::new(5);
    for a in arms() {
        let n = a.dof();
        for _ in 0..50 {
            let q: Vec<f64> = (0..n).map(|_| rng.uniform(-PI, PI)).collect();
            let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let m = mass(&a, &q);
            assert_relative_eq!(m.clone(), m.transpose(), epsilon = 1e-12);
            assert!(m.clone().cholesky().is_some(), "not SPD: {m}");
            let v = DVector::from_vec(qd.clone());
            let t = 0.5 * (v.transpose() * &m * &v)[(0, 0)];
            assert_relative_eq!(t, kinetic_direct(&a, &q, &qd), max_relative = 1e-12);
        }
    }
}

#[test]
fn two_point_masses_match_the_textbook_arm() {
    let a = PlanarArm {
        lengths: vec![1.2, 0.7],
        masses: vec![3.0, 2.0],
        g: 9.81,
        link_mass: LinkMass::Point,
    };
    let (l1, l2, m1, m2, g) = (1.2, 0.7, 3.0, 2.0, 9.81);
    let (q, qd): ([f64; 2], [f64; 2]) = ([0.4, -1.1], [0.8, -1.5]);
    let (c2, s2) = (q[1].cos(), q[1].sin());
    let c1 = q[0].cos();
    let c12 = (q[0] + q[1]).cos();
    let m = mass(&a, &q);
    assert_relative_eq!(
        m[(0, 0)],
        (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * c2,
        max_relative = 1e-13
    );
    assert_relative_eq!(
        m[(0, 1)],
        m2 * l2 * l2 + m2 * l1 * l2 * c2,
        max_relative = 1e-13
    );
    assert_relative_eq!(m[(1, 1)], m2 * l2 * l2, max_relative = 1e-13);
    let h = bias(&a, &q, &qd);
    let h1 = -m2 * l1 * l2 * s2 * (2.0 * qd[0] * qd[1] + qd[1] * qd[1])
        + (m1 + m2) * g * l1 * c1
        + m2 * g * l2 * c12;
    let h2 = m2 * l1 * l2 * s2 * qd[0] * qd[0] + m2 * g * l2 * c12;
    assert_relative_eq!(h[0], h1, max_relative = 1e-12);
    assert_relative_eq!(h[1], h2, max_relative = 1e-12);
}

/// `h_i = sum_jk (dM_ij/dq_k - dM_jk/dq_i / 2) qd_j qd_k + dV/dq_i`, by
/// central differences of `M` and of the independently computed `V`.
fn euler_lagrange_bias(a: &PlanarArm, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let n = a.dof();
    let step = 1e-5;
    let shifted = |k: usize, d: f64| {
        let mut v = q.to_vec();
        v[k] += d;
        v
    };
    let dm: Vec<DMatrix<f64>> = (0..n)
        .map(|k| (mass(a, &shifted(k, step)) - mass(a, &shifted(k, -step))) / (2.0 * step))
        .collect();
    (0..n)
        .map(|i| {
            let mut s = (potential_direct(a, &shifted(i, step))
                - potential_direct(a, &shifted(i, -step)))
                / (2.0 * step);
            for j in 0..n {
                for k in 0..n {
                    s += (dm[k][(i, j)] - 0.5 * dm[i][(j, k)]) * qd[j] * qd[k];
                }
            }
            s
        })
        .collect()
}

#[test]
fn bias_is_the_euler_lagrange_equation_of_the_kinetic_and_potential_energy() {
    let mut rng = Rng::new(2024);
    for a in arms() {
        let n = a.dof();
        for _ in 0..20 {
            let q: Vec<f64> = (0..n).map(|_| rng.uniform(-PI, PI)).collect();
            let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let h = bias(&a, &q, &qd);
            let el = euler_lagrange_bias(&a, &q, &qd);
            for i in 0..n {
                // absolute 1e-6 N m (finite differences; |h| up to ~1e3)
                assert_relative_eq!(h[i], el[i], epsilon = 1e-6);
            }
            // the model's own potential is the geometric one
            assert_relative_eq!(a.potential(&q), potential_direct(&a, &q), epsilon = 1e-12);
        }
    }
}

fn energy_drift(a: &PlanarArm, dt: f64, t_end: f64) -> f64 {
    let n = a.dof();
    let f = |x: &DVector<f64>| {
        let (q, qd) = (&x.as_slice()[..n], &x.as_slice()[n..]);
        let h = DVector::from_vec(bias(a, q, qd));
        let acc = mass(a, q).cholesky().unwrap().solve(&(-h));
        let mut d = DVector::zeros(2 * n);
        d.rows_mut(0, n).copy_from(&x.rows(n, n));
        d.rows_mut(n, n).copy_from(&acc);
        d
    };
    let energy = |x: &DVector<f64>| {
        let (q, qd) = (&x.as_slice()[..n], &x.as_slice()[n..]);
        kinetic_direct(a, q, qd) + potential_direct(a, q)
    };
    let mut x = DVector::from_fn(2 * n, |i, _| {
        if i < n {
            0.3 * (i as f64 + 1.0).sin()
        } else {
            0.5
        }
    });
    let e0 = energy(&x);
    let scale = e0.abs().max(1.0);
    let mut worst: f64 = 0.0;
    for _ in 0..(t_end / dt).round() as usize {
        let k1 = f(&x);
        let k2 = f(&(&x + &k1 * (dt / 2.0)));
        let k3 = f(&(&x + &k2 * (dt / 2.0)));
        let k4 = f(&(&x + &k3 * dt));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        worst = worst.max((energy(&x) - e0).abs() / scale);
    }
    worst
}

#[test]
fn energy_is_conserved_without_input() {
    // tau = 0: T + V is a first integral; RK4's drift shrinks ~16x when dt
    // is halved
    for link_mass in [LinkMass::Point, LinkMass::Rod] {
        let a = PlanarArm::uniform(4, 0.5, 1.0, 9.81, link_mass);
        let coarse = energy_drift(&a, 2e-3, 1.0);
        let fine = energy_drift(&a, 1e-3, 1.0);
        assert!(coarse < 1e-4, "relative drift {coarse}");
        let ratio = coarse / fine;
        assert!(
            (8.0..40.0).contains(&ratio),
            "drift ratio {ratio} (fourth order: 16)"
        );
    }
}

#[test]
fn large_arms_agree_with_the_direct_energy() {
    // beyond the stack cache of sin_cos (256 links) the mass matrix is
    // computed without it; both paths give the kinetic energy
    let mut rng = Rng::new(9);
    for n in [40, 300] {
        let a = PlanarArm::uniform(n, 1.0 / n as f64, 1.0 / n as f64, 9.81, LinkMass::Rod);
        let q: Vec<f64> = (0..n).map(|_| rng.uniform(-0.3, 0.3)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let v = DVector::from_vec(qd.clone());
        let t = 0.5 * (v.transpose() * mass(&a, &q) * &v)[(0, 0)];
        assert_relative_eq!(t, kinetic_direct(&a, &q, &qd), max_relative = 1e-9);
    }
}

#[test]
fn parameters_are_checked_and_serialised() {
    let bad = PlanarArm {
        lengths: vec![1.0, -1.0],
        masses: vec![1.0],
        g: f64::NAN,
        link_mass: LinkMass::Point,
    };
    let names: Vec<String> = bad
        .check_parameters()
        .into_iter()
        .map(|p| p.param)
        .collect();
    assert_eq!(names, ["masses", "lengths[1]", "g"]);
    assert!(
        PlanarArm::uniform(3, 1.0, 1.0, 9.81, LinkMass::Rod)
            .check_parameters()
            .is_empty()
    );
    let m: Box<dyn Model> = ron::from_str(
        r#"{"PlanarArm": (lengths: [1.0, 0.5], masses: [2.0, 1.0], g: 9.81, link_mass: Rod)}"#,
    )
    .unwrap();
    assert_eq!(m.dof(), 2);
}
