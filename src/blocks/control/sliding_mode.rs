//! `SlidingMode`: sliding-mode control with a boundary layer.

use super::joint_space::{
    check_finite_inputs, check_joint_list, check_output, joint_inputs, not_prepared,
};
use crate::blocks::per_component;
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, Kind, OutputPort, Outputs, ParamProblem, PortProblem,
    Setup, Signal,
};
use crate::models::{DomainError, Evaluator, Model, check_model, model_size_warnings};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Sliding-mode control with a boundary layer (Slotine and Li, *Applied
/// Nonlinear Control*, 1991, §7.4 and §9.1), for a fully actuated robot of
/// `n` joints. With the tracking error `e = q - nominal_q`, its rate
/// `ed = qd - nominal_qd`, the sliding variable `s` and the reference
/// acceleration `a_r`,
///
/// ```text
/// s   = ed + Lambda e
/// a_r = nominal_qdd - Lambda ed
/// u   = M(q) a_r + h(q, qd) - K sat(s / phi)
/// ```
///
/// per joint, with `sat(x) = clamp(x, -1, 1)`, `M` and `h` those of the
/// controller's `model` (usually wrong) and `Lambda`, `K`, `phi` diagonal.
/// Outside the boundary layer `|s_j| <= phi_j` the switching term
/// `-K_j sign(s_j)` drives `s_j` towards it as long as `K_j` bounds the
/// model's error force on joint `j`; inside it is the linear feedback
/// `-(K_j / phi_j) s_j`, without the chattering of `sign`. On the surface
/// `s = 0` the error decays as `e' = -Lambda e`. With an exact model and
/// inside the layer the closed loop is `M s' = -(K / phi) s`: tuned in
/// `docs/COMPARISON.md` by `Lambda = lambda` and `K / phi = lambda m` per
/// joint (`m = M_jj(q0)` of the model), two poles at `-lambda`.
///
/// - Parameters: `model` (a [`Model`] of `n` coordinates, all actuated);
///   `lambda` (1/s, `> 0`), `k` (N m, `>= 0`), `phi` (the boundary layer's
///   half-width in units of `s`, rad/s, `> 0`): one value for every joint
///   or one per joint, finite.
/// - Inputs: `q` (position, `n`), `qd` (velocity, `n`), `nominal_q`
///   (position, `n`), `nominal_qd` (velocity, `n`), `nominal_qdd`
///   (acceleration, `n`).
/// - Outputs: `u` (force, `n`), `s` (velocity, `n`), both feedthrough.
/// - State: none.
///
/// A model's domain error, an input or an output that is not finite is a
/// run-time fault.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlidingMode {
    /// The controller's model `M(q) qdd + h(q, qd) = u`.
    pub model: Box<dyn Model>,
    /// The sliding surface's slopes `Lambda` (1/s), one or one per joint.
    pub lambda: Vec<f64>,
    /// The switching gains `K` (N m), one or one per joint.
    pub k: Vec<f64>,
    /// The boundary layer's half-widths `phi` (rad/s), one or one per joint.
    pub phi: Vec<f64>,
    #[serde(skip)]
    scratch: Option<Scratch>,
}

/// The model's evaluator, the parameters per joint, `M`, `h` and `a_r`.
#[derive(Debug, Clone)]
struct Scratch {
    evaluator: Box<dyn Evaluator>,
    lambda: Vec<f64>,
    k: Vec<f64>,
    phi: Vec<f64>,
    m: DMatrix<f64>,
    h: Vec<f64>,
    a: Vec<f64>,
}

impl SlidingMode {
    /// Sliding-mode control of `model` with surface slopes `lambda`,
    /// switching gains `k` and boundary layers `phi`.
    pub fn new(model: Box<dyn Model>, lambda: Vec<f64>, k: Vec<f64>, phi: Vec<f64>) -> Self {
        SlidingMode {
            model,
            lambda,
            k,
            phi,
            scratch: None,
        }
    }
}

#[cold]
fn fault(e: DomainError) -> Fault {
    Fault::new(format!("the model's M(q) and h(q, qd): {}", e.message))
}

#[typetag::serde]
impl Block for SlidingMode {
    fn inputs(&self) -> Vec<InputPort> {
        joint_inputs(self.model.dof(), true)
    }

    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        let n = self.model.dof();
        Ok(vec![
            OutputPort::feedthrough("u", Some(Signal::new(n, Kind::Force))),
            OutputPort::feedthrough("s", Some(Signal::new(n, Kind::Velocity))),
        ])
    }

    fn size_warnings(&self) -> Vec<ParamProblem> {
        model_size_warnings(self.model.as_ref())
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        let n = self.model.dof();
        check_model(self.model.as_ref(), &mut p);
        check_joint_list("lambda", &self.lambda, n, true, "1/s", &mut p);
        check_joint_list("k", &self.k, n, false, "a force, N m", &mut p);
        check_joint_list("phi", &self.phi, n, true, "rad/s", &mut p);
        p
    }

    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), ParamProblem> {
        let n = self.model.dof();
        self.scratch = Some(Scratch {
            evaluator: self.model.evaluator(),
            lambda: per_component(&self.lambda, n),
            k: per_component(&self.k, n),
            phi: per_component(&self.phi, n),
            m: DMatrix::zeros(n, n),
            h: vec![0.0; n],
            a: vec![0.0; n],
        });
        Ok(())
    }

    fn has_state(&self) -> bool {
        false
    }

    #[inline]
    fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let Some(sc) = self.scratch.as_mut() else {
            return Err(not_prepared("SlidingMode"));
        };
        let (q, qd, qn, qdn, qddn) = (u.get(0), u.get(1), u.get(2), u.get(3), u.get(4));
        let names = ["q", "qd", "nominal_q", "nominal_qd", "nominal_qdd"];
        check_finite_inputs(&names, &[q, qd, qn, qdn, qddn])?;
        let n = q.len();
        {
            let s = y.get_mut(1);
            for i in 0..n {
                let ed = qd[i] - qdn[i];
                s[i] = ed + sc.lambda[i] * (q[i] - qn[i]);
                sc.a[i] = qddn[i] - sc.lambda[i] * ed;
            }
        }
        let Scratch {
            evaluator, m, h, ..
        } = sc;
        evaluator.mass_and_bias(q, qd, m, h).map_err(fault)?;
        for i in 0..n {
            let s = y.get(1)[i];
            let mut tau = sc.h[i];
            for j in 0..n {
                tau += sc.m[(i, j)] * sc.a[j];
            }
            let sat = (s / sc.phi[i]).clamp(-1.0, 1.0);
            y.get_mut(0)[i] = tau - sc.k[i] * sat;
        }
        check_output(y.get(0))
    }
}

crate::register_block!(
    SlidingMode,
    "sliding-mode control with a boundary layer: s = ed + Lambda e, u = M(q) (qdd_n - Lambda ed) + h(q, qd) - K sat(s/phi)",
    || Box::new(SlidingMode::new(
        Box::new(crate::models::Arm3::approximate()),
        vec![6.0],
        vec![50.0],
        vec![0.05],
    )),
    params: [
        super::joint_space::MODEL,
        super::joint_space::LAMBDA,
        crate::engine::ParamInfo::new("k", "N m", ">= 0, finite; one value or one per joint", "switching gains (a bound of the model's error force)"),
        crate::engine::ParamInfo::new("phi", "rad/s", "> 0, finite; one value or one per joint", "half-widths of the boundary layer"),
    ],
    ports: "`q`, `nominal_q` (position), `qd`, `nominal_qd`, `s` (velocity), `nominal_qdd` (acceleration) and `u` (force) have the model's dof"
);
