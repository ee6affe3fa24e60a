//! Any byte string as a URDF file: loaded as a model (with its own masses
//! and with every mass scaled), and where it loads, its M, h, g, C and
//! regressor evaluated at two states. Every error is formatted.

use fpiac::models::{Model, ModelObject, Urdf};
use nalgebra::DMatrix;

/// Runs one input; whether the file loaded as a model.
pub fn run(data: &[u8]) -> bool {
    let dir = super::scratch::write(&["robot.urdf"], &[("robot.urdf", data)]);
    let file = dir.join("robot.urdf");
    match Urdf::from_file(&file) {
        Ok(model) => {
            evaluate(&model);
            match model.clone().perturbed(1.3, &[]) {
                Ok(scaled) => evaluate(&scaled),
                Err(e) => {
                    let _ = e.to_string();
                }
            }
            true
        }
        Err(e) => {
            let _ = e.to_string();
            false
        }
    }
}

/// Evaluates every term the model has at `q = 0, qd = 0` and at a state with
/// every coordinate non-zero.
fn evaluate(model: &Urdf) {
    let _ = model.check_parameters();
    let _ = model.coordinates();
    let n = model.dof();
    if n > 64 {
        return;
    }
    let mut evaluator = model.evaluator();
    let theta = model.regressor_parameters();
    let _ = model.regressor_parameter_names();
    for s in [0.0, 0.7] {
        let q: Vec<f64> = (0..n).map(|i| s * (1.0 + i as f64 * 0.1)).collect();
        let qd: Vec<f64> = (0..n).map(|i| s * (0.5 - i as f64 * 0.2)).collect();
        let mut m = DMatrix::zeros(n, n);
        let mut h = vec![0.0; n];
        let _ = evaluator.mass_and_bias(&q, &qd, &mut m, &mut h);
        let _ = evaluator.bias(&q, &vec![0.0; n], &mut h);
        if let Some(theta) = &theta {
            let mut c = DMatrix::zeros(n, n);
            let _ = evaluator.coriolis(&q, &qd, &mut c);
            let mut y = DMatrix::zeros(n, theta.len());
            let _ = evaluator.regressor(&q, &qd, &qd, &q, &mut y);
        }
    }
}
