//! A model defined outside fpiac (this test crate links fpiac like any user
//! crate): implemented, registered with the Rust path of its type, used by
//! name in a graph file, and compiled. The compiled module checked in as
//! `tests/user_model/compiled.rs` holds the plant and the inverse dynamics
//! by the model's own type (`Plant<crate::CartPole, Const<2>, _>`), and
//! computes the engine's signals bit for bit.
//! `UPDATE_COMPILED=1 cargo test --test user_model` rewrites the module.

#[path = "common/counting.rs"]
mod counting;
#[rustfmt::skip]
#[path = "user_model/compiled.rs"]
mod compiled;

use counting::{allocations, count_this_thread};
use fpiac::engine::{Graph, Kernel, ParamInfo, ParamProblem};
use fpiac::models::{DomainError, Dynamics, Model, Terms, registered_models, rust_path};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

const GRAPH: &str = "tests/user_model/cart_pole.ron";
const MODULE: &str = "tests/user_model/compiled.rs";

/// A pole of mass `pole` at the end of a massless rod of length `length`,
/// hinged on a cart of mass `cart` that moves along a horizontal rail:
/// `q = [x, theta]`, the cart's position (m) and the pole's angle from the
/// downward vertical (rad). With `c = cos theta`, `s = sin theta`,
/// `mc = cart`, `mp = pole`, `l = length`:
///
/// ```text
/// M = [[mc + mp, mp l c], [mp l c, mp l^2]]
/// h = [-mp l s thetad^2, mp g l s]
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CartPole {
    cart: f64,
    pole: f64,
    length: f64,
    g: f64,
}

#[typetag::serde]
impl Model for CartPole {
    fn dof(&self) -> usize {
        2
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        [
            ("cart", self.cart),
            ("pole", self.pole),
            ("length", self.length),
        ]
        .into_iter()
        .filter(|(_, v)| !(v.is_finite() && *v > 0.0))
        .map(|(name, v)| ParamProblem::new(name, format!("must be positive, got {v}")))
        .collect()
    }
}

impl Dynamics for CartPole {
    type Workspace = ();

    fn workspace(&self) {}

    fn evaluate(
        &self,
        _: &mut (),
        q: &[f64],
        qd: &[f64],
        terms: Terms<'_>,
    ) -> Result<(), DomainError> {
        let (s, c) = q[1].sin_cos();
        let (mc, mp, l) = (self.cart, self.pole, self.length);
        let mass = |m: &mut DMatrix<f64>| {
            m.copy_from_slice(&[mc + mp, mp * l * c, mp * l * c, mp * l * l]);
        };
        let bias = |h: &mut [f64]| {
            h[0] = -mp * l * s * qd[1] * qd[1];
            h[1] = mp * self.g * l * s;
        };
        match terms {
            Terms::Mass(m) => mass(m),
            Terms::Bias(h) => bias(h),
            Terms::MassAndBias(m, h) => {
                mass(m);
                bias(h);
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

fpiac::register_model!(
    CartPole,
    path: "crate::CartPole",
    summary: "a pole hinged on a cart on a horizontal rail (a user's model)",
    coordinates: "x the cart's position (m), theta the pole's angle from the downward vertical (rad)",
    gravity: "down: theta = 0 is the pole hanging",
    domain: "no restriction",
    params: [
        ParamInfo::new("cart", "kg", "> 0", "the cart's mass"),
        ParamInfo::new("pole", "kg", "> 0", "the pole's mass, at its end"),
        ParamInfo::new("length", "m", "> 0", "the pole's length"),
        ParamInfo::new("g", "m/s^2", "finite", "gravitational acceleration"),
    ],
    example: r#"{"CartPole": (cart: 1.0, pole: 0.2, length: 0.5, g: 9.81)}"#,
);

#[test]
fn the_registration_declares_the_path_and_lists_the_model() {
    let m: Box<dyn Model> =
        ron::from_str(r#"{"CartPole": (cart: 1.0, pole: 0.2, length: 0.5, g: 9.81)}"#).unwrap();
    assert_eq!(rust_path(m.as_ref()), Some("crate::CartPole"));
    let info = registered_models()
        .into_iter()
        .find(|i| i.name == "CartPole")
        .unwrap();
    assert_eq!(info.rust_path, "crate::CartPole");
    let arm: Box<dyn Model> = Box::new(fpiac::models::Arm3::exact());
    assert_eq!(rust_path(arm.as_ref()), Some("fpiac::models::Arm3"));
}

#[test]
fn the_checked_in_module_is_up_to_date_and_holds_the_model_by_its_type() {
    let code = fpiac::codegen::module_source(GRAPH.as_ref()).unwrap();
    for field in [
        "fpiac::blocks::InverseDynamics<crate::CartPole, fpiac::dims::Const<2>, S",
        "fpiac::blocks::Plant<crate::CartPole, fpiac::dims::Const<2>, S",
    ] {
        assert!(code.contains(field), "{field} not in\n{code}");
    }
    if std::env::var("UPDATE_COMPILED").is_ok_and(|v| v == "1") {
        std::fs::write(MODULE, &code).unwrap();
        return;
    }
    let have = std::fs::read_to_string(MODULE).unwrap();
    assert!(
        have == code,
        "{MODULE} is not what fpiac::codegen::module_source({GRAPH}) writes: UPDATE_COMPILED=1 cargo test --test user_model"
    );
}

#[test]
fn the_compiled_user_model_computes_the_engines_signals_without_allocating() {
    let mut engine = Graph::load(GRAPH).unwrap().build().unwrap();
    let mut sim = engine.clone();
    let mut kernel = compiled::Compiled::new(&sim).unwrap();
    engine.run().unwrap();
    sim.run_kernel(&mut kernel).unwrap();
    assert!(engine.log().rows() > 1000);
    assert_eq!(engine.log().to_csv(), sim.log().to_csv());
    sim.reset();
    kernel.reset();
    sim.set_recording(false);
    sim.step_kernel(&mut kernel).unwrap();
    count_this_thread();
    let before = allocations();
    sim.run_kernel(&mut kernel).unwrap();
    assert_eq!(allocations() - before, 0);
}
