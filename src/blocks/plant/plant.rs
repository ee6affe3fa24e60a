//! `Plant`: a mechanical model integrated over its period by Euler (the
//! paper's), semi-implicit Euler or RK4, in one or more substeps.

use super::integrator::{
    Acceleration, PlantIntegrator, Stages, Step, constant_divisors, not_finite_input,
};
use crate::blocks::{all_finite, copy_values};
use crate::dims::{self, Vectors};
use crate::engine::FormError;
use crate::engine::{
    Block, CompiledForm, Cycle, Fault, FromPrepared, GenericArg, InputPort, Inputs, Kind,
    OutputPort, Outputs, ParamProblem, PortProblem, RunTime, RustType, Setup, Signal, Structure,
    StructureSource,
};
use crate::models::{Dynamics, HeldModel, Model, check_indices, check_model, model_size_warnings};
use nalgebra::Dyn;
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

/// The plant (docs/SPECIFICATION.md §4.5): a [`Model`] `M(q) qdd + h(q, qd) = B u` with its
/// *exact* parameters. `B` puts component `i` of `u` on coordinate
/// `actuated[i]`; the other coordinates get no force.
///
/// Each update advances the state over the plant's period `T` (the graph's
/// `dt`, times the plant's rate) by `substeps` steps of its `integrator`
/// with `u(k)` held (see [`PlantIntegrator`] for the methods). With the default,
/// one step of explicit Euler as in the paper, the update computes
///
/// ```text
/// qdd(k)   = M(q(k))^-1 (B u(k) - h(q(k), qd(k)))
/// q(k+1)   = q(k)  + T qd(k)        (the old velocity)
/// qd(k+1)  = qd(k) + T qdd(k)
/// ```
///
/// and the `qdd` output shows `qdd(k)` at cycle `k + 1`: the acceleration
/// produced by the previous cycle's input (zeros at `k = 0`). This is what
/// the adaptive deformation compares with the desired value (docs/SPECIFICATION.md §7). With
/// any other method or more substeps, `qdd` shows the mean acceleration over
/// the last period, `(qd(k) - qd(k-1)) / T` (zeros at `k = 0`). `M^-1` is
/// applied by [`crate::linalg::LinearSolver`], or by a division when the
/// model's mass matrix is diagonal
/// ([`MassStructure::is_diagonal`](crate::models::MassStructure::is_diagonal);
/// the same values), by a constant diagonal evaluated once when it is
/// also constant.
///
/// A domain error of the model (a spring length `<= 0`), a singular mass
/// matrix or a non-finite input, acceleration or next state is a [`Fault`]
/// naming the problem, and the substep (and RK4 stage) where there are
/// several (the engine adds the block, the cycle and the time); the state
/// is then left unchanged.
///
/// - Parameters ([`PlantParams`], the block's serialised form): `model` (a
///   [`Model`], e.g. `{"Arm3": (...)}`), `actuated`
///   (0-based indices of the actuated coordinates, distinct), `q0`, `qd0`
///   (initial state, one value per coordinate), `integrator` (`Euler`,
///   `SemiImplicitEuler` or `Rk4`; default `Euler`), `substeps` (>= 1,
///   default 1).
/// - Inputs: `u` (force, one component per actuated coordinate; no input if
///   `actuated` is empty).
/// - Outputs: `q` (position), `qd` (velocity), `qdd` (acceleration), each of
///   the model's dimension `n`, none feedthrough.
/// - State ([`PlantState`]): `q`, `qd`, and `qdd` of the previous period.
///
/// The block is four parts: its parameters, its state, the plan its
/// `prepare` derives (the period, the substep, a constant diagonal mass
/// matrix) and its scratch space (the model's workspace, `M` and its
/// solver, the integrator's stages), so that it derives `Clone` and a
/// compiled graph takes it over part by part.
///
/// `Plant` alone is the engine's form, `Plant<Box<dyn Model>, Dyn,
/// RunTime>`: any model (evaluated through the
/// [`Evaluator`](crate::models::Evaluator) it makes when the block is
/// prepared), sizes and method known at run time. A compiled graph holds
/// `Plant<M, Const<n>, S>` ([`CompiledForm::type_args`], [`FromPrepared`]): the
/// model's type `M` (its Rust path declared where it is registered) and its
/// dimension fixed, so that the model's evaluation and the solve are called
/// statically and the state is on the stack, and
/// its structure `S` fixed (a [`PlantStructure`]: `actuated`, the method
/// and the substeps), so that the loop over `actuated` has known indices and
/// the method's branches are decided by the compiler; the same code, so the
/// same values bit for bit.
#[derive(Debug, Clone)]
pub struct Plant<
    M: HeldModel = Box<dyn Model>,
    D: Vectors = Dyn,
    S: Structure<PlantStructure<'static>> = RunTime,
> {
    /// The parameters, as graph files write them.
    pub params: PlantParams<M>,
    /// The state.
    pub state: PlantState<D>,
    plan: Plan<D>,
    scratch: Scratch<M::Workspace, D>,
    fixed: PhantomData<S>,
}

/// The parameters of a [`Plant`]: its serialised form
/// (`{"Plant": (model: {"Arm3": (...)}, actuated: [0, 1], q0: [...],
/// qd0: [...])}`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(rename = "Plant", deny_unknown_fields)]
pub struct PlantParams<M = Box<dyn Model>> {
    /// The model, with its exact parameters.
    pub model: M,
    /// Indices (0-based) of the actuated coordinates, in the order of `u`.
    pub actuated: Vec<usize>,
    /// Initial coordinates `q(0)`.
    pub q0: Vec<f64>,
    /// Initial velocities `qd(0)`.
    pub qd0: Vec<f64>,
    /// The integration method.
    #[serde(default)]
    pub integrator: PlantIntegrator,
    /// Steps of the method per period (>= 1).
    #[serde(default = "one")]
    pub substeps: usize,
}

impl PlantParams {
    /// The same parameters with the model as its concrete type `M` (an
    /// error if it is another).
    pub fn downcast<M: Dynamics>(self) -> Result<PlantParams<M>, FormError> {
        Ok(PlantParams {
            model: crate::models::downcast::<M>(self.model)?,
            actuated: self.actuated,
            q0: self.q0,
            qd0: self.qd0,
            integrator: self.integrator,
            substeps: self.substeps,
        })
    }
}

/// The state of a [`Plant`] of dimension `D`.
#[derive(Debug, Clone)]
pub struct PlantState<D: Vectors = Dyn> {
    /// Coordinates `q(k)`.
    pub q: D::Vector,
    /// Velocities `qd(k)`.
    pub qd: D::Vector,
    /// The acceleration of the previous period (zeros at `k = 0`).
    pub qdd: D::Vector,
}

impl<D: Vectors> PlantState<D> {
    /// Zeros for `n` coordinates.
    fn zeros(n: usize) -> Self {
        PlantState {
            q: D::zeros(n),
            qd: D::zeros(n),
            qdd: D::zeros(n),
        }
    }

    /// The same values in vectors of dimension `E`.
    fn to_dim<E: Vectors>(&self) -> Result<PlantState<E>, FormError> {
        let v =
            |what: &str, x: &D::Vector| E::from_slice(&format!("the plant's {what}"), x.as_ref());
        Ok(PlantState {
            q: v("q", &self.q)?,
            qd: v("qd", &self.qd)?,
            qdd: v("qdd", &self.qdd)?,
        })
    }
}

/// What `prepare` derives from the parameters, the model and `dt`.
#[derive(Debug, Clone)]
struct Plan<D: Vectors> {
    /// The plant's period `T`.
    period: f64,
    /// The length of one substep, `period / substeps`.
    step: f64,
    /// The diagonal of a constant diagonal mass matrix whose pivot tests
    /// pass ([`constant_divisors`]).
    divisors: Option<D::Vector>,
}

impl<D: Vectors> Plan<D> {
    /// The same plan with vectors of dimension `E`.
    fn to_dim<E: Vectors>(&self) -> Result<Plan<E>, FormError> {
        Ok(Plan {
            period: self.period,
            step: self.step,
            divisors: match &self.divisors {
                Some(d) => Some(E::from_slice("the mass matrix's diagonal", d.as_ref())?),
                None => None,
            },
        })
    }
}

/// The scratch space of the update: every value is written before it is
/// read.
#[derive(Debug, Clone)]
struct Scratch<W, D: Vectors> {
    acceleration: Acceleration<W, D>,
    stages: Stages<D>,
    /// Two buffer pairs the substeps alternate between.
    next: [(D::Vector, D::Vector); 2],
}

impl<W, D: Vectors> Scratch<W, D> {
    /// For `n` coordinates, a mass matrix diagonal or not and `method`.
    fn new(workspace: W, n: usize, diagonal: bool, method: PlantIntegrator) -> Self {
        Scratch {
            acceleration: Acceleration::new(workspace, n, diagonal),
            stages: Stages::new(n, method),
            next: [(D::zeros(n), D::zeros(n)), (D::zeros(n), D::zeros(n))],
        }
    }
}

/// The structure of a [`Plant`]: its actuated coordinates, its integration
/// method and its substeps per period. The engine's plant reads it from
/// its parameters; a compiled graph fixes it ([`Structure`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlantStructure<'a> {
    /// The actuated coordinates, in the order of `u`.
    pub actuated: &'a [usize],
    /// The integration method.
    pub integrator: PlantIntegrator,
    /// Steps of the method per period.
    pub substeps: usize,
}

/// `S`'s structure when it fixes one, else the one of these parameters.
#[inline(always)]
fn structure_of<S: Structure<PlantStructure<'static>>>(
    actuated: &[usize],
    integrator: PlantIntegrator,
    substeps: usize,
) -> PlantStructure<'_> {
    match S::FIXED {
        Some(fixed) => fixed,
        None => PlantStructure {
            actuated,
            integrator,
            substeps,
        },
    }
}

fn one() -> usize {
    1
}

impl Plant {
    /// A plant of `model` actuated on the coordinates `actuated`, starting
    /// at `q0`, `qd0`, integrated by one Euler step per period.
    pub fn new(model: Box<dyn Model>, actuated: Vec<usize>, q0: Vec<f64>, qd0: Vec<f64>) -> Self {
        Plant::from_params(PlantParams {
            model,
            actuated,
            q0,
            qd0,
            integrator: PlantIntegrator::Euler,
            substeps: 1,
        })
    }

    /// The same plant integrated by `substeps` steps of `integrator` per
    /// period.
    pub fn with_integrator(mut self, integrator: PlantIntegrator, substeps: usize) -> Self {
        self.params.integrator = integrator;
        self.params.substeps = substeps;
        self
    }

    /// The plant of these parameters, not prepared.
    pub fn from_params(params: PlantParams) -> Self {
        let scratch = Scratch::new(params.model.make_workspace(), 0, false, params.integrator);
        Plant {
            params,
            state: PlantState::zeros(0),
            plan: Plan {
                period: 0.0,
                step: 0.0,
                divisors: None,
            },
            scratch,
            fixed: PhantomData,
        }
    }
}

/// The engine's form is serialised as its parameters.
impl Serialize for Plant {
    fn serialize<Z: serde::Serializer>(&self, s: Z) -> Result<Z::Ok, Z::Error> {
        self.params.serialize(s)
    }
}

/// The engine's form is read from its parameters, not prepared.
impl<'de> Deserialize<'de> for Plant {
    fn deserialize<Z: serde::Deserializer<'de>>(d: Z) -> Result<Self, Z::Error> {
        PlantParams::deserialize(d).map(Plant::from_params)
    }
}

impl<M: HeldModel, D: Vectors, S: Structure<PlantStructure<'static>>> Plant<M, D, S> {
    /// The plant's structure: `S`'s when fixed, else read from its
    /// parameters.
    #[inline(always)]
    pub fn structure(&self) -> PlantStructure<'_> {
        structure::<S, M>(&self.params)
    }

    /// Restores the initial state ([`Block::reset`]).
    #[inline]
    pub fn reset(&mut self) {
        let (s, p) = (&mut self.state, &self.params);
        s.q.as_mut().copy_from_slice(&p.q0);
        s.qd.as_mut().copy_from_slice(&p.qd0);
        s.qdd.as_mut().fill(0.0);
    }

    /// The outputs `q`, `qd`, `qdd` ([`Block::output`]).
    #[inline(always)]
    pub fn output(&mut self, _: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        copy_values(y.get_mut(0), self.state.q.as_ref());
        copy_values(y.get_mut(1), self.state.qd.as_ref());
        copy_values(y.get_mut(2), self.state.qdd.as_ref());
        Ok(())
    }

    /// Advances the state over one period ([`Block::update`]).
    #[inline(always)]
    pub fn update(&mut self, _: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        let u = if self.structure().actuated.is_empty() {
            &[][..]
        } else {
            u.get(0)
        };
        if !all_finite(u) {
            return Err(not_finite_input(u));
        }
        let last = self.substeps(u)?;
        let st = structure::<S, M>(&self.params);
        let (state, scratch) = (&mut self.state, &mut self.scratch);
        let (q, qd) = &mut scratch.next[last];
        if st.integrator == PlantIntegrator::Euler && st.substeps == 1 {
            // the paper's: the acceleration of the one Euler step
            std::mem::swap(&mut state.qdd, &mut scratch.stages.a1);
        } else {
            // the mean acceleration over the period
            let old = state.qd.as_ref();
            for ((a, new), old) in state.qdd.as_mut().iter_mut().zip(qd.as_ref()).zip(old) {
                *a = (new - old) / self.plan.period;
            }
        }
        std::mem::swap(&mut state.q, q);
        std::mem::swap(&mut state.qd, qd);
        Ok(())
    }

    /// Several steps of the method over one period from the state with
    /// `u` held; the result in `scratch.next[last]`, and `last` is
    /// returned.
    #[inline(always)]
    fn substeps(&mut self, u: &[f64]) -> Result<usize, Fault> {
        let st = structure::<S, M>(&self.params);
        let (n, h) = (st.substeps, self.plan.step);
        let s = &mut self.scratch;
        let mut step = Step {
            model: &self.params.model,
            actuated: st.actuated,
            u,
            divisors: &self.plan.divisors,
            acceleration: &mut s.acceleration,
            stages: &mut s.stages,
        };
        let [a, b] = &mut s.next;
        let named = |s: usize| {
            move |f: Fault| {
                if n == 1 {
                    f
                } else {
                    Fault::new(format!("substep {} of {n}: {f}", s + 1))
                }
            }
        };
        step.take(
            st.integrator,
            h,
            self.state.q.as_ref(),
            self.state.qd.as_ref(),
            a.0.as_mut(),
            a.1.as_mut(),
        )
        .map_err(named(0))?;
        for s in 1..n {
            let (from, to) = if s % 2 == 1 {
                (&*a, &mut *b)
            } else {
                (&*b, &mut *a)
            };
            step.take(
                st.integrator,
                h,
                from.0.as_ref(),
                from.1.as_ref(),
                to.0.as_mut(),
                to.1.as_mut(),
            )
            .map_err(named(s))?;
        }
        Ok((n - 1) % 2)
    }
}

/// The structure of a plant of parameters `params`: `S`'s when it fixes
/// one.
#[inline(always)]
fn structure<S: Structure<PlantStructure<'static>>, M>(
    params: &PlantParams<M>,
) -> PlantStructure<'_> {
    structure_of::<S>(&params.actuated, params.integrator, params.substeps)
}

impl<M: Dynamics, D: Vectors, S: Structure<PlantStructure<'static>>> FromPrepared<Plant>
    for Plant<M, D, S>
{
    /// The parameters with the model downcast to `M`, the state and the
    /// plan in vectors of dimension `D`, and scratch space for `M` and `D`.
    fn from_prepared(p: Plant) -> Result<Self, FormError> {
        let n = p.params.model.dof();
        dims::check::<D>("the plant's dimension (its model's dof)", n)?;
        if let Some(fixed) = S::FIXED
            && fixed != p.structure()
        {
            return Err(FormError::Structure {
                what: "the plant's",
                runtime: format!("{:?}", p.structure()),
                compiled: format!("{fixed:?}"),
            });
        }
        let diagonal = p.params.model.mass_structure().is_diagonal();
        let params = p.params.downcast::<M>()?;
        let scratch = Scratch::new(params.model.workspace(), n, diagonal, params.integrator);
        Ok(Plant {
            state: p.state.to_dim()?,
            plan: p.plan.to_dim()?,
            scratch,
            params,
            fixed: PhantomData,
        })
    }
}

#[typetag::serde]
impl Block for Plant {
    fn inputs(&self) -> Vec<InputPort> {
        if self.params.actuated.is_empty() {
            return Vec::new();
        }
        vec![InputPort::typed(
            "u",
            Signal::new(self.params.actuated.len(), Kind::Force),
        )]
    }

    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        let n = self.params.model.dof();
        Ok(vec![
            OutputPort::state("q", Some(Signal::new(n, Kind::Position))),
            OutputPort::state("qd", Some(Signal::new(n, Kind::Velocity))),
            OutputPort::state("qdd", Some(Signal::new(n, Kind::Acceleration))),
        ])
    }

    fn size_warnings(&self) -> Vec<ParamProblem> {
        model_size_warnings(self.params.model.as_ref())
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        let params = &self.params;
        let n = params.model.dof();
        check_model(params.model.as_ref(), &mut p);
        check_indices("actuated", &params.actuated, n, &mut p);
        if params.substeps == 0 {
            p.push(ParamProblem::new(
                "substeps",
                "must be at least 1 (steps of the integrator per period)",
            ));
        }
        let mut state_ok = true;
        for (name, v) in [("q0", &params.q0), ("qd0", &params.qd0)] {
            if v.len() != n {
                state_ok = false;
                p.push(ParamProblem::new(
                    name,
                    format!(
                        "has {} but the model has {}",
                        crate::engine::count(v.len(), "component"),
                        crate::engine::count(n, "coordinate")
                    ),
                ));
            }
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                state_ok = false;
                p.push(ParamProblem::new(name, format!("must be finite, got {x}")));
            }
        }
        // the initial state must be inside the model's domain
        if p.is_empty() && state_ok {
            let mut h = vec![0.0; n];
            let mut evaluator = params.model.evaluator();
            if let Err(e) = evaluator.bias(&params.q0, &params.qd0, &mut h) {
                p.push(ParamProblem::new(
                    "q0",
                    format!("is outside the model's domain: {e}"),
                ));
            } else if let Some(problem) = mass_not_definite(evaluator.as_mut(), &params.q0) {
                p.push(problem);
            }
        }
        p
    }

    fn prepare(&mut self, setup: &Setup<'_>) -> Result<(), ParamProblem> {
        let p = &self.params;
        let n = p.model.dof();
        let period = setup.dt;
        let mut workspace = p.model.make_workspace();
        self.plan = Plan {
            period,
            step: if p.substeps == 1 {
                period
            } else {
                period / p.substeps as f64
            },
            divisors: constant_divisors::<Dyn>(p.model.as_ref(), workspace.as_mut()),
        };
        let diagonal = p.model.mass_structure().is_diagonal();
        self.scratch = Scratch::new(workspace, n, diagonal, p.integrator);
        self.state = PlantState::zeros(n);
        self.reset();
        Ok(())
    }

    crate::blocks::generic_cycle!();

    /// Held as `Plant<M, Const<n>, S>` when its model's type is registered
    /// with its Rust path ([`crate::models::rust_path`]), else as it is
    /// (the model a `dyn Model`).
    fn compiled_form(&self) -> Option<&dyn CompiledForm> {
        crate::models::rust_path(self.params.model.as_ref()).map(|_| self as _)
    }
}

impl CompiledForm for Plant {
    /// `[M, Const<n>]` ([`crate::blocks::model_type_args`]).
    fn type_args(&self) -> Vec<GenericArg> {
        crate::blocks::model_type_args(self.params.model.as_ref())
    }

    /// [`PlantStructure`]: `actuated`, the method and the substeps.
    fn structure_source(&self) -> Option<StructureSource> {
        let st = self.structure();
        Some(StructureSource {
            ty: RustType::new(
                "fpiac::blocks::PlantStructure",
                vec![GenericArg::Lifetime("static")],
            ),
            value: format!(
                "fpiac::blocks::PlantStructure {{ actuated: &{:?}, integrator: fpiac::blocks::PlantIntegrator::{:?}, substeps: {} }}",
                st.actuated, st.integrator, st.substeps
            ),
        })
    }
}

crate::register_block!(
    Plant,
    "M(q) qdd + h(q, qd) = B u, integrated by Euler (default, as the paper), semi-implicit Euler or RK4 in substeps; qdd is the previous period's (docs/SPECIFICATION.md §4.5)",
    || Box::new(Plant::new(
        Box::new(crate::models::CoupledSprings::exact()),
        vec![0],
        vec![1.0, 2.5],
        vec![0.0, 0.0],
    )),
    params: [
        crate::engine::ParamInfo::new("model", "", "a valid model (see `fpiac models`)", "the model with its exact parameters, tagged: `{\"CoupledSprings\": (...)}`"),
        crate::engine::ParamInfo::new("actuated", "", "distinct, each below the model's dof (0-based); may be empty", "the coordinates the components of `u` act on, in order"),
        crate::engine::ParamInfo::new("q0", "m or rad", "one finite value per coordinate, inside the model's domain", "initial coordinates `q(0)`"),
        crate::engine::ParamInfo::new("qd0", "m/s or rad/s", "one finite value per coordinate", "initial velocities `qd(0)`"),
        crate::engine::ParamInfo::new("integrator", "", "Euler, SemiImplicitEuler or Rk4", "the integration method over each period").or("Euler"),
        crate::engine::ParamInfo::new("substeps", "", ">= 1", "steps of the integrator per period").or("1"),
    ],
    ports: "`u` has `actuated.len()` components (no input when `actuated` is empty); `q`, `qd`, `qdd` have the model's dof"
);

/// A problem when the model's `M(q0)` is not symmetric positive definite
/// (no Cholesky factor: a body without mass at the end of a chain, or an
/// impossible inertia), for the block's `q0`; the accelerations would not
/// exist.
fn mass_not_definite(
    evaluator: &mut dyn crate::models::Evaluator,
    q0: &[f64],
) -> Option<ParamProblem> {
    let n = q0.len();
    let mut m = nalgebra::DMatrix::zeros(n, n);
    evaluator.mass(q0, &mut m).ok()?;
    if m.iter().all(|x| x.is_finite()) && nalgebra::Cholesky::new(m.clone()).is_some() {
        return None;
    }
    let smallest = nalgebra::SymmetricEigen::new(m)
        .eigenvalues
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    Some(ParamProblem::new(
        "model",
        format!(
            "its mass matrix M(q0) at q0 = {q0:?} is not positive definite (smallest eigenvalue {smallest:e}): \
             the accelerations M(q)^-1 (tau - h) do not exist (a moving body without mass or inertia, or an impossible inertia)"
        ),
    ))
}
