//! `Plant`: a mechanical model integrated by explicit Euler.

use crate::blocks::{all_finite, copy_values};
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, Kind, OutputPort, Outputs, ParamProblem, PortProblem,
    Setup, Signal,
};
use crate::linalg::LinearSolver;
use crate::models::{Model, Workspace, check_indices, check_model};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The plant (SPEC §4.5): a [`Model`] `M(q) qdd + h(q, qd) = B u` with its
/// *exact* parameters, integrated by explicit Euler as in the paper. `B`
/// puts component `i` of `u` on coordinate `actuated[i]`; the other
/// coordinates get no force. Each cycle `k`, the update computes
///
/// ```text
/// qdd(k)   = M(q(k))^-1 (B u(k) - h(q(k), qd(k)))
/// q(k+1)   = q(k)  + dt qd(k)        (the old velocity)
/// qd(k+1)  = qd(k) + dt qdd(k)
/// ```
///
/// and stores `qdd(k)`, which the `qdd` output shows at cycle `k + 1`: the
/// acceleration produced by the previous cycle's input (zeros at `k = 0`).
/// This is what the adaptive deformation compares with the desired value
/// (SPEC §7). `M^-1` is applied by [`crate::linalg::LinearSolver`], or by a
/// division when the model's mass matrix is diagonal
/// ([`Model::diagonal_mass`]; the same values).
///
/// A domain error of the model (a spring length `<= 0`), a singular mass
/// matrix or a non-finite input, acceleration or next state is a [`Fault`]
/// naming the problem (the engine adds the block, the cycle and the time);
/// the state is then left unchanged.
///
/// - Parameters: `model` (a [`Model`], e.g. `{"Arm3": (...)}`), `actuated`
///   (0-based indices of the actuated coordinates, distinct), `q0`, `qd0`
///   (initial state, one value per coordinate).
/// - Inputs: `u` (force, one component per actuated coordinate; no input if
///   `actuated` is empty).
/// - Outputs: `q` (position), `qd` (velocity), `qdd` (acceleration), each of
///   the model's dimension `n`, none feedthrough.
/// - State: `q`, `qd`, and `qdd` of the previous cycle.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plant {
    /// The model, with its exact parameters.
    pub model: Box<dyn Model>,
    /// Indices (0-based) of the actuated coordinates, in the order of `u`.
    pub actuated: Vec<usize>,
    /// Initial coordinates `q(0)`.
    pub q0: Vec<f64>,
    /// Initial velocities `qd(0)`.
    pub qd0: Vec<f64>,
    /// State: coordinates `q(k)`.
    #[serde(skip)]
    pub q: Vec<f64>,
    /// State: velocities `qd(k)`.
    #[serde(skip)]
    pub qd: Vec<f64>,
    /// State: the acceleration `qdd(k-1)` computed by the previous update
    /// (zeros at `k = 0`).
    #[serde(skip)]
    pub qdd: Vec<f64>,
    #[serde(skip)]
    m: DMatrix<f64>,
    #[serde(skip)]
    acc: Vec<f64>,
    #[serde(skip)]
    next_q: Vec<f64>,
    #[serde(skip)]
    next_qd: Vec<f64>,
    #[serde(skip)]
    dt: f64,
    #[serde(skip)]
    solver: LinearSolver,
    #[serde(skip)]
    workspace: Workspace,
}

impl Plant {
    /// A plant of `model` actuated on the coordinates `actuated`, starting
    /// at `q0`, `qd0`.
    pub fn new(model: Box<dyn Model>, actuated: Vec<usize>, q0: Vec<f64>, qd0: Vec<f64>) -> Self {
        Plant {
            model,
            actuated,
            q0,
            qd0,
            q: Vec::new(),
            qd: Vec::new(),
            qdd: Vec::new(),
            m: DMatrix::zeros(0, 0),
            acc: Vec::new(),
            next_q: Vec::new(),
            next_qd: Vec::new(),
            dt: 0.0,
            solver: LinearSolver::default(),
            workspace: Workspace::default(),
        }
    }
}

/// The first non-finite component of `v`, as `name[i] = value`.
fn non_finite(name: &str, v: &[f64]) -> Option<String> {
    v.iter()
        .position(|x| !x.is_finite())
        .map(|i| format!("{name}[{i}] = {}", v[i]))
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
        let mut state_ok = true;
        for (name, v) in [("q0", &self.q0), ("qd0", &self.qd0)] {
            if v.len() != n {
                state_ok = false;
                p.push(ParamProblem::new(
                    name,
                    format!(
                        "has {} components but the model has {n} coordinates",
                        v.len()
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
        self.dt = setup.dt;
        self.q = vec![0.0; n];
        self.qd = vec![0.0; n];
        self.qdd = vec![0.0; n];
        self.m = DMatrix::zeros(n, n);
        self.acc = vec![0.0; n];
        self.next_q = vec![0.0; n];
        self.next_qd = vec![0.0; n];
        self.solver = if self.model.diagonal_mass() {
            LinearSolver::diagonal(n)
        } else {
            LinearSolver::new(n)
        };
        self.workspace = self.model.workspace();
        self.reset();
        Ok(())
    }

    fn reset(&mut self) {
        self.q.copy_from_slice(&self.q0);
        self.qd.copy_from_slice(&self.qd0);
        self.qdd.fill(0.0);
    }

    fn output(&mut self, _: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        copy_values(y.get_mut(0), &self.q);
        copy_values(y.get_mut(1), &self.qd);
        copy_values(y.get_mut(2), &self.qdd);
        Ok(())
    }

    fn update(&mut self, _: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        let u = if self.actuated.is_empty() {
            &[][..]
        } else {
            u.get(0)
        };
        if !all_finite(u) {
            return Err(self.not_finite_input(u));
        }
        // acc = B u - h
        self.model
            .mass_and_bias_in(
                &mut self.workspace,
                &self.q,
                &self.qd,
                &mut self.m,
                &mut self.acc,
            )
            .map_err(|e| Fault::new(e.message))?;
        for a in self.acc.iter_mut() {
            *a = -*a;
        }
        for (&i, &ui) in self.actuated.iter().zip(u) {
            self.acc[i] += ui;
        }
        if let Err(e) = self.solver.solve(&mut self.m, &mut self.acc) {
            return Err(self.singular(e));
        }
        if !all_finite(&self.acc) {
            return Err(self.not_finite_acceleration(u));
        }
        let dt = self.dt;
        let mut finite = true;
        for (((q, qd), nq), (nqd, a)) in self
            .q
            .iter()
            .zip(&self.qd)
            .zip(&mut self.next_q)
            .zip(self.next_qd.iter_mut().zip(&self.acc))
        {
            *nq = q + dt * qd;
            *nqd = qd + dt * a;
            finite &= nq.is_finite() & nqd.is_finite();
        }
        if !finite {
            return Err(self.not_finite_state());
        }
        std::mem::swap(&mut self.q, &mut self.next_q);
        std::mem::swap(&mut self.qd, &mut self.next_qd);
        std::mem::swap(&mut self.qdd, &mut self.acc);
        Ok(())
    }
}

impl Plant {
    #[cold]
    fn not_finite_input(&self, u: &[f64]) -> Fault {
        let s = non_finite("u", u).unwrap_or_default();
        Fault::new(format!("input {s} is not finite"))
    }

    #[cold]
    fn singular(&self, e: crate::linalg::Singular) -> Fault {
        Fault::new(format!(
            "the mass matrix at q = {:?} cannot be inverted: {e}",
            self.q
        ))
    }

    #[cold]
    fn not_finite_acceleration(&self, u: &[f64]) -> Fault {
        let s = non_finite("qdd", &self.acc).unwrap_or_default();
        Fault::new(format!(
            "the acceleration {s} is not finite (q = {:?}, qd = {:?}, u = {u:?})",
            self.q, self.qd
        ))
    }

    #[cold]
    fn not_finite_state(&self) -> Fault {
        let s = non_finite("q", &self.next_q)
            .or_else(|| non_finite("qd", &self.next_qd))
            .unwrap_or_default();
        Fault::new(format!("the next state {s} is not finite"))
    }
}

crate::register_block!(
    Plant,
    "M(q) qdd + h(q, qd) = B u, explicit Euler; qdd output is the previous cycle's (SPEC 4.5)",
    || Box::new(Plant::new(
        Box::new(crate::models::CoupledSprings::exact()),
        vec![0],
        vec![1.0, 2.5],
        vec![0.0, 0.0],
    ))
);
