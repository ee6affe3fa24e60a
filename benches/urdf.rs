//! Cost of the rigid-body dynamics of the shipped robots (`robots/*.urdf`):
//! `M` by CRBA, `h` by RNEA, both at once (what `Plant` calls) and the
//! inverse dynamics `M qdd + h` by one RNEA pass (what `InverseDynamics`
//! calls when every coordinate is prescribed), the Coriolis matrix `C` and
//! the regressor `Y`, in ns per call at fixed random states; and the per-cycle cost of the UR5 graphs
//! (`graphs/ur5_*.ron`, logging off). `docs/ROBOTS.md` compares the
//! numbers with Pinocchio's, measured on the same machine
//! (`scripts/time_pinocchio.py`).
//!
//! `cargo bench --bench urdf`

use divan::Bencher;
use divan::counter::ItemsCount;
use fpiac::engine::Graph;
use fpiac::models::rigid_body::{crba, rnea};
use fpiac::models::{Dynamics, Model, Terms, Urdf};
use nalgebra::DMatrix;

fn main() {
    divan::main();
}

const ROBOTS: [&str; 5] = ["ur5", "panda", "kinova", "xarm7", "z1"];

/// The robot and a state, fixed per robot (not all zeros).
fn robot(name: &str) -> (Urdf, Vec<f64>, Vec<f64>) {
    let path = format!("{}/robots/{name}.urdf", env!("CARGO_MANIFEST_DIR"));
    let u = Urdf::from_file(path).unwrap();
    let n = u.dof();
    let q = (0..n).map(|i| 0.3 + 0.41 * i as f64).collect();
    let qd = (0..n).map(|i| 0.7 - 0.23 * i as f64).collect();
    (u, q, qd)
}

/// `M(q)` by CRBA (the joint transforms included).
#[divan::bench(args = ROBOTS)]
fn mass_matrix_crba(bencher: Bencher, name: &str) {
    let (u, q, _) = robot(name);
    let n = u.dof();
    let tree = u.tree();
    let mut d = tree.data();
    let mut m = DMatrix::zeros(n, n);
    bencher.bench_local(|| {
        tree.joint_transforms(divan::black_box(&q), &mut d);
        crba(tree, &mut d, &mut m);
    });
}

/// `h(q, qd)` by RNEA (the joint transforms included).
#[divan::bench(args = ROBOTS)]
fn bias_rnea(bencher: Bencher, name: &str) {
    let (u, q, qd) = robot(name);
    let tree = u.tree();
    let mut d = tree.data();
    let mut h = vec![0.0; u.dof()];
    bencher.bench_local(|| {
        tree.joint_transforms(divan::black_box(&q), &mut d);
        rnea(tree, &mut d, divan::black_box(&qd), None, &mut h);
    });
}

/// `M` and `h` at once through the `Model` trait with a workspace.
#[divan::bench(args = ROBOTS)]
fn mass_and_bias(bencher: Bencher, name: &str) {
    let (u, q, qd) = robot(name);
    let n = u.dof();
    let mut ws = u.workspace();
    let mut m = DMatrix::zeros(n, n);
    let mut h = vec![0.0; n];
    bencher.bench_local(|| {
        let terms = Terms::MassAndBias(&mut m, &mut h);
        u.evaluate(&mut ws, divan::black_box(&q), &qd, terms)
            .unwrap();
    });
}

/// `tau = M qdd + h` by one RNEA pass through the `Model` trait.
#[divan::bench(args = ROBOTS)]
fn inverse_dynamics(bencher: Bencher, name: &str) {
    let (u, q, qd) = robot(name);
    let n = u.dof();
    let qdd: Vec<f64> = (0..n).map(|i| 1.0 - 0.3 * i as f64).collect();
    let mut ws = u.workspace();
    let mut tau = vec![0.0; n];
    bencher.bench_local(|| {
        let terms = Terms::InverseDynamics {
            qdd: &qdd,
            tau: &mut tau,
        };
        u.evaluate(&mut ws, divan::black_box(&q), &qd, terms)
            .unwrap();
    });
}

/// The Coriolis matrix `C(q, qd)` through the `Model` trait
/// ([`Terms::Coriolis`]: `n` reference passes).
#[divan::bench(args = ROBOTS)]
fn coriolis_matrix(bencher: Bencher, name: &str) {
    let (u, q, qd) = robot(name);
    let n = u.dof();
    let mut ws = u.workspace();
    let mut c = DMatrix::zeros(n, n);
    bencher.bench_local(|| {
        let terms = Terms::Coriolis(&mut c);
        u.evaluate(&mut ws, divan::black_box(&q), &qd, terms)
            .unwrap();
    });
}

/// Slotine and Li's regressor `Y(q, qd, v, a)` (`n x 10 n`) through the
/// `Model` trait ([`Terms::Regressor`]).
#[divan::bench(args = ROBOTS)]
fn regressor(bencher: Bencher, name: &str) {
    let (u, q, qd) = robot(name);
    let n = u.dof();
    let v: Vec<f64> = (0..n).map(|i| 0.2 + 0.17 * i as f64).collect();
    let a: Vec<f64> = (0..n).map(|i| 1.0 - 0.3 * i as f64).collect();
    let mut ws = u.workspace();
    let mut y = DMatrix::zeros(n, 10 * n);
    bencher.bench_local(|| {
        let terms = Terms::Regressor {
            v: &v,
            a: &a,
            y: &mut y,
        };
        u.evaluate(&mut ws, divan::black_box(&q), &qd, terms)
            .unwrap();
    });
}

/// A full run of a UR5 graph, logging off; the throughput line gives
/// cycles per second.
#[divan::bench(args = ["ur5_fpiac", "ur5_passive_wrist"], sample_count = 20, sample_size = 1)]
fn graph_cycle(bencher: Bencher, name: &str) {
    let path = format!("{}/graphs/{name}.ron", env!("CARGO_MANIFEST_DIR"));
    let mut sim = Graph::load(&path).unwrap().build().unwrap();
    sim.set_recording(false);
    sim.run().unwrap();
    bencher
        .counter(ItemsCount::new(sim.cycles()))
        .bench_local(|| {
            sim.reset();
            sim.run().unwrap();
        });
}
