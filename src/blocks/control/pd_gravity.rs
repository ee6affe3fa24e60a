//! `PdGravity`: joint-space PD control with gravity compensation.

use super::joint_space::{
    check_finite_inputs, check_joint_list, check_output, joint_inputs, not_prepared,
};
use crate::blocks::per_component;
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, Kind, OutputPort, Outputs, ParamProblem, PortProblem,
    Setup, Signal,
};
use crate::models::{DomainError, Evaluator, Model, check_model, model_size_warnings};
use serde::{Deserialize, Serialize};

/// PD control with gravity compensation (Takegaki and Arimoto, 1981), for a
/// fully actuated robot of `n` joints: with `e = nominal_q - q` and
/// `ed = nominal_qd - qd`,
///
/// ```text
/// u = Kp e + Kd ed + g(q)
/// ```
///
/// where `g(q) = h(q, 0)` is the gravity (and any other static) force of
/// the controller's `model` (usually with wrong parameters) and `Kp`, `Kd`
/// diagonal. With an exact `g` and a constant nominal position the closed
/// loop is globally asymptotically stable for any positive gains; along a
/// moving nominal motion it leaves a tracking error that shrinks as the
/// gains grow. Tuned in `docs/COMPARISON.md` by `Kp = lambda^2 m`,
/// `Kd = 2 lambda m` per joint (`m = M_jj(q0)` of the model): two poles at
/// `-lambda` for each joint seen as a rigid inertia.
///
/// - Parameters: `model` (a [`Model`] of `n` coordinates, all actuated),
///   `kp` (N m/rad), `kd` (N m s/rad): one value for every joint or one
///   per joint, finite and `>= 0`.
/// - Inputs: `q` (position, `n`), `qd` (velocity, `n`), `nominal_q`
///   (position, `n`), `nominal_qd` (velocity, `n`).
/// - Outputs: `u` (force, `n`, feedthrough).
/// - State: none.
///
/// A model's domain error, an input or an output that is not finite is a
/// run-time fault.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PdGravity {
    /// The controller's model, whose `h(q, 0)` is the compensated gravity.
    pub model: Box<dyn Model>,
    /// Proportional gains `Kp` (N m/rad), one or one per joint.
    pub kp: Vec<f64>,
    /// Derivative gains `Kd` (N m s/rad), one or one per joint.
    pub kd: Vec<f64>,
    #[serde(skip)]
    scratch: Option<Scratch>,
}

/// The model's evaluator, the zero velocity of `g(q) = h(q, 0)`, the
/// gains per joint and `g`.
#[derive(Debug, Clone)]
struct Scratch {
    evaluator: Box<dyn Evaluator>,
    zero: Vec<f64>,
    kp: Vec<f64>,
    kd: Vec<f64>,
    g: Vec<f64>,
}

impl PdGravity {
    /// PD control with gains `kp`, `kd` and the gravity of `model`.
    pub fn new(model: Box<dyn Model>, kp: Vec<f64>, kd: Vec<f64>) -> Self {
        PdGravity {
            model,
            kp,
            kd,
            scratch: None,
        }
    }
}

#[cold]
fn fault(e: DomainError) -> Fault {
    Fault::new(format!("the model's g(q) = h(q, 0): {}", e.message))
}

#[typetag::serde]
impl Block for PdGravity {
    fn inputs(&self) -> Vec<InputPort> {
        joint_inputs(self.model.dof(), false)
    }

    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        let n = self.model.dof();
        Ok(vec![OutputPort::feedthrough(
            "u",
            Some(Signal::new(n, Kind::Force)),
        )])
    }

    fn size_warnings(&self) -> Vec<ParamProblem> {
        model_size_warnings(self.model.as_ref())
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        let n = self.model.dof();
        check_model(self.model.as_ref(), &mut p);
        check_joint_list("kp", &self.kp, n, false, "a stiffness, N m/rad", &mut p);
        check_joint_list("kd", &self.kd, n, false, "a damping, N m s/rad", &mut p);
        p
    }

    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), ParamProblem> {
        let n = self.model.dof();
        self.scratch = Some(Scratch {
            evaluator: self.model.evaluator(),
            zero: vec![0.0; n],
            kp: per_component(&self.kp, n),
            kd: per_component(&self.kd, n),
            g: vec![0.0; n],
        });
        Ok(())
    }

    fn has_state(&self) -> bool {
        false
    }

    #[inline]
    fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let Some(s) = self.scratch.as_mut() else {
            return Err(not_prepared("PdGravity"));
        };
        let (q, qd, qn, qdn) = (u.get(0), u.get(1), u.get(2), u.get(3));
        check_finite_inputs(&["q", "qd", "nominal_q", "nominal_qd"], &[q, qd, qn, qdn])?;
        s.evaluator.bias(q, &s.zero, &mut s.g).map_err(fault)?;
        let out = y.get_mut(0);
        for (i, o) in out.iter_mut().enumerate() {
            *o = s.kp[i] * (qn[i] - q[i]) + s.kd[i] * (qdn[i] - qd[i]) + s.g[i];
        }
        check_output(out)
    }
}

crate::register_block!(
    PdGravity,
    "PD control with gravity compensation u = Kp (q_n - q) + Kd (qd_n - qd) + g(q), g(q) = h(q, 0) of the controller's model",
    || Box::new(PdGravity::new(
        Box::new(crate::models::Arm3::approximate()),
        vec![1000.0],
        vec![300.0],
    )),
    params: [
        super::joint_space::MODEL,
        crate::engine::ParamInfo::new("kp", "N m/rad", ">= 0, finite; one value or one per joint", "proportional gains"),
        crate::engine::ParamInfo::new("kd", "N m s/rad", ">= 0, finite; one value or one per joint", "derivative gains"),
    ],
    ports: "`q`, `nominal_q` (position), `qd`, `nominal_qd` (velocity) and `u` (force) have the model's dof"
);
