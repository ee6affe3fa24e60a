//! Tests of `src/models/urdf/` and `src/models/rigid_body/`: URDFs of the
//! paper's arm and of planar chains give the hand-written models, and the
//! rigid-body invariants hold on the shipped robots.

use super::{Rng, bias_into, mass_into};
use fpiac::models::{Arm3, Dynamics, LinkMass, Model, PlanarArm, Terms, Urdf};
use nalgebra::DMatrix;
use proptest::prelude::*;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Writes `text` to a fresh file in the temporary folder and loads it.
fn urdf(name: &str, text: &str) -> Urdf {
    let dir = std::env::temp_dir().join(format!("fpiac-urdf-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let k = COUNT.fetch_add(1, Ordering::Relaxed);
    let path: PathBuf = dir.join(format!("{name}-{k}.urdf"));
    std::fs::write(&path, text).unwrap();
    Urdf::from_file(&path).unwrap()
}

fn link(name: &str, mass: f64, com: [f64; 3], i: [f64; 3]) -> String {
    format!(
        "<link name=\"{name}\"><inertial><origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>\
         <mass value=\"{mass}\"/><inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/>\
         </inertial></link>\n",
        com[0], com[1], com[2], i[0], i[1], i[2]
    )
}

fn joint(name: &str, parent: &str, child: &str, xyz: [f64; 3], axis: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"revolute\"><origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>\
         <parent link=\"{parent}\"/><child link=\"{child}\"/><axis xyz=\"{axis}\"/>\
         <limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>\n",
        xyz[0], xyz[1], xyz[2]
    )
}

/// The paper's arm: `q1` about the vertical axis (base inertia `Theta`),
/// `q2`, `q3` in the vertical plane from the horizontal (axis `-y`), link
/// 2 a point mass at its midpoint and link 3 a mass `m3` on its axis at
/// `d3` from the elbow with moment of inertia `i3` about its centre of mass.
/// The base is a flat disk (moments `Theta/2, Theta/2, Theta`: a rigid
/// body's satisfy the triangle inequality); it turns about `z` only, so
/// only `Theta` enters `M` and `h`.
fn arm3_urdf(a: &Arm3, d3: f64, i3: f64) -> String {
    let mut s = String::from("<robot name=\"arm3\">\n<link name=\"world\"/>\n");
    s += &link(
        "base",
        1.0,
        [0.0; 3],
        [a.theta / 2.0, a.theta / 2.0, a.theta],
    );
    s += &link("link2", a.m2, [a.l2 / 2.0, 0.0, 0.0], [0.0; 3]);
    s += &link("link3", a.m3, [d3, 0.0, 0.0], [0.0, i3, i3]);
    s += &joint("q1", "world", "base", [0.0; 3], "0 0 1");
    s += &joint("q2", "base", "link2", [0.0; 3], "0 -1 0");
    s += &joint("q3", "link2", "link3", [a.l2, 0.0, 0.0], "0 -1 0");
    s + "</robot>\n"
}

fn mass<M: Dynamics>(m: &M, q: &[f64]) -> DMatrix<f64> {
    let n = m.dof();
    let mut out = DMatrix::zeros(n, n);
    mass_into(m, q, &mut out).unwrap();
    out
}

fn bias<M: Dynamics>(m: &M, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let mut h = vec![0.0; m.dof()];
    bias_into(m, q, qd, &mut h).unwrap();
    h
}

/// `|a - b| <= tol * max(1, max |b|)` entry by entry.
fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    let scale = b.iter().fold(1.0_f64, |s, x| s.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * scale,
            "{what}[{i}]: {x} vs {y} (scale {scale})"
        );
    }
}

fn states(n: usize, count: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut r = Rng::new(seed);
    (0..count)
        .map(|_| {
            let q = (0..n).map(|_| r.uniform(-4.0, 4.0)).collect();
            let qd = (0..n).map(|_| r.uniform(-3.0, 3.0)).collect();
            (q, qd)
        })
        .collect()
}

/// Eq. 8's kinetic energy is that of a rigid link 3 whose centre of mass
/// is at `L3/4` from the elbow, with moment of inertia `3 m3 L3^2 / 16`
/// about it (so `m3 L3^2/4` about the elbow): with no gravity, that URDF
/// gives `Arm3`'s `M` and `h` (Coriolis and centrifugal terms) to 1e-12.
#[test]
fn arm3_urdf_gives_eq8_mass_matrix_and_velocity_terms() {
    for a in [Arm3::exact(), Arm3::approximate()] {
        let u = urdf(
            "arm3_kinetic",
            &arm3_urdf(&a, a.l3 / 4.0, 3.0 * a.m3 * a.l3 * a.l3 / 16.0),
        )
        .with_gravity([0.0; 3])
        .unwrap();
        let flat = Arm3 {
            g: 0.0,
            ..a.clone()
        };
        assert_eq!(u.coordinates(), ["q1", "q2", "q3"]);
        for (q, qd) in states(3, 300, 1) {
            assert_close(
                mass(&u, &q).as_slice(),
                mass(&flat, &q).as_slice(),
                1e-12,
                "M",
            );
            assert_close(&bias(&u, &q, &qd), &bias(&flat, &q, &qd), 1e-12, "h");
        }
    }
}

/// Eq. 8's potential is that of point masses at the link midpoints: that
/// URDF gives `Arm3`'s gravity terms `h(q, 0)` to 1e-12, and with the
/// kinetic URDF above the whole `h(q, qd)`. (No rigid body gives both:
/// the kinetic energy has link 3's first moment `m3 L3/4`, the potential
/// `m3 L3/2`.)
#[test]
fn arm3_urdf_gives_eq8_gravity_terms_and_the_whole_bias() {
    for a in [Arm3::exact(), Arm3::approximate()] {
        let midpoints = urdf("arm3_midpoints", &arm3_urdf(&a, a.l3 / 2.0, 0.0))
            .with_gravity([0.0, 0.0, -a.g])
            .unwrap();
        let kinetic = urdf(
            "arm3_kinetic",
            &arm3_urdf(&a, a.l3 / 4.0, 3.0 * a.m3 * a.l3 * a.l3 / 16.0),
        )
        .with_gravity([0.0; 3])
        .unwrap();
        for (q, qd) in states(3, 300, 2) {
            let zero = [0.0; 3];
            assert_close(
                &bias(&midpoints, &q, &zero),
                &bias(&a, &q, &zero),
                1e-12,
                "g(q)",
            );
            let sum: Vec<f64> = bias(&kinetic, &q, &qd)
                .iter()
                .zip(bias(&midpoints, &q, &zero))
                .map(|(x, y)| x + y)
                .collect();
            assert_close(&sum, &bias(&a, &q, &qd), 1e-12, "h");
        }
    }
}

/// What the midpoint masses change in `M`: Eq. 8 halves the coupling
/// terms of link 3's first moment, `M - M_Eq8 = (m3 L2 L3 / 2)
/// [[c2 c23, 0, 0], [0, c3, c3/2], [0, c3/2, 0]]`.
#[test]
fn arm3_midpoint_masses_differ_from_eq8_by_the_halved_coupling() {
    let a = Arm3::exact();
    let u = urdf("arm3_midpoints", &arm3_urdf(&a, a.l3 / 2.0, 0.0));
    for (q, _) in states(3, 100, 3) {
        let k = a.m3 * a.l2 * a.l3 / 2.0;
        let (c2, c3, c23) = (q[1].cos(), q[2].cos(), (q[1] + q[2]).cos());
        let want = DMatrix::from_row_slice(
            3,
            3,
            &[
                k * c2 * c23,
                0.0,
                0.0,
                0.0,
                k * c3,
                k * c3 / 2.0,
                0.0,
                k * c3 / 2.0,
                0.0,
            ],
        );
        let diff = mass(&u, &q) - mass(&a, &q);
        assert_close(diff.as_slice(), want.as_slice(), 1e-12, "M - M_Eq8");
    }
}

/// A planar chain in the `x`-`z` plane (axes `-y`, angles from the
/// horizontal), point masses at the link ends or uniform rods.
fn planar_urdf(a: &PlanarArm) -> String {
    let mut s = String::from("<robot name=\"planar\">\n<link name=\"world\"/>\n");
    let mut parent = "world".to_string();
    let mut at = 0.0;
    for (i, (&l, &m)) in a.lengths.iter().zip(&a.masses).enumerate() {
        let (com, rod) = match a.link_mass {
            LinkMass::Point => (l, 0.0),
            LinkMass::Rod => (l / 2.0, m * l * l / 12.0),
        };
        let name = format!("link{i}");
        s += &link(&name, m, [com, 0.0, 0.0], [0.0, rod, rod]);
        s += &joint(&format!("j{i}"), &parent, &name, [at, 0.0, 0.0], "0 -1 0");
        parent = name;
        at = l;
    }
    s + "</robot>\n"
}

#[test]
fn planar_chain_urdf_gives_planar_arm() {
    for n in [1, 2, 3, 5, 8, 12] {
        for link_mass in [LinkMass::Point, LinkMass::Rod] {
            let a = PlanarArm {
                lengths: (0..n).map(|i| 0.5 + 0.3 * i as f64).collect(),
                masses: (0..n).map(|i| 2.0 - 0.1 * i as f64).collect(),
                g: 9.81,
                link_mass,
            };
            let u = urdf(&format!("planar{n}"), &planar_urdf(&a));
            for (q, qd) in states(n, 50, 4 + n as u64) {
                assert_close(mass(&u, &q).as_slice(), mass(&a, &q).as_slice(), 1e-12, "M");
                assert_close(&bias(&u, &q, &qd), &bias(&a, &q, &qd), 1e-12, "h");
            }
        }
    }
}

fn robot(name: &str) -> Urdf {
    Urdf::from_file(format!("robots/{name}.urdf")).unwrap()
}

#[test]
fn shipped_robots_have_their_joints_in_file_order() {
    assert_eq!(
        robot("ur5").coordinates(),
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
    assert_eq!(robot("panda").dof(), 9);
    assert_eq!(robot("kinova").dof(), 6);
    assert_eq!(robot("xarm7").dof(), 7);
    assert_eq!(robot("z1").dof(), 7);
}

/// `mass_scale` scales `M` and `h` exactly (every mass and inertia
/// tensor, hence every term, by the same factor); a link's own mass
/// changes only what that link carries.
#[test]
fn mass_scale_and_link_overrides_perturb_the_model() {
    let exact = robot("ur5");
    let scaled = robot("ur5").perturbed(1.25, &[]).unwrap();
    let wrist = robot("ur5")
        .perturbed(1.0, &[("wrist_3_link", 0.5)])
        .unwrap();
    for (q, qd) in states(6, 20, 9) {
        let m = mass(&exact, &q);
        let ms = mass(&scaled, &q);
        assert_close(ms.as_slice(), (m.clone() * 1.25).as_slice(), 1e-14, "M");
        let h: Vec<f64> = bias(&exact, &q, &qd).iter().map(|x| x * 1.25).collect();
        assert_close(&bias(&scaled, &q, &qd), &h, 1e-14, "h");
        let mw = mass(&wrist, &q);
        assert!(
            (mw[(5, 5)] - m[(5, 5)]).abs() > 1e-6,
            "the wrist's own inertia changes"
        );
    }
    assert!(wrist.check_parameters().is_empty());
    let typo = robot("ur5")
        .perturbed(1.0, &[("wrist_9_link", 1.0)])
        .unwrap();
    let p = typo.check_parameters();
    assert_eq!(p.len(), 1);
    assert!(
        p[0].message.contains("`wrist_9_link` is not a link of"),
        "{}",
        p[0].message
    );
}

/// The robots' `M` and `h`, the shared-workspace and the recursive
/// inverse dynamics agree.
fn invariants(u: &Urdf, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let n = u.dof();
    let m = mass(u, q);
    // symmetric, exactly (CRBA writes both triangles from one value)
    assert_eq!(m, m.transpose());
    // positive definite
    assert!(
        m.clone().cholesky().is_some(),
        "M not positive definite at {q:?}"
    );
    // M and h at once with a workspace = each alone, bit for bit
    let mut ws = u.workspace();
    let (mut m2, mut h2) = (DMatrix::zeros(n, n), vec![0.0; n]);
    u.evaluate(&mut ws, q, qd, Terms::MassAndBias(&mut m2, &mut h2))
        .unwrap();
    assert_eq!(m, m2);
    let h = bias(u, q, qd);
    assert_eq!(h, h2);
    // RNEA(q, qd, qdd) = M qdd + h
    let mut tau = vec![0.0; n];
    u.evaluate(
        &mut ws,
        q,
        qd,
        Terms::InverseDynamics { qdd, tau: &mut tau },
    )
    .unwrap();
    let want: Vec<f64> = (0..n)
        .map(|r| h[r] + (0..n).map(|c| m[(r, c)] * qdd[c]).sum::<f64>())
        .collect();
    assert_close(&tau, &want, 1e-12, "RNEA - (M qdd + h)");
    // a fresh workspace gives the same
    let mut tau2 = vec![0.0; n];
    let tau2_terms = Terms::InverseDynamics {
        qdd,
        tau: &mut tau2,
    };
    u.evaluate(&mut u.workspace(), q, qd, tau2_terms).unwrap();
    assert_eq!(tau, tau2);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn rigid_body_invariants_hold_on_the_shipped_robots(
        which in 0usize..5,
        x in proptest::collection::vec(-3.0f64..3.0, 27),
    ) {
        let name = ["ur5", "panda", "kinova", "xarm7", "z1"][which];
        let u = robot(name);
        let n = u.dof();
        invariants(&u, &x[..n], &x[9..9 + n], &x[18..18 + n]);
    }
}

/// A model without a recursive algorithm answers an inverse dynamics asked
/// of it with an error (blocks ask it only of `Recursive` models), and its
/// mass structure says so.
#[test]
fn a_hand_written_model_has_no_recursive_inverse_dynamics() {
    let a = Arm3::exact();
    assert!(!a.mass_structure().is_recursive());
    assert!(robot("ur5").mass_structure().is_recursive());
    let mut tau = [0.0; 3];
    let terms = Terms::InverseDynamics {
        qdd: &[0.0; 3],
        tau: &mut tau,
    };
    let e = a
        .evaluate(&mut (), &[0.0; 3], &[0.0; 3], terms)
        .unwrap_err();
    assert!(e.message.contains("no recursive inverse dynamics"), "{e}");
}
