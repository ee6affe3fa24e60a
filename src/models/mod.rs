//! Mechanical models (docs/SPECIFICATION.md §4.4), shared by plants and by the controller's
//! model blocks.
//!
//! A model of `n` degrees of freedom gives the mass matrix `M(q)` (symmetric
//! positive definite) and the bias `h(q, qd)` of
//!
//! ```text
//! M(q) qdd + h(q, qd) = tau
//! ```
//!
//! The same model code serves the *exact* plant and the *approximate*
//! controller model; only the parameter values differ. Models are
//! `Box<dyn Model>` in graph files, externally tagged with `typetag`:
//! `model: {"Arm3": (l2: 1.0, l3: 2.0, m2: 10.0, m3: 20.0, g: 9.81, theta: 50.0)}`.
//! A crate outside fpiac adds a model by implementing [`Model`] with
//! `#[typetag::serde]`, and lists it in `fpiac models` with
//! [`crate::register_model!`] (parameters with units and valid ranges,
//! coordinates, gravity, an example).
//!
//! - [`Arm3`]: the 3-DOF arm of Eq. 8 (Table 1).
//! - [`CoupledSprings`]: the coupled non-linear springs of Eqs. 11-14 (Table 3).
//! - [`PlanarArm`]: a serial planar arm of `N` links (for cost measurements).
//! - [`Urdf`]: a robot described in URDF (fixed base, kinematic tree),
//!   `M` by the composite-rigid-body algorithm and `h` by recursive
//!   Newton-Euler ([`rigid_body`]).

mod arm3;
mod coupled_springs;
mod planar_arm;
mod registry;
pub mod rigid_body;
#[cfg(feature = "urdf")]
pub mod urdf;
mod workspace;

pub use arm3::Arm3;
pub use coupled_springs::{CoupledSprings, spring_force, spring_stiffness};
pub use planar_arm::{LinkMass, PlanarArm};
pub use registry::{ModelInfo, registered_models};
#[cfg(feature = "urdf")]
pub use urdf::{LinkOverride, Urdf};
pub use workspace::{MassAndBias, Workspace, WorkspaceData};

use crate::engine::ParamProblem;
use nalgebra::DMatrix;
use std::fmt;

/// A point `(q, qd)` outside a model's domain (a spring length `<= 0`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DomainError {
    /// What is outside the domain, with its value.
    pub message: String,
}

impl DomainError {
    /// A domain error with the given message.
    pub fn new(message: impl Into<String>) -> Self {
        DomainError {
            message: message.into(),
        }
    }
}

impl fmt::Display for DomainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for DomainError {}

/// A mechanical model `M(q) qdd + h(q, qd) = tau` of [`Model::dof`] degrees
/// of freedom.
///
/// The evaluation methods write into buffers of the right size (allocated by
/// the caller once) and must not allocate on success.
#[typetag::serde]
pub trait Model: ModelClone + fmt::Debug + Send + Sync {
    /// Number of degrees of freedom `n`.
    fn dof(&self) -> usize;

    /// Checks parameter values (positive masses and lengths, finite values).
    /// Parameter names are the model's own (`m1`); blocks holding a model
    /// prefix them with `model.`.
    fn check_parameters(&self) -> Vec<ParamProblem>;

    /// Writes the mass matrix `M(q)` into `m` (`n x n`; every entry is
    /// written). `q` has `n` components.
    fn mass_matrix(&self, q: &[f64], m: &mut DMatrix<f64>) -> Result<(), DomainError>;

    /// Writes the bias `h(q, qd)` (Coriolis, centrifugal, gravity, spring
    /// and damping terms) into `h` (`n` components).
    fn bias(&self, q: &[f64], qd: &[f64], h: &mut [f64]) -> Result<(), DomainError>;

    /// [`Model::mass_matrix`] and [`Model::bias`] at one point, with the
    /// same values and the same errors as the two calls in that order (the
    /// default makes them). A model whose two share work (the arm's sines
    /// and cosines) overrides it to do that work once; `Plant` and
    /// `InverseDynamics` call this, one dynamic call instead of two.
    #[inline]
    fn mass_and_bias(
        &self,
        q: &[f64],
        qd: &[f64],
        m: &mut DMatrix<f64>,
        h: &mut [f64],
    ) -> Result<(), DomainError> {
        self.mass_matrix(q, m)?;
        self.bias(q, qd, h)
    }

    /// Whether `M(q)` is diagonal at every `q` (default `false`). Blocks
    /// then divide by the diagonal instead of eliminating: the same values,
    /// since Gaussian elimination with partial pivoting of a diagonal
    /// matrix is that division ([`crate::linalg::solve_diagonal`]).
    #[inline]
    fn diagonal_mass(&self) -> bool {
        false
    }

    /// Whether `M(q)` is one matrix for every `q` and
    /// [`Model::mass_matrix`] never fails (default `false`). Blocks then
    /// evaluate it once, when they are prepared, and call only
    /// [`Model::bias`] in the cycle: the same values, since `M` is the same
    /// (`CoupledSprings`: `diag(m1, m2)`).
    #[inline]
    fn constant_mass(&self) -> bool {
        false
    }

    /// A configuration inside the model's domain, where load-time checks
    /// evaluate the mass matrix (for instance whether a choice of prescribed
    /// and actuated coordinates can be solved for). Default: `q = 0`.
    fn reference_state(&self) -> Vec<f64> {
        vec![0.0; self.dof()]
    }

    /// The names of the coordinates, in order (a URDF model's movable
    /// joints). Default: `q1`, `q2`, ... as in the paper.
    fn coordinates(&self) -> Vec<String> {
        (1..=self.dof()).map(|i| format!("q{i}")).collect()
    }

    /// A workspace for the `_in` evaluations below, made once by the block
    /// that holds the model (Pinocchio's `Data`). Default: buffers for `M`
    /// and `h` ([`MassAndBias`]).
    fn workspace(&self) -> Workspace {
        Workspace::new(MassAndBias::new(self.dof()))
    }

    /// [`Model::mass_and_bias`] using `workspace` (made by
    /// [`Model::workspace`]) for scratch space, so that a model that needs
    /// some (a rigid-body tree) does not allocate. Default:
    /// [`Model::mass_and_bias`], bit for bit.
    #[inline]
    fn mass_and_bias_in(
        &self,
        workspace: &mut Workspace,
        q: &[f64],
        qd: &[f64],
        m: &mut DMatrix<f64>,
        h: &mut [f64],
    ) -> Result<(), DomainError> {
        let _ = workspace;
        self.mass_and_bias(q, qd, m, h)
    }

    /// Whether [`Model::inverse_dynamics`] is cheaper than building `M`
    /// and `h` (a recursive algorithm, `O(n)`); `InverseDynamics` then
    /// calls it when every coordinate is prescribed. Default `false`.
    fn recursive_inverse_dynamics(&self) -> bool {
        false
    }

    /// Inverse dynamics: writes `tau = M(q) qdd + h(q, qd)` into `tau`
    /// (`n` components). Default: `M` and `h` from
    /// [`Model::mass_and_bias`] into the workspace's [`MassAndBias`]
    /// buffers (temporary ones if it has none), then the product, summed
    /// as `h_r + M_r0 qdd_0 + M_r1 qdd_1 + ...`.
    fn inverse_dynamics(
        &self,
        workspace: &mut Workspace,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), DomainError> {
        let mut temporary;
        let b = match workspace.get_mut::<MassAndBias>() {
            Some(b) => b,
            None => {
                temporary = MassAndBias::new(self.dof());
                &mut temporary
            }
        };
        self.mass_and_bias(q, qd, &mut b.m, &mut b.h)?;
        for (r, t) in tau.iter_mut().enumerate() {
            let mut s = b.h[r];
            for (c, a) in qdd.iter().enumerate() {
                s += b.m[(r, c)] * a;
            }
            *t = s;
        }
        Ok(())
    }
}

/// Cloning of boxed models (blocks holding a model are cloned), and
/// recovering a boxed model's concrete type (a compiled graph holds its
/// blocks' models by type: [`downcast`]).
pub trait ModelClone {
    /// A boxed copy of this model.
    fn clone_box(&self) -> Box<dyn Model>;
    /// The model as [`Any`](std::any::Any), to ask for its type.
    fn as_any(&self) -> &dyn std::any::Any;
    /// The boxed model as [`Any`](std::any::Any), for
    /// [`Box::downcast`](Box::downcast) to its concrete type.
    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any>;
}

impl<T: Model + Clone + 'static> ModelClone for T {
    fn clone_box(&self) -> Box<dyn Model> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
    fn into_any(self: Box<Self>) -> Box<dyn std::any::Any> {
        self
    }
}

/// Evaluates `model`'s mass matrix into `m` (`n x n`) once, at its
/// [`Model::reference_state`], if it is constant ([`Model::constant_mass`]);
/// whether it did. A block then keeps `m` and calls only [`Model::bias`]
/// in the cycle.
pub(crate) fn constant_mass_into<M: Model + ?Sized>(model: &M, m: &mut DMatrix<f64>) -> bool {
    model.constant_mass() && model.mass_matrix(&model.reference_state(), m).is_ok()
}

/// The boxed model as its concrete type `M`, or an error naming both
/// types (for [`FromPrepared`](crate::engine::FromPrepared)).
pub fn downcast<M: Model + 'static>(model: Box<dyn Model>) -> Result<Box<M>, String> {
    if !model.as_any().is::<M>() {
        return Err(format!(
            "the model is {:?}, not a {}: regenerate with `fpiac compile`",
            model,
            std::any::type_name::<M>()
        ));
    }
    model
        .into_any()
        .downcast::<M>()
        .map_err(|_| format!("the model is not a {}", std::any::type_name::<M>()))
}

/// The Rust path of the model's type if it is one of fpiac's own
/// (`"fpiac::models::Arm3"`), for the generic arguments of a block that
/// holds it in a compiled graph ([`Block::type_args`](crate::engine::Block::type_args));
/// `None` for a model defined elsewhere (the block keeps `dyn Model`).
pub fn type_path(model: &dyn Model) -> Option<&'static str> {
    let any = model.as_any();
    if any.is::<Arm3>() {
        Some("fpiac::models::Arm3")
    } else if any.is::<CoupledSprings>() {
        Some("fpiac::models::CoupledSprings")
    } else if any.is::<PlanarArm>() {
        Some("fpiac::models::PlanarArm")
    } else {
        #[cfg(feature = "urdf")]
        if any.is::<Urdf>() {
            return Some("fpiac::models::Urdf");
        }
        None
    }
}

impl Clone for Box<dyn Model> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// Problems for a model parameter that must be finite and positive.
pub(crate) fn check_positive(name: &str, v: f64, what: &str, problems: &mut Vec<ParamProblem>) {
    if !v.is_finite() || v <= 0.0 {
        problems.push(ParamProblem::new(
            name,
            format!("must be positive and finite ({what}), got {v}"),
        ));
    }
}

/// A problem for a model parameter that must be finite.
pub(crate) fn check_finite(name: &str, v: f64, problems: &mut Vec<ParamProblem>) {
    if !v.is_finite() {
        problems.push(ParamProblem::new(name, format!("must be finite, got {v}")));
    }
}

/// The model's parameter problems, with names prefixed `model.` (as a block
/// holding the model in its `model` parameter reports them).
pub(crate) fn check_model(model: &dyn Model, problems: &mut Vec<ParamProblem>) {
    for p in model.check_parameters() {
        problems.push(ParamProblem::new(format!("model.{}", p.param), p.message));
    }
}

/// Problems for a list of 0-based coordinate indices of a model of `n`
/// degrees of freedom: each must be below `n` and none repeated.
pub(crate) fn check_indices(
    name: &str,
    indices: &[usize],
    n: usize,
    problems: &mut Vec<ParamProblem>,
) {
    for (i, &c) in indices.iter().enumerate() {
        if c >= n {
            problems.push(ParamProblem::new(
                name,
                format!(
                    "index {c} is out of range: the model has {n} coordinates, 0 to {} (indices are 0-based)",
                    n.saturating_sub(1)
                ),
            ));
        } else if indices[..i].contains(&c) {
            problems.push(ParamProblem::new(
                name,
                format!("index {c} appears more than once"),
            ));
        }
    }
}
