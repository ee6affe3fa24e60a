//! `Plant`: a mechanical model integrated over its period by Euler (the
//! paper's), semi-implicit Euler or RK4, in one or more substeps.

use super::integrator::{Dynamics, Integrator, Stages, Step, not_finite_input};
use crate::blocks::{all_finite, copy_values};
use crate::dims::{self, Vectors};
use crate::engine::{
    Block, Cycle, Fault, FromPrepared, InputPort, Inputs, Kind, OutputPort, Outputs, ParamProblem,
    PortProblem, RunTime, Setup, Signal, Structure, StructureSource,
};
use crate::models::{Model, check_indices, check_model};
use nalgebra::Dyn;
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

/// The plant (docs/SPECIFICATION.md §4.5): a [`Model`] `M(q) qdd + h(q, qd) = B u` with its
/// *exact* parameters. `B` puts component `i` of `u` on coordinate
/// `actuated[i]`; the other coordinates get no force.
///
/// Each update advances the state over the plant's period `T` (the graph's
/// `dt`, times the plant's rate) by `substeps` steps of its `integrator`
/// with `u(k)` held (see [`Integrator`] for the methods). With the default,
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
/// model's mass matrix is diagonal ([`Model::diagonal_mass`]; the same
/// values).
///
/// A domain error of the model (a spring length `<= 0`), a singular mass
/// matrix or a non-finite input, acceleration or next state is a [`Fault`]
/// naming the problem, and the substep (and RK4 stage) where there are
/// several (the engine adds the block, the cycle and the time); the state
/// is then left unchanged.
///
/// - Parameters: `model` (a [`Model`], e.g. `{"Arm3": (...)}`), `actuated`
///   (0-based indices of the actuated coordinates, distinct), `q0`, `qd0`
///   (initial state, one value per coordinate), `integrator` (`Euler`,
///   `SemiImplicitEuler` or `Rk4`; default `Euler`), `substeps` (>= 1,
///   default 1).
/// - Inputs: `u` (force, one component per actuated coordinate; no input if
///   `actuated` is empty).
/// - Outputs: `q` (position), `qd` (velocity), `qdd` (acceleration), each of
///   the model's dimension `n`, none feedthrough.
/// - State: `q`, `qd`, and `qdd` of the previous period.
///
/// `Plant` alone is the engine's form, `Plant<dyn Model, Dyn, RunTime>`:
/// any model, sizes and method known at run time. A compiled graph holds
/// `Plant<M, Const<n>, S>` ([`Block::type_args`], [`FromPrepared`]): the
/// model's type `M` and its dimension fixed, so that the model's methods
/// and the solve are called statically and the state is on the stack, and
/// its structure `S` fixed (a [`PlantStructure`]: `actuated`, the method
/// and the substeps), so that the loop over `actuated` has known indices and
/// the method's branches are decided by the compiler; the same code, so the
/// same values bit for bit.
#[derive(Debug, Serialize, Deserialize)]
#[serde(
    deny_unknown_fields,
    bound(
        serialize = "Box<M>: Serialize",
        deserialize = "Box<M>: Deserialize<'de>"
    )
)]
pub struct Plant<
    M: Model + ?Sized = dyn Model,
    D: Vectors = Dyn,
    S: Structure<PlantStructure<'static>> = RunTime,
> {
    /// The model, with its exact parameters.
    pub model: Box<M>,
    /// Indices (0-based) of the actuated coordinates, in the order of `u`.
    pub actuated: Vec<usize>,
    /// Initial coordinates `q(0)`.
    pub q0: Vec<f64>,
    /// Initial velocities `qd(0)`.
    pub qd0: Vec<f64>,
    /// The integration method.
    #[serde(default)]
    pub integrator: Integrator,
    /// Steps of the method per period (>= 1).
    #[serde(default = "one")]
    pub substeps: usize,
    /// State: coordinates `q(k)`.
    #[serde(skip, default = "dims::empty::<D>")]
    pub q: D::Vector,
    /// State: velocities `qd(k)`.
    #[serde(skip, default = "dims::empty::<D>")]
    pub qd: D::Vector,
    /// State: the acceleration of the previous period (zeros at `k = 0`).
    #[serde(skip, default = "dims::empty::<D>")]
    pub qdd: D::Vector,
    #[serde(skip)]
    dynamics: Dynamics<D>,
    #[serde(skip)]
    stages: Stages<D>,
    /// Two buffer pairs the substeps alternate between.
    #[serde(skip, default = "empty_pairs::<D>")]
    next: [(D::Vector, D::Vector); 2],
    #[serde(skip)]
    period: f64,
    /// The length of one substep, `period / substeps` (set with `period`).
    #[serde(skip)]
    step: f64,
    #[serde(skip)]
    fixed: PhantomData<S>,
}

/// The structure of a [`Plant`]: its actuated coordinates, its integration
/// method and its substeps per period. The engine's plant reads it from
/// its parameters; a compiled graph fixes it ([`Structure`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlantStructure<'a> {
    /// The actuated coordinates, in the order of `u`.
    pub actuated: &'a [usize],
    /// The integration method.
    pub integrator: Integrator,
    /// Steps of the method per period.
    pub substeps: usize,
}

/// `S`'s structure when it fixes one, else the one of these parameters.
#[inline(always)]
fn structure_of<S: Structure<PlantStructure<'static>>>(
    actuated: &[usize],
    integrator: Integrator,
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

/// The unprepared `next` buffers.
fn empty_pairs<D: Vectors>() -> [(D::Vector, D::Vector); 2] {
    [
        (dims::empty::<D>(), dims::empty::<D>()),
        (dims::empty::<D>(), dims::empty::<D>()),
    ]
}

impl<M: Model + ?Sized, D: Vectors, S: Structure<PlantStructure<'static>>> Clone for Plant<M, D, S>
where
    Box<M>: Clone,
{
    fn clone(&self) -> Self {
        Plant {
            model: self.model.clone(),
            actuated: self.actuated.clone(),
            q0: self.q0.clone(),
            qd0: self.qd0.clone(),
            integrator: self.integrator,
            substeps: self.substeps,
            q: self.q.clone(),
            qd: self.qd.clone(),
            qdd: self.qdd.clone(),
            dynamics: self.dynamics.clone(),
            stages: self.stages.clone(),
            next: self.next.clone(),
            period: self.period,
            step: self.step,
            fixed: PhantomData,
        }
    }
}

fn one() -> usize {
    1
}

impl Plant {
    /// A plant of `model` actuated on the coordinates `actuated`, starting
    /// at `q0`, `qd0`, integrated by one Euler step per period.
    pub fn new(model: Box<dyn Model>, actuated: Vec<usize>, q0: Vec<f64>, qd0: Vec<f64>) -> Self {
        Plant {
            model,
            actuated,
            q0,
            qd0,
            integrator: Integrator::Euler,
            substeps: 1,
            q: Vec::new(),
            qd: Vec::new(),
            qdd: Vec::new(),
            dynamics: Dynamics::default(),
            stages: Stages::default(),
            next: Default::default(),
            period: 0.0,
            step: 0.0,
            fixed: PhantomData,
        }
    }

    /// The same plant integrated by `substeps` steps of `integrator` per
    /// period.
    pub fn with_integrator(mut self, integrator: Integrator, substeps: usize) -> Self {
        self.integrator = integrator;
        self.substeps = substeps;
        self
    }
}

impl<M: Model + ?Sized, D: Vectors, S: Structure<PlantStructure<'static>>> Plant<M, D, S> {
    /// The plant's structure: `S`'s when fixed, else read from its
    /// parameters.
    #[inline(always)]
    pub fn structure(&self) -> PlantStructure<'_> {
        structure_of::<S>(&self.actuated, self.integrator, self.substeps)
    }

    /// Several steps of the method over one period with `u` held; the
    /// result in `self.next[last]`, which is returned.
    #[inline(always)]
    fn substeps(&mut self, u: &[f64]) -> Result<usize, Fault> {
        let st = structure_of::<S>(&self.actuated, self.integrator, self.substeps);
        let (n, h) = (st.substeps, self.step);
        let mut step = Step {
            model: self.model.as_ref(),
            actuated: st.actuated,
            u,
            dynamics: &mut self.dynamics,
            stages: &mut self.stages,
        };
        let [a, b] = &mut self.next;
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
            self.q.as_ref(),
            self.qd.as_ref(),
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

    /// Restores the initial state ([`Block::reset`]).
    #[inline]
    pub fn reset(&mut self) {
        self.q.as_mut().copy_from_slice(&self.q0);
        self.qd.as_mut().copy_from_slice(&self.qd0);
        self.qdd.as_mut().fill(0.0);
    }

    /// The outputs `q`, `qd`, `qdd` ([`Block::output`]).
    #[inline(always)]
    pub fn output(&mut self, _: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        copy_values(y.get_mut(0), self.q.as_ref());
        copy_values(y.get_mut(1), self.qd.as_ref());
        copy_values(y.get_mut(2), self.qdd.as_ref());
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
        let (q, qd) = &mut self.next[last];
        let st = structure_of::<S>(&self.actuated, self.integrator, self.substeps);
        if st.integrator == Integrator::Euler && st.substeps == 1 {
            // the paper's: the acceleration of the one Euler step
            std::mem::swap(&mut self.qdd, &mut self.stages.a1);
        } else {
            // the mean acceleration over the period
            let old = self.qd.as_ref();
            for ((a, new), old) in self.qdd.as_mut().iter_mut().zip(qd.as_ref()).zip(old) {
                *a = (new - old) / self.period;
            }
        }
        std::mem::swap(&mut self.q, q);
        std::mem::swap(&mut self.qd, qd);
        Ok(())
    }
}

impl<M: Model + 'static, D: Vectors, S: Structure<PlantStructure<'static>>> FromPrepared<Plant>
    for Plant<M, D, S>
{
    fn from_prepared(p: Plant) -> Result<Self, String> {
        let n = p.model.dof();
        dims::check::<D>("the plant's dimension (its model's dof)", n)?;
        if let Some(fixed) = S::FIXED
            && fixed != p.structure()
        {
            return Err(format!(
                "the plant's structure is {:?}, compiled for {fixed:?}: regenerate with `fpiac compile`",
                p.structure()
            ));
        }
        let model = crate::models::downcast::<M>(p.model)?;
        let v = |what: &str, x: &[f64]| D::from_slice(&format!("the plant's {what}"), x);
        Ok(Plant {
            actuated: p.actuated,
            q0: p.q0,
            qd0: p.qd0,
            integrator: p.integrator,
            substeps: p.substeps,
            q: v("q", &p.q)?,
            qd: v("qd", &p.qd)?,
            qdd: v("qdd", &p.qdd)?,
            // scratch space only: made again, with the solver, for `D`
            dynamics: Dynamics::new(model.as_ref()),
            stages: p.stages.resized(n, p.integrator)?,
            next: [
                (v("q", &p.next[0].0)?, v("qd", &p.next[0].1)?),
                (v("q", &p.next[1].0)?, v("qd", &p.next[1].1)?),
            ],
            period: p.period,
            step: p.step,
            model,
            fixed: PhantomData,
        })
    }
}

#[typetag::serde]
impl Block for Plant {
    fn inputs(&self) -> Vec<InputPort> {
        if self.actuated.is_empty() {
            return Vec::new();
        }
        vec![InputPort::typed(
            "u",
            Signal::new(self.actuated.len(), Kind::Force),
        )]
    }

    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        let n = self.model.dof();
        Ok(vec![
            OutputPort::state("q", Some(Signal::new(n, Kind::Position))),
            OutputPort::state("qd", Some(Signal::new(n, Kind::Velocity))),
            OutputPort::state("qdd", Some(Signal::new(n, Kind::Acceleration))),
        ])
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        let n = self.model.dof();
        check_model(self.model.as_ref(), &mut p);
        check_indices("actuated", &self.actuated, n, &mut p);
        if self.substeps == 0 {
            p.push(ParamProblem::new(
                "substeps",
                "must be at least 1 (steps of the integrator per period)",
            ));
        }
        let mut state_ok = true;
        for (name, v) in [("q0", &self.q0), ("qd0", &self.qd0)] {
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
            if let Err(e) = self.model.bias(&self.q0, &self.qd0, &mut h) {
                p.push(ParamProblem::new(
                    "q0",
                    format!("is outside the model's domain: {e}"),
                ));
            }
        }
        p
    }

    fn prepare(&mut self, setup: &Setup<'_>) -> Result<(), String> {
        let n = self.model.dof();
        self.period = setup.dt;
        self.step = if self.substeps == 1 {
            self.period
        } else {
            self.period / self.substeps as f64
        };
        self.q = vec![0.0; n];
        self.qd = vec![0.0; n];
        self.qdd = vec![0.0; n];
        self.next = [(vec![0.0; n], vec![0.0; n]), (vec![0.0; n], vec![0.0; n])];
        self.dynamics = Dynamics::new(self.model.as_ref());
        self.stages = Stages::new(n, self.integrator);
        self.reset();
        Ok(())
    }

    crate::blocks::generic_cycle!();

    /// `<M, Const<n>>` for fpiac's own models ([`crate::models::type_path`]).
    fn type_args(&self) -> Option<String> {
        let model = crate::models::type_path(self.model.as_ref())?;
        Some(format!("<{model}, {}>", dims::fixed(self.model.dof())))
    }

    /// [`PlantStructure`]: `actuated`, the method and the substeps (with
    /// [`Block::type_args`]: a model of fpiac's own).
    fn structure_source(&self) -> Option<StructureSource> {
        self.type_args()?;
        let st = self.structure();
        Some(StructureSource {
            type_path: "fpiac::blocks::PlantStructure<'static>".into(),
            value: format!(
                "fpiac::blocks::PlantStructure {{ actuated: &{:?}, integrator: fpiac::blocks::Integrator::{:?}, substeps: {} }}",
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
