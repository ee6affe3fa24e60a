//! Tests of the mechanical models, mirroring `src/models`.

mod arm3;
mod coupled_springs;
mod planar_arm;
mod regressor;
mod urdf;

/// A small deterministic generator (splitmix64) for reproducible random
/// states: uniform in `[lo, hi)`.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

use fpiac::models::{Arm3, CoupledSprings, DomainError, Dynamics, LinkMass, PlanarArm, Terms};
use nalgebra::DMatrix;

/// [`Terms::Mass`] of `model` at `q` into `m`, with a workspace made for
/// the call.
pub fn mass_into<M: Dynamics>(
    model: &M,
    q: &[f64],
    m: &mut DMatrix<f64>,
) -> Result<(), DomainError> {
    model.evaluate(&mut model.workspace(), q, &[], Terms::Mass(m))
}

/// [`Terms::Bias`] of `model` at `(q, qd)` into `h`, with a workspace made
/// for the call.
pub fn bias_into<M: Dynamics>(
    model: &M,
    q: &[f64],
    qd: &[f64],
    h: &mut [f64],
) -> Result<(), DomainError> {
    model.evaluate(&mut model.workspace(), q, qd, Terms::Bias(h))
}

/// [`Terms::MassAndBias`] must give what [`Terms::Mass`] then
/// [`Terms::Bias`] give, bit for bit, errors included (the blocks ask for
/// it instead of the two).
fn check_mass_and_bias<M: Dynamics>(model: &M, states: &[(Vec<f64>, Vec<f64>)]) {
    let n = model.dof();
    let mut ws = model.workspace();
    for (q, qd) in states {
        let (mut m1, mut h1) = (DMatrix::from_element(n, n, 7.0), vec![7.0; n]);
        let (mut m2, mut h2) = (DMatrix::from_element(n, n, 7.0), vec![7.0; n]);
        let apart = mass_into(model, q, &mut m1).and_then(|()| bias_into(model, q, qd, &mut h1));
        let together = model.evaluate(&mut ws, q, qd, Terms::MassAndBias(&mut m2, &mut h2));
        assert_eq!(apart, together, "{model:?} at q = {q:?}");
        if apart.is_ok() {
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(m1.as_slice()), bits(m2.as_slice()), "M at q = {q:?}");
            assert_eq!(bits(&h1), bits(&h2), "h at q = {q:?}, qd = {qd:?}");
        }
    }
}

fn random_states(n: usize, lo: f64, hi: f64, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut r = Rng::new(seed);
    (0..200)
        .map(|_| {
            let q = (0..n).map(|_| r.uniform(lo, hi)).collect();
            let qd = (0..n).map(|_| r.uniform(-5.0, 5.0)).collect();
            (q, qd)
        })
        .collect()
}

#[test]
fn mass_and_bias_is_mass_matrix_then_bias() {
    check_mass_and_bias(&Arm3::exact(), &random_states(3, -7.0, 7.0, 1));
    check_mass_and_bias(&Arm3::approximate(), &random_states(3, -7.0, 7.0, 2));
    // the springs: inside the domain, and outside it (the bias's error)
    let mut springs = random_states(2, 0.1, 4.0, 3);
    springs.push((vec![2.0, 1.0], vec![0.0, 0.0]));
    springs.push((vec![-1.0, 1.0], vec![0.0, 0.0]));
    check_mass_and_bias(&CoupledSprings::exact(), &springs);
    let arm = PlanarArm::uniform(5, 1.0, 2.0, 9.81, LinkMass::Point);
    check_mass_and_bias(&arm, &random_states(5, -3.0, 3.0, 4));
}
