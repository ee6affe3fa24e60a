//! How a [`Plant`](super::Plant) advances its state over one period: the
//! integration methods and their workspace.
//!
//! Over its period `T` (the graph's `dt`, times the plant's rate) a plant
//! takes `substeps` steps of length `h = T / substeps` of its method, with
//! the input `u` held (zero-order hold). With the state `(q, qd)` and the
//! acceleration `a(q, qd) = M(q)^-1 (B u - h(q, qd))`, one step is:
//!
//! ```text
//! Euler (the paper's):   q+ = q + h qd,          qd+ = qd + h a(q, qd)
//! SemiImplicitEuler:     qd+ = qd + h a(q, qd),  q+  = q + h qd+
//! Rk4 (classical):       k1 = a(q, qd)
//!                        k2 = a(q + h/2 qd,  qd + h/2 k1)
//!                        k3 = a(q + h/2 v2,  qd + h/2 k2)   with v2 = qd + h/2 k1
//!                        k4 = a(q + h v3,    qd + h k3)     with v3 = qd + h/2 k2
//!                        q+  = q  + h/6 (qd + 2 v2 + 2 v3 + v4),  v4 = qd + h k3
//!                        qd+ = qd + h/6 (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! Euler and semi-implicit Euler are of order 1, RK4 of order 4
//! (`tests/blocks/plant.rs` measures it).

use crate::blocks::all_finite;
use crate::engine::Fault;
use crate::linalg::LinearSolver;
use crate::models::{Model, Workspace};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The integration method of a plant (default `Euler`, as in the paper).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Integrator {
    /// Explicit Euler: the position advances with the old velocity.
    #[default]
    Euler,
    /// Semi-implicit (symplectic) Euler: the velocity first, then the
    /// position with the new velocity.
    SemiImplicitEuler,
    /// The classical fourth-order Runge-Kutta method.
    Rk4,
}

/// The acceleration `a(q, qd) = M(q)^-1 (B u - h(q, qd))` of a model, with
/// the mass matrix and solver prepared once.
#[derive(Debug, Clone, Default)]
pub(crate) struct Dynamics {
    m: DMatrix<f64>,
    solver: LinearSolver,
    /// The model's scratch space ([`Model::workspace`]).
    workspace: Workspace,
}

impl Dynamics {
    /// The workspace for `model`.
    pub fn new(model: &dyn Model) -> Self {
        let n = model.dof();
        Dynamics {
            m: DMatrix::zeros(n, n),
            solver: if model.diagonal_mass() {
                LinearSolver::diagonal(n)
            } else {
                LinearSolver::new(n)
            },
            workspace: model.workspace(),
        }
    }

    /// Writes `a(q, qd)` with the input `u` on the coordinates `actuated`
    /// into `acc`. A domain error, a singular mass matrix or a non-finite
    /// acceleration is a fault.
    #[allow(clippy::too_many_arguments)]
    pub fn acceleration(
        &mut self,
        model: &dyn Model,
        actuated: &[usize],
        q: &[f64],
        qd: &[f64],
        u: &[f64],
        acc: &mut [f64],
    ) -> Result<(), Fault> {
        // acc = B u - h
        model
            .mass_and_bias_in(&mut self.workspace, q, qd, &mut self.m, acc)
            .map_err(|e| Fault::new(e.message))?;
        for a in acc.iter_mut() {
            *a = -*a;
        }
        for (&i, &ui) in actuated.iter().zip(u) {
            acc[i] += ui;
        }
        if let Err(e) = self.solver.solve(&mut self.m, acc) {
            return Err(singular(q, e));
        }
        if !all_finite(acc) {
            return Err(not_finite_acceleration(q, qd, u, acc));
        }
        Ok(())
    }
}

/// Buffers of one integration step, allocated once for `n` coordinates.
#[derive(Debug, Clone, Default)]
pub(crate) struct Stages {
    /// The acceleration at the step's start (Euler's only one).
    pub a1: Vec<f64>,
    a2: Vec<f64>,
    a3: Vec<f64>,
    a4: Vec<f64>,
    v2: Vec<f64>,
    v3: Vec<f64>,
    v4: Vec<f64>,
    stage_q: Vec<f64>,
}

impl Stages {
    /// Buffers for `n` coordinates and `method` (RK4 needs its stages).
    pub fn new(n: usize, method: Integrator) -> Self {
        let rk = if method == Integrator::Rk4 { n } else { 0 };
        Stages {
            a1: vec![0.0; n],
            a2: vec![0.0; rk],
            a3: vec![0.0; rk],
            a4: vec![0.0; rk],
            v2: vec![0.0; rk],
            v3: vec![0.0; rk],
            v4: vec![0.0; rk],
            stage_q: vec![0.0; rk],
        }
    }
}

/// What one step needs: the model, the held input, the workspace.
pub(crate) struct Step<'a> {
    pub model: &'a dyn Model,
    pub actuated: &'a [usize],
    pub u: &'a [f64],
    pub dynamics: &'a mut Dynamics,
    pub stages: &'a mut Stages,
}

impl Step<'_> {
    /// One step of length `h` of `method` from `(q, qd)` into
    /// `(next_q, next_qd)`.
    pub fn take(
        &mut self,
        method: Integrator,
        h: f64,
        q: &[f64],
        qd: &[f64],
        next_q: &mut [f64],
        next_qd: &mut [f64],
    ) -> Result<(), Fault> {
        let (model, act, u) = (self.model, self.actuated, self.u);
        let s = &mut *self.stages;
        match method {
            Integrator::Euler => {
                self.dynamics
                    .acceleration(model, act, q, qd, u, &mut s.a1)?;
                for i in 0..q.len() {
                    next_q[i] = q[i] + h * qd[i];
                    next_qd[i] = qd[i] + h * s.a1[i];
                }
            }
            Integrator::SemiImplicitEuler => {
                self.dynamics
                    .acceleration(model, act, q, qd, u, &mut s.a1)?;
                for i in 0..q.len() {
                    next_qd[i] = qd[i] + h * s.a1[i];
                    next_q[i] = q[i] + h * next_qd[i];
                }
            }
            Integrator::Rk4 => {
                let half = 0.5 * h;
                let stage = |n: usize| move |f: Fault| Fault::new(format!("RK4 stage {n}: {f}"));
                self.dynamics
                    .acceleration(model, act, q, qd, u, &mut s.a1)
                    .map_err(stage(1))?;
                for i in 0..q.len() {
                    s.stage_q[i] = q[i] + half * qd[i];
                    s.v2[i] = qd[i] + half * s.a1[i];
                }
                self.dynamics
                    .acceleration(model, act, &s.stage_q, &s.v2, u, &mut s.a2)
                    .map_err(stage(2))?;
                for i in 0..q.len() {
                    s.stage_q[i] = q[i] + half * s.v2[i];
                    s.v3[i] = qd[i] + half * s.a2[i];
                }
                self.dynamics
                    .acceleration(model, act, &s.stage_q, &s.v3, u, &mut s.a3)
                    .map_err(stage(3))?;
                for i in 0..q.len() {
                    s.stage_q[i] = q[i] + h * s.v3[i];
                    s.v4[i] = qd[i] + h * s.a3[i];
                }
                self.dynamics
                    .acceleration(model, act, &s.stage_q, &s.v4, u, &mut s.a4)
                    .map_err(stage(4))?;
                let sixth = h / 6.0;
                for i in 0..q.len() {
                    next_q[i] = q[i] + sixth * (qd[i] + 2.0 * s.v2[i] + 2.0 * s.v3[i] + s.v4[i]);
                    next_qd[i] =
                        qd[i] + sixth * (s.a1[i] + 2.0 * s.a2[i] + 2.0 * s.a3[i] + s.a4[i]);
                }
            }
        }
        if !(all_finite(next_q) && all_finite(next_qd)) {
            return Err(not_finite_state(next_q, next_qd));
        }
        Ok(())
    }
}

/// The first non-finite component of `v`, as `name[i] = value`.
fn non_finite(name: &str, v: &[f64]) -> Option<String> {
    v.iter()
        .position(|x| !x.is_finite())
        .map(|i| format!("{name}[{i}] = {}", v[i]))
}

#[cold]
fn singular(q: &[f64], e: crate::linalg::Singular) -> Fault {
    Fault::new(format!(
        "the mass matrix at q = {q:?} cannot be inverted: {e}"
    ))
}

#[cold]
fn not_finite_acceleration(q: &[f64], qd: &[f64], u: &[f64], acc: &[f64]) -> Fault {
    let s = non_finite("qdd", acc).unwrap_or_default();
    Fault::new(format!(
        "the acceleration {s} is not finite (q = {q:?}, qd = {qd:?}, u = {u:?})"
    ))
}

#[cold]
fn not_finite_state(q: &[f64], qd: &[f64]) -> Fault {
    let s = non_finite("q", q)
        .or_else(|| non_finite("qd", qd))
        .unwrap_or_default();
    Fault::new(format!("the next state {s} is not finite"))
}

/// The first non-finite component of the input, as a fault.
#[cold]
pub(crate) fn not_finite_input(u: &[f64]) -> Fault {
    let s = non_finite("u", u).unwrap_or_default();
    Fault::new(format!("input {s} is not finite"))
}
