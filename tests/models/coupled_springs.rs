//! Tests of `src/models/coupled_springs.rs`: Eqs. 11-14.

use super::{Rng, bias_into, mass_into};
use approx::assert_relative_eq;
use fpiac::models::{CoupledSprings, Model, spring_force, spring_stiffness};
use nalgebra::DMatrix;

fn accel(s: &CoupledSprings, q: &[f64], qd: &[f64], tau: &[f64]) -> Vec<f64> {
    let mut m = DMatrix::zeros(2, 2);
    let mut h = vec![0.0; 2];
    mass_into(s, q, &mut m).unwrap();
    bias_into(s, q, qd, &mut h).unwrap();
    let rhs = nalgebra::DVector::from_iterator(2, (0..2).map(|i| tau[i] - h[i]));
    m.lu().solve(&rhs).unwrap().as_slice().to_vec()
}

#[test]
fn table_3_parameters() {
    let e = CoupledSprings::exact();
    assert_eq!(
        e,
        CoupledSprings {
            l1: 1.0,
            l2: 1.5,
            m1: 1.5,
            m2: 2.0,
            k1: 100.0,
            k2: 200.0,
            b1: 2.5,
            b2: 3.0,
            g: 9.81
        }
    );
    assert_eq!(
        CoupledSprings::approximate(),
        CoupledSprings {
            l1: 0.8,
            l2: 1.3,
            m1: 2.0,
            m2: 2.5,
            k1: 90.0,
            k2: 190.0,
            b1: 2.0,
            b2: 2.5,
            g: 9.81
        }
    );
    assert_eq!(e.dof(), 2);
    assert!(e.check_parameters().is_empty());
    assert!(CoupledSprings::approximate().check_parameters().is_empty());
    let bad = CoupledSprings {
        l1: 0.0,
        k2: -1.0,
        b1: -0.5,
        ..e
    };
    let names: Vec<String> = bad
        .check_parameters()
        .into_iter()
        .map(|p| p.param)
        .collect();
    assert_eq!(names, ["l1", "k2", "b1"]);
}

#[test]
fn mass_matrix_is_diagonal_and_positive_on_a_grid() {
    let mut rng = Rng::new(11);
    for s in [CoupledSprings::exact(), CoupledSprings::approximate()] {
        for _ in 0..50 {
            let q = [rng.uniform(0.1, 3.0), rng.uniform(3.1, 6.0)];
            let mut m = DMatrix::from_element(2, 2, 7.0);
            mass_into(&s, &q, &mut m).unwrap();
            assert_eq!(m, DMatrix::from_row_slice(2, 2, &[s.m1, 0.0, 0.0, s.m2]));
            assert!(m.cholesky().is_some());
        }
    }
}

#[test]
fn static_equilibrium_with_both_springs_stretched() {
    // Exact parameters. Mass 2 at rest needs F2 = -m2 g, i.e.
    // x2 = L2 + m2 g / k2 = 1.5 + 2*9.81/200 = 1.5981 m. With x1 = 1.1 m
    // (stretched by 0.1 m) mass 1 at rest needs
    // Q1 = -m1 g + k1 (x1 - L1) - m2 g = -14.715 + 10 - 19.62 = -24.335 N.
    let s = CoupledSprings::exact();
    let q = [1.1, 1.1 + 1.5981];
    let q1 = -24.335;
    let mut h = vec![0.0; 2];
    bias_into(&s, &q, &[0.0, 0.0], &mut h).unwrap();
    assert_relative_eq!(h[0], q1, epsilon = 1e-12);
    assert_relative_eq!(h[1], 0.0, epsilon = 1e-12);
    let a = accel(&s, &q, &[0.0, 0.0], &[q1, 0.0]);
    assert_relative_eq!(a[0], 0.0, epsilon = 1e-12);
    assert_relative_eq!(a[1], 0.0, epsilon = 1e-12);
}

#[test]
fn free_hanging_equilibrium() {
    // Q1 = 0: spring 1 carries both masses, x1 = L1 + (m1 + m2) g / k1
    // = 1 + 3.5*9.81/100 = 1.34335 m; x2 = 1.5981 m as above.
    let s = CoupledSprings::exact();
    let q = [1.34335, 1.34335 + 1.5981];
    let a = accel(&s, &q, &[0.0, 0.0], &[0.0, 0.0]);
    assert_relative_eq!(a[0], 0.0, epsilon = 1e-12);
    assert_relative_eq!(a[1], 0.0, epsilon = 1e-12);
    // moving, the dampers act: qd2 - qd1 = 0.5 gives F2 = -m2 g - b2*0.5
    let a = accel(&s, &q, &[0.0, 0.5], &[0.0, 0.0]);
    assert_relative_eq!(a[1], -3.0 * 0.5 / 2.0, epsilon = 1e-12);
    assert_relative_eq!(a[0], 3.0 * 0.5 / 1.5, epsilon = 1e-12);
}

#[test]
fn logarithmic_branch_below_rest_length() {
    let s = CoupledSprings::exact();
    // spring 1 at half its rest length: F = -k1 L1 ln(1/2) - b1 xd
    // = 100 ln 2 - 2.5*0.2 = 68.81471805599453 N; F_x = -k1 L1/x = -200 N/m
    assert_relative_eq!(s.f1(0.5, 0.2).unwrap(), 68.81471805599453, epsilon = 1e-12);
    assert_relative_eq!(s.f1x(0.5).unwrap(), -200.0, epsilon = 1e-12);
    // spring 2 at 0.75 m (L2 = 1.5): 200*1.5 ln 2 - 3*(-0.1)
    assert_relative_eq!(
        s.f2(0.75, -0.1).unwrap(),
        300.0 * 2f64.ln() + 0.3,
        epsilon = 1e-12
    );
    assert_relative_eq!(s.f2x(0.75).unwrap(), -400.0, epsilon = 1e-12);
    // linear branch
    assert_relative_eq!(s.f2(1.7, 0.1).unwrap(), -200.0 * 0.2 - 0.3, epsilon = 1e-12);
    assert_eq!(s.f2x(1.7).unwrap(), -200.0);
    assert_eq!((s.f1y(), s.f2y()), (-2.5, -3.0));
    // continuous, with a continuous derivative, at the rest length
    let below = spring_force(100.0, 0.0, 1.0, 1.0 - 1e-9, 0.0);
    assert_relative_eq!(below, 1e-7, epsilon = 1e-12);
    assert_eq!(spring_force(100.0, 0.0, 1.0, 1.0, 0.0), 0.0);
    assert_relative_eq!(
        spring_stiffness(100.0, 1.0, 1.0 - 1e-9),
        -100.0,
        epsilon = 1e-6
    );
}

#[test]
fn stiffness_is_the_derivative_of_the_force() {
    // F_x against central differences (step 1e-6, tolerance 1e-6 relative)
    let s = CoupledSprings::approximate();
    for x in [0.1, 0.4, 0.79, 0.81, 1.2, 1.29, 1.31, 2.0] {
        let d = 1e-6;
        let fd = (s.f2(x + d, 0.0).unwrap() - s.f2(x - d, 0.0).unwrap()) / (2.0 * d);
        assert_relative_eq!(s.f2x(x).unwrap(), fd, max_relative = 1e-6);
        let fd = (s.f1(x + d, 0.0).unwrap() - s.f1(x - d, 0.0).unwrap()) / (2.0 * d);
        assert_relative_eq!(s.f1x(x).unwrap(), fd, max_relative = 1e-6);
    }
}

#[test]
fn eq_13_is_the_derivative_of_eq_14b() {
    // along q1 = 1 + 0.1 sin 3t, q2 = 2.2 + 0.2 cos 2t (spring 2 compressed
    // at t = 0.4): d/dt F2 = F2x (qd2 - qd1) + F2y (qdd2 - qdd1), so
    // m2 qddd2 = d/dt (m2 g + F2) is Eq. 13. Central difference, step 1e-5.
    let s = CoupledSprings::exact();
    let x = |t: f64| (2.2 + 0.2 * (2.0 * t).cos()) - (1.0 + 0.1 * (3.0 * t).sin());
    let xd = |t: f64| -0.4 * (2.0 * t).sin() - 0.3 * (3.0 * t).cos();
    let xdd = |t: f64| -0.8 * (2.0 * t).cos() + 0.9 * (3.0 * t).sin();
    let t = 0.4;
    assert!(x(t) < s.l2);
    let d = 1e-5;
    let fd = (s.f2(x(t + d), xd(t + d)).unwrap() - s.f2(x(t - d), xd(t - d)).unwrap()) / (2.0 * d);
    let eq13 = s.f2x(x(t)).unwrap() * xd(t) + s.f2y() * xdd(t);
    assert_relative_eq!(eq13, fd, max_relative = 1e-6);
}

#[test]
fn non_positive_spring_length_is_a_domain_error() {
    let s = CoupledSprings::exact();
    let mut h = vec![0.0; 2];
    let e = bias_into(&s, &[0.5, 0.25], &[0.0, 0.0], &mut h).unwrap_err();
    assert_eq!(
        e.to_string(),
        "spring 2 length q2 - q1 = -0.25 m is not positive: \
         the logarithmic spring (Eq. 11) is undefined"
    );
    let e = bias_into(&s, &[0.0, 1.0], &[0.0, 0.0], &mut h).unwrap_err();
    assert_eq!(
        e.message,
        "spring 1 length q1 = 0 m is not positive: the logarithmic spring (Eq. 11) is undefined"
    );
    assert_eq!(s.f2x(-0.25).unwrap_err(), s.f2(-0.25, 1.0).unwrap_err());
    assert!(s.f1x(-1.0).is_err());
}

#[test]
fn serialises_as_an_externally_tagged_model() {
    let text = r#"{"CoupledSprings": (l1: 0.8, l2: 1.3, m1: 2.0, m2: 2.5, k1: 90.0, k2: 190.0, b1: 2.0, b2: 2.5, g: 9.81)}"#;
    let m: Box<dyn Model> = ron::from_str(text).unwrap();
    let s: CoupledSprings =
        ron::from_str(&ron::to_string(&CoupledSprings::approximate()).unwrap()).unwrap();
    assert_eq!(s, CoupledSprings::approximate());
    let mut h1 = vec![0.0; 2];
    let mut h2 = vec![0.0; 2];
    m.evaluator()
        .bias(&[1.0, 2.0], &[0.1, 0.2], &mut h1)
        .unwrap();
    bias_into(&s, &[1.0, 2.0], &[0.1, 0.2], &mut h2).unwrap();
    assert_eq!(h1, h2);
}
