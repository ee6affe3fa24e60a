//! The regressor form (`Terms::Regressor`, `Terms::Coriolis`,
//! `Model::regressor_parameters`) of every model that has one: at random
//! states `Y theta = M a + C v + g`, `C qd + g = h` with `g = h(q, 0)`,
//! `Mdot - 2C` skew-symmetric (`Mdot` by central differences along `qd`),
//! and at `v = qd`, `a = qdd`, `Y theta = M qdd + h`.

use super::Rng;
use fpiac::models::{
    Arm3, CoupledSprings, DomainError, Evaluator, LinkMass, Model, ModelObject, PlanarArm, Terms,
    Urdf,
};
use nalgebra::{DMatrix, DVector};

/// `max |a - b| / max |b|` (norm-wise: entries zero in exact arithmetic
/// have no meaningful entry-wise error).
fn relative(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    let scale = b.amax().max(1e-300);
    (a - b).amax() / scale
}

fn coriolis(e: &mut dyn Evaluator, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
    let n = q.len();
    let mut c = DMatrix::from_element(n, n, f64::NAN);
    e.coriolis(q, qd, &mut c).unwrap();
    assert!(c.iter().all(|x| x.is_finite()), "every entry of C written");
    c
}

fn regressor(
    e: &mut dyn Evaluator,
    p: usize,
    q: &[f64],
    qd: &[f64],
    v: &[f64],
    a: &[f64],
) -> DMatrix<f64> {
    let mut y = DMatrix::from_element(q.len(), p, f64::NAN);
    e.regressor(q, qd, v, a, &mut y).unwrap();
    assert!(y.iter().all(|x| x.is_finite()), "every entry of Y written");
    y
}

/// The checks of the module docs at `count` random states (`q` in
/// `[-range, range]`), each to `tol` (relative), the skew-symmetry to
/// `skew_tol`.
fn check(model: &dyn Model, range: f64, count: usize, seed: u64, tol: f64, skew_tol: f64) {
    let n = model.dof();
    let theta = DVector::from_vec(model.regressor_parameters().expect("a regressor"));
    let p = theta.len();
    assert_eq!(model.regressor_parameter_names().len(), p);
    let mut e = model.evaluator();
    let mut r = Rng::new(seed);
    let mut vec = |s: f64| -> Vec<f64> { (0..n).map(|_| r.uniform(-s, s)).collect() };
    for _ in 0..count {
        let (q, qd, v, a, qdd) = (vec(range), vec(2.0), vec(2.0), vec(3.0), vec(3.0));
        let (mut m, mut h, mut g) = (DMatrix::zeros(n, n), vec![0.0; n], vec![0.0; n]);
        e.mass_and_bias(&q, &qd, &mut m, &mut h).unwrap();
        e.bias(&q, &vec![0.0; n], &mut g).unwrap();
        let (h, g) = (DVector::from_vec(h), DVector::from_vec(g));
        let c = coriolis(e.as_mut(), &q, &qd);
        let dv = |x: &[f64]| DVector::from_column_slice(x);
        let y = regressor(e.as_mut(), p, &q, &qd, &v, &a);
        let want = &m * dv(&a) + &c * dv(&v) + &g;
        let err = relative(&(&y * &theta), &want);
        assert!(
            err < tol,
            "{model:?}: Y theta vs M a + C v + g: {err:e} at q = {q:?}"
        );
        let err = relative(&(&c * dv(&qd) + &g), &h);
        assert!(err < tol, "{model:?}: C qd + g vs h: {err:e} at q = {q:?}");
        let y = regressor(e.as_mut(), p, &q, &qd, &qd, &qdd);
        let err = relative(&(&y * &theta), &(&m * dv(&qdd) + &h));
        assert!(
            err < tol,
            "{model:?}: Y(qd, qdd) theta vs M qdd + h: {err:e}"
        );
        // Mdot along qd by central differences
        let eps = 1e-6;
        let at = |s: f64, e: &mut dyn Evaluator| {
            let qs: Vec<f64> = q.iter().zip(&qd).map(|(q, qd)| q + s * qd).collect();
            let mut m = DMatrix::zeros(n, n);
            e.mass(&qs, &mut m).unwrap();
            m
        };
        let mdot = (at(eps, e.as_mut()) - at(-eps, e.as_mut())) / (2.0 * eps);
        let n_mat = &mdot - &c * 2.0;
        // scale: |M| |qd| (Mdot and C vanish together where sines do)
        let scale = m.amax() * dv(&qd).amax();
        let skew = (&n_mat + n_mat.transpose()).amax() / scale.max(1e-300);
        assert!(
            skew < skew_tol,
            "{model:?}: Mdot - 2C not skew: {skew:e} at q = {q:?}"
        );
    }
}

#[test]
fn arm3_regressor_gives_m_a_plus_c_v_plus_g() {
    check(&Arm3::exact(), 3.0, 200, 1, 1e-12, 1e-8);
    check(&Arm3::approximate(), 3.0, 50, 2, 1e-12, 1e-8);
    assert_eq!(
        Arm3::exact().regressor_parameters(),
        Some(vec![50.0, 10.0, 20.0])
    );
    assert_eq!(
        Arm3::exact().regressor_parameter_names(),
        ["theta", "m2", "m3"]
    );
}

#[test]
fn planar_arm_regressor_gives_m_a_plus_c_v_plus_g() {
    for link_mass in [LinkMass::Point, LinkMass::Rod] {
        for n in [1, 2, 3, 7] {
            let mut arm = PlanarArm::uniform(n, 0.5, 1.0, 9.81, link_mass);
            for (i, (l, m)) in arm.lengths.iter_mut().zip(&mut arm.masses).enumerate() {
                *l = 0.3 + 0.1 * i as f64;
                *m = 1.0 + 0.7 * i as f64;
            }
            check(&arm, 3.0, 50, n as u64, 1e-12, 1e-8);
            assert_eq!(arm.regressor_parameter_names()[0], "masses[0]");
        }
    }
}

#[test]
fn urdf_regressor_gives_m_a_plus_c_v_plus_g_on_the_shipped_robots() {
    for robot in ["ur5", "panda", "kinova", "xarm7", "z1"] {
        let u = Urdf::from_file(format!("robots/{robot}.urdf")).unwrap();
        check(&u, 3.0, 30, 7, 1e-11, 1e-8);
        let u = u.perturbed(1.3, &[]).unwrap();
        check(&u, 3.0, 10, 8, 1e-11, 1e-8);
    }
}

#[test]
fn urdf_theta_is_ten_parameters_per_body_named_by_link() {
    let u = Urdf::from_file("robots/ur5.urdf").unwrap();
    let theta = u.regressor_parameters().unwrap();
    let names = u.regressor_parameter_names();
    assert_eq!(theta.len(), 10 * u.dof());
    assert_eq!(names.len(), theta.len());
    assert_eq!(
        &names[..3],
        [
            "shoulder_link.m",
            "shoulder_link.mc_x",
            "shoulder_link.mc_y"
        ]
    );
    assert_eq!(names[9], "shoulder_link.I_zz");
    let b = &u.tree().bodies[0];
    assert_eq!(theta[0], b.inertia.mass);
    assert_eq!(theta[1..4], [b.inertia.h.x, b.inertia.h.y, b.inertia.h.z]);
    assert_eq!(theta[5], b.inertia.rot[(0, 1)]);
}

#[test]
fn coupled_springs_have_no_regressor() {
    let s = CoupledSprings::exact();
    assert_eq!(s.regressor_parameters(), None);
    assert!(s.regressor_parameter_names().is_empty());
    let mut e = s.evaluator();
    let (q, qd) = ([1.0, 2.5], [0.0, 0.0]);
    let mut c = DMatrix::zeros(2, 2);
    let err = e.evaluate(&q, &qd, Terms::Coriolis(&mut c)).unwrap_err();
    assert_eq!(err, DomainError::no_regressor());
    let mut y = DMatrix::zeros(2, 1);
    let terms = Terms::Regressor {
        v: &qd,
        a: &qd,
        y: &mut y,
    };
    assert_eq!(
        e.evaluate(&q, &qd, terms).unwrap_err(),
        DomainError::no_regressor()
    );
}
