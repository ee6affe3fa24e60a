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
//! A model whose parameters `theta` enter its equations linearly
//! ([`Model::regressor_parameters`]: [`Arm3`], [`PlanarArm`], [`Urdf`])
//! also gives its Coriolis matrix `C(q, qd)` ([`Terms::Coriolis`]) and
//! Slotine and Li's regressor `Y(q, qd, v, a)` ([`Terms::Regressor`]), for
//! a reference velocity `v` and its derivative `a`:
//!
//! ```text
//! Y(q, qd, v, a) theta = M(q) a + C(q, qd) v + g(q)
//! C(q, qd) qd + g(q) = h(q, qd),   Mdot - 2C skew-symmetric
//! ```
//!
//! where `g(q)` is, for every model, `h(q, 0)` (there is no `Terms`
//! variant for it: ask for [`Terms::Bias`] at `qd = 0`). `Y` is `n x p`,
//! `p` the length of `theta`, whose components
//! [`Model::regressor_parameter_names`] names: `[Theta, m2, m3]` for
//! [`Arm3`], the masses for [`PlanarArm`], and for [`Urdf`] the 10
//! standard inertial parameters of every body in the tree's order,
//! `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]` in the
//! body's (joint's) frame with the inertia about its origin (Pinocchio's
//! `toDynamicParameters`; [`rigid_body`] has the recursion and the `C`,
//! Pinocchio's `computeCoriolisMatrix`). At `v = qd`, `a = qdd`,
//! `Y theta = M qdd + h`. [`CoupledSprings`] has none (its damping is no
//! Coriolis term and its rest lengths enter non-linearly): it answers
//! [`DomainError::no_regressor`].
//!
//! The same model code serves the *exact* plant and the *approximate*
//! controller model; only the parameter values differ. A model type
//! implements two traits: [`Model`], what it is (its size, its parameter
//! checks, the [`MassStructure`] that tells the blocks which solve its mass
//! matrix allows), and [`Dynamics`], how it evaluates: the type of its
//! scratch space ([`Dynamics::Workspace`], made once by the block that
//! holds the model) and one evaluation, [`Dynamics::evaluate`], of the
//! [`Terms`] asked for.
//!
//! Models are `Box<dyn Model>` in graph files, externally tagged with
//! `typetag`:
//! `model: {"Arm3": (l2: 1.0, l3: 2.0, m2: 10.0, m3: 20.0, g: 9.81, theta: 50.0)}`.
//! The engine's blocks evaluate such a model through the [`Evaluator`] it
//! makes once, when they are prepared (the model with a workspace of its
//! own type, so that no call downcasts); a compiled graph holds its
//! blocks' models by their concrete types ([`HeldModel`]).
//!
//! A crate outside fpiac adds a model by implementing [`Model`] (with
//! `#[typetag::serde]`) and [`Dynamics`], and registers it with
//! [`crate::register_model!`]: the Rust path of its type, by which a
//! compiled graph holds it ([`rust_path`]), and what `fpiac models` lists
//! (parameters with units and valid ranges, coordinates, gravity, an
//! example).
//!
//! - [`Arm3`]: the 3-DOF arm of Eq. 8 (Table 1).
//! - [`CoupledSprings`]: the coupled non-linear springs of Eqs. 11-14 (Table 3).
//! - [`PlanarArm`]: a serial planar arm of `N` links (for cost measurements).
//! - [`Urdf`]: a robot described in URDF (fixed base, kinematic tree),
//!   `M` by the composite-rigid-body algorithm and `h` by recursive
//!   Newton-Euler ([`rigid_body`]).

mod arm3;
mod arm3_regressor;
mod coupled_springs;
mod object;
mod planar_arm;
mod planar_arm_regressor;
mod registry;
pub mod rigid_body;
#[cfg(feature = "urdf")]
pub mod urdf;

pub use arm3::Arm3;
pub use coupled_springs::{CoupledSprings, spring_force, spring_stiffness};
pub use object::{Evaluator, HeldModel, ModelObject};
pub use planar_arm::{LinkMass, PlanarArm};
pub use registry::{ModelInfo, registered_models, rust_path};
#[cfg(feature = "urdf")]
pub use urdf::{LinkOverride, TreeError, TreeProblem, Urdf, UrdfError};

use crate::engine::FormError;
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

impl DomainError {
    /// The answer of a model without a recursive inverse dynamics to
    /// [`Terms::InverseDynamics`] (blocks ask for it only of
    /// [`MassStructure::Recursive`] models).
    #[cold]
    pub fn no_recursive_inverse_dynamics() -> Self {
        DomainError::new(
            "the model has no recursive inverse dynamics (its mass structure is not Recursive): \
             ask for M and h",
        )
    }

    /// The answer of a model without a regressor form to Terms::Regressor / Terms::Coriolis.
    #[cold]
    pub fn no_regressor() -> Self {
        DomainError::new(
            "the model has no regressor form (its parameters do not enter its equations \
             linearly): ask for M and h",
        )
    }
}

/// What one evaluation of a model writes ([`Dynamics::evaluate`]): `M(q)`,
/// `h(q, qd)`, both, or the inverse dynamics `M(q) qdd + h(q, qd)` of a
/// model that computes it without `M` ([`MassStructure::Recursive`]).
/// Buffers have the model's size `n` and every entry is written.
#[derive(Debug)]
pub enum Terms<'a> {
    /// The mass matrix `M(q)` (`n x n`; `qd` is not read).
    Mass(&'a mut DMatrix<f64>),
    /// The bias `h(q, qd)`: Coriolis, centrifugal, gravity, spring and
    /// damping terms (`n` components).
    Bias(&'a mut [f64]),
    /// `M(q)` and `h(q, qd)` at one point: the values and the error of
    /// [`Terms::Mass`] then [`Terms::Bias`], with the work they share done
    /// once (the arm's sines and cosines, a tree's transforms).
    MassAndBias(&'a mut DMatrix<f64>, &'a mut [f64]),
    /// `tau = M(q) qdd + h(q, qd)` by the model's own recursive algorithm
    /// (`O(n)`, without building `M`). Asked only of a model whose
    /// [`Model::mass_structure`] is [`MassStructure::Recursive`]; any other
    /// answers [`DomainError::no_recursive_inverse_dynamics`].
    InverseDynamics {
        /// The accelerations `qdd` (`n` components).
        qdd: &'a [f64],
        /// Where `tau` goes (`n` components).
        tau: &'a mut [f64],
    },
    /// The Coriolis matrix C(q, qd) (n x n) with Mdot - 2C skew-symmetric and
    /// C(q, qd) qd + g(q) = h(q, qd) (Pinocchio's computeCoriolisMatrix).
    Coriolis(&'a mut DMatrix<f64>),
    /// Slotine and Li's regressor: Y (n x p, p = theta's length) with
    /// Y(q, qd, v, a) theta = M(q) a + C(q, qd) v + g(q).
    Regressor {
        /// The reference velocity v (n components).
        v: &'a [f64],
        /// Its derivative a (n components).
        a: &'a [f64],
        /// Where Y goes (n x p, every entry written).
        y: &'a mut DMatrix<f64>,
    },
}

/// The structure of a model's mass matrix, which the blocks use to choose
/// their solve (each choice gives what the general one gives, bit for bit).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MassStructure {
    /// A dense `M(q)` that varies with `q`, evaluated in every cycle and
    /// solved by elimination.
    #[default]
    General,
    /// A general `M(q)`, and the model evaluates [`Terms::InverseDynamics`]
    /// by a recursive algorithm (a URDF tree's Newton-Euler pass):
    /// `InverseDynamics` calls it when every coordinate is prescribed.
    Recursive,
    /// `M(q)` diagonal at every `q`: blocks divide by the diagonal instead
    /// of eliminating, the same values, since Gaussian elimination with
    /// partial pivoting of a diagonal matrix is that division
    /// ([`crate::linalg::solve_diagonal`]).
    Diagonal,
    /// `M(q)` one matrix for every `q`, and evaluating [`Terms::Mass`]
    /// never fails: blocks evaluate it once, when they are prepared (at
    /// [`Model::reference_state`]), and ask only for [`Terms::Bias`] in the
    /// cycle.
    Constant,
    /// Both [`MassStructure::Diagonal`] and [`MassStructure::Constant`]
    /// (`CoupledSprings`: `diag(m1, m2)`).
    ConstantDiagonal,
}

impl MassStructure {
    /// Whether `M(q)` is diagonal at every `q`.
    #[inline]
    pub fn is_diagonal(self) -> bool {
        matches!(
            self,
            MassStructure::Diagonal | MassStructure::ConstantDiagonal
        )
    }

    /// Whether `M(q)` is the same matrix at every `q`.
    #[inline]
    pub fn is_constant(self) -> bool {
        matches!(
            self,
            MassStructure::Constant | MassStructure::ConstantDiagonal
        )
    }

    /// Whether the model evaluates [`Terms::InverseDynamics`].
    #[inline]
    pub fn is_recursive(self) -> bool {
        self == MassStructure::Recursive
    }
}

/// A mechanical model `M(q) qdd + h(q, qd) = tau` of [`Model::dof`] degrees
/// of freedom, as graph files and the engine hold it (`Box<dyn Model>`,
/// externally tagged with `typetag`): what the model is (its size, its
/// parameter checks, the structure of its mass matrix). How it evaluates
/// is its [`Dynamics`], which every model implements too; through
/// [`ModelObject`] (a supertrait implemented for every [`Dynamics`]) a
/// `dyn Model` makes its [`Evaluator`], once, and is cloned and downcast.
#[typetag::serde]
pub trait Model: ModelObject + fmt::Debug + Send + Sync {
    /// Number of degrees of freedom `n`.
    fn dof(&self) -> usize;

    /// Checks parameter values (positive masses and lengths, finite values).
    /// Parameter names are the model's own (`m1`); blocks holding a model
    /// prefix them with `model.`.
    fn check_parameters(&self) -> Vec<ParamProblem>;

    /// A warning (without `warning: `) to print before the model is
    /// evaluated when its size makes an evaluation slow or big (a URDF robot of thousands of bodies:
    /// `BIG_ROBOT_BODIES` of the `urdf` module); `None`, the default,
    /// for a model of a few coordinates.
    fn size_warning(&self) -> Option<String> {
        None
    }

    /// The structure of `M(q)` (default [`MassStructure::General`]).
    #[inline]
    fn mass_structure(&self) -> MassStructure {
        MassStructure::General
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

    /// [`Terms::MassAndBias`] at `(q, qd)` by an [`Evaluator`] made for
    /// this one call: a convenience for tools and tests (it allocates);
    /// blocks make their evaluator or workspace once.
    fn mass_and_bias(
        &self,
        q: &[f64],
        qd: &[f64],
        m: &mut DMatrix<f64>,
        h: &mut [f64],
    ) -> Result<(), DomainError> {
        self.evaluator().mass_and_bias(q, qd, m, h)
    }

    /// The parameter vector theta of the regressor form (Terms::Regressor), in the model's
    /// units, or None when the model's parameters do not enter its equations linearly
    /// (then Terms::Regressor and Terms::Coriolis answer DomainError::no_regressor()).
    fn regressor_parameters(&self) -> Option<Vec<f64>> {
        None
    }

    /// The names of theta's components, in order (empty when there is none), e.g.
    /// "upper_arm_link.m", "upper_arm_link.mc_x", ..., "upper_arm_link.I_zz", or "theta", "m2".
    fn regressor_parameter_names(&self) -> Vec<String> {
        Vec::new()
    }
}

/// How a [`Model`] evaluates: the type of its scratch space, made once
/// from its parameters ([`Dynamics::Workspace`], Pinocchio's `Data` next to
/// its `Model`), and one evaluation path, [`Dynamics::evaluate`], that
/// writes the [`Terms`] asked for. A compiled graph calls it statically on
/// the model's type; the engine through the model's [`Evaluator`].
pub trait Dynamics: Model + Clone + 'static {
    /// The scratch space of [`Dynamics::evaluate`] (`()` when it needs
    /// none; a rigid-body tree's per-body transforms, velocities, forces
    /// and composite inertias).
    type Workspace: Clone + fmt::Debug + Send + Sync + 'static;

    /// A workspace for [`Dynamics::evaluate`], made once by whoever
    /// evaluates (a block, when it is prepared); this is where a model may
    /// allocate.
    fn workspace(&self) -> Self::Workspace;

    /// A workspace for [`Terms::Regressor`] as well, when the regressor
    /// needs more room than the other terms (a URDF robot's `n x n` motion
    /// subspaces); by default [`Dynamics::workspace`].
    fn regressor_workspace(&self) -> Self::Workspace {
        self.workspace()
    }

    /// Writes the `terms` asked for at `(q, qd)` (`n` components each;
    /// `qd` is not read for [`Terms::Mass`]), using `workspace` (made by
    /// this model's [`Dynamics::workspace`]) for scratch space. Must not
    /// allocate on success. A point outside the model's domain is a
    /// [`DomainError`].
    fn evaluate(
        &self,
        workspace: &mut Self::Workspace,
        q: &[f64],
        qd: &[f64],
        terms: Terms<'_>,
    ) -> Result<(), DomainError>;
}

/// Evaluates `model`'s mass matrix into `m` (`n x n`) once, at its
/// [`Model::reference_state`], with `evaluator` (the model's), if it is
/// constant ([`MassStructure::is_constant`]); whether it did. A block then
/// keeps `m` and asks only for [`Terms::Bias`] in the cycle.
pub(crate) fn constant_mass_into(
    model: &dyn Model,
    evaluator: &mut dyn Evaluator,
    m: &mut DMatrix<f64>,
) -> bool {
    model.mass_structure().is_constant() && evaluator.mass(&model.reference_state(), m).is_ok()
}

/// The boxed model as its concrete type `M`, or an error naming both
/// types (for [`FromPrepared`](crate::engine::FromPrepared)).
pub fn downcast<M: Dynamics>(model: Box<dyn Model>) -> Result<M, FormError> {
    let other = |model: &dyn std::fmt::Debug| FormError::Model {
        model: format!("{model:?}"),
        expected: std::any::type_name::<M>(),
    };
    if !model.as_any().is::<M>() {
        return Err(other(&model));
    }
    let shown = format!("{model:?}");
    model
        .into_any()
        .downcast::<M>()
        .map(|m| *m)
        .map_err(|_| other(&shown))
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

/// The model's [`Model::size_warning`] as the warning of a block holding
/// it in its `model` parameter ([`crate::engine::Block::size_warnings`]).
pub(crate) fn model_size_warnings(model: &dyn Model) -> Vec<ParamProblem> {
    model
        .size_warning()
        .map(|w| ParamProblem::new("model", w))
        .into_iter()
        .collect()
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
