//! `SlotineLi`: the adaptive robot controller of Slotine and Li.

use super::joint_space::{
    check_finite_inputs, check_joint_list, check_output, joint_inputs, not_prepared,
};
use crate::blocks::{check_components, check_limits, infinity, minus_infinity, per_component};
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, Kind, OutputPort, Outputs, ParamProblem, PortProblem,
    Setup, Signal,
};
use crate::models::{DomainError, Evaluator, Model, check_model, model_size_warnings};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

fn one() -> Vec<f64> {
    vec![1.0]
}

fn yes() -> bool {
    true
}

/// The adaptive controller of Slotine and Li (*On the adaptive control of
/// robot manipulators*, IJRR 1987; *Applied Nonlinear Control* §9.2), for a
/// fully actuated robot of `n` joints whose model is linear in `p`
/// parameters `theta` ([`Model::regressor_parameters`]):
/// `Y(q, qd, v, a) theta = M(q) a + C(q, qd) v + g(q)`. With the tracking
/// error `e = q - nominal_q`, the reference velocity `v`, its derivative
/// `a` and the sliding variable `s`,
///
/// ```text
/// v = nominal_qd - Lambda e
/// a = nominal_qdd - Lambda (qd - nominal_qd)
/// s = qd - v
/// u = Y(q, qd, v, a) theta_hat - K_D s
/// theta_hat' = -Gamma Y^T s
/// ```
///
/// with `Lambda`, `K_D`, `Gamma` diagonal. `theta_hat` starts at the
/// controller's `model`'s own parameters (usually wrong) and integrates
/// the adaptation law by forward Euler at the block's own period `T`
/// (`theta_hat(k+1) = theta_hat(k) - T Gamma Y(k)^T s(k)`), projected
/// onto the box `[lower, upper]` component by component; it is frozen
/// while `|s| <= dead_zone` (the Euclidean norm; a dead zone against
/// measurement noise, which otherwise makes the estimates drift). With
/// `adaptive: false` the estimates stay at the model's values (the
/// passivity-based controller with a fixed model). The Lyapunov function
/// `s^T M s / 2 + (theta_hat - theta)^T Gamma^-1 (theta_hat - theta) / 2`
/// decreases along the continuous-time closed loop because `M' - 2C` is
/// skew-symmetric, so `s -> 0` and `e -> 0`; the estimates need not
/// converge to the true values. Tuned in `docs/COMPARISON.md` by
/// `Lambda = lambda` and `K_D = lambda m` per joint (`m = M_jj(q0)` of the
/// model): with exact parameters two poles at `-lambda`.
///
/// - Parameters: `model` (a [`Model`] with a regressor form, `n`
///   coordinates, all actuated); `lambda` (1/s, `> 0`), `kd` (N m s/rad,
///   `>= 0`): one value for every joint or one per joint; `gamma` (the
///   adaptation gains, `>= 0`, in the square of each parameter's unit per
///   N m s, default `[1.0]`), `lower`, `upper` (the projection's bounds,
///   default `[-inf]`, `[inf]`): one value for every parameter or one per
///   parameter (`p`, in the order of the model's `theta`), and the model's
///   parameters must lie within the bounds; `dead_zone` (rad/s, `>= 0`,
///   default `0`); `adaptive` (default `true`).
/// - Inputs: `q` (position, `n`), `qd` (velocity, `n`), `nominal_q`
///   (position, `n`), `nominal_qd` (velocity, `n`), `nominal_qdd`
///   (acceleration, `n`).
/// - Outputs: `u` (force, `n`), `s` (velocity, `n`), both feedthrough;
///   `theta` (scalar, `p`: the estimates of the cycle, a state output).
/// - State: `theta_hat` (`p` values).
///
/// A model's domain error, an input or an output that is not finite is a
/// run-time fault.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlotineLi {
    /// The controller's model, linear in its parameters; their values are
    /// the initial estimates.
    pub model: Box<dyn Model>,
    /// The reference velocity's slopes `Lambda` (1/s), one or one per joint.
    pub lambda: Vec<f64>,
    /// The gains `K_D` on `s` (N m s/rad), one or one per joint.
    pub kd: Vec<f64>,
    /// The adaptation gains `Gamma`, one or one per parameter.
    #[serde(default = "one")]
    pub gamma: Vec<f64>,
    /// Lower bounds of the estimates, one or one per parameter.
    #[serde(default = "minus_infinity")]
    pub lower: Vec<f64>,
    /// Upper bounds of the estimates, one or one per parameter.
    #[serde(default = "infinity")]
    pub upper: Vec<f64>,
    /// The norm of `s` (rad/s) at or below which the estimates are frozen.
    #[serde(default)]
    pub dead_zone: f64,
    /// Whether the estimates adapt (`false`: a fixed model).
    #[serde(default = "yes")]
    pub adaptive: bool,
    #[serde(skip)]
    scratch: Option<Scratch>,
}

/// What `prepare` makes: the model's evaluator, the parameters per joint
/// and per estimate, the state, and the cycle's `Y`, `s`, `v`, `a`, with
/// the cycle whose values they hold (the update of a cycle uses its
/// output's `Y` and `s`).
#[derive(Debug, Clone)]
struct Scratch {
    evaluator: Box<dyn Evaluator>,
    lambda: Vec<f64>,
    kd: Vec<f64>,
    gamma: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    initial: Vec<f64>,
    theta: Vec<f64>,
    y: DMatrix<f64>,
    s: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    t: f64,
    computed: Option<usize>,
}

impl SlotineLi {
    /// Slotine-Li adaptive control of `model` with slopes `lambda`, gains
    /// `kd` on `s` and adaptation gains `gamma`, without bounds or dead
    /// zone.
    pub fn new(model: Box<dyn Model>, lambda: Vec<f64>, kd: Vec<f64>, gamma: Vec<f64>) -> Self {
        SlotineLi {
            model,
            lambda,
            kd,
            gamma,
            lower: minus_infinity(),
            upper: infinity(),
            dead_zone: 0.0,
            adaptive: true,
            scratch: None,
        }
    }

    fn parameters(&self) -> usize {
        self.model.regressor_parameters().map_or(0, |t| t.len())
    }
}

#[cold]
fn fault(e: DomainError) -> Fault {
    Fault::new(format!("the model's regressor: {}", e.message))
}

impl Scratch {
    /// `v`, `a`, `s` and `Y` of the cycle `k`'s inputs, unless they are
    /// those of `k` already.
    #[inline]
    fn compute(&mut self, k: usize, u: &Inputs<'_>) -> Result<(), Fault> {
        if self.computed == Some(k) {
            return Ok(());
        }
        self.computed = None;
        let (q, qd, qn, qdn, qddn) = (u.get(0), u.get(1), u.get(2), u.get(3), u.get(4));
        let names = ["q", "qd", "nominal_q", "nominal_qd", "nominal_qdd"];
        check_finite_inputs(&names, &[q, qd, qn, qdn, qddn])?;
        for i in 0..q.len() {
            let l = self.lambda[i];
            self.v[i] = qdn[i] - l * (q[i] - qn[i]);
            self.a[i] = qddn[i] - l * (qd[i] - qdn[i]);
            self.s[i] = qd[i] - self.v[i];
        }
        self.evaluator
            .regressor(q, qd, &self.v, &self.a, &mut self.y)
            .map_err(fault)?;
        self.computed = Some(k);
        Ok(())
    }
}

#[typetag::serde]
impl Block for SlotineLi {
    fn inputs(&self) -> Vec<InputPort> {
        joint_inputs(self.model.dof(), true)
    }

    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        let n = self.model.dof();
        Ok(vec![
            OutputPort::feedthrough("u", Some(Signal::new(n, Kind::Force))),
            OutputPort::feedthrough("s", Some(Signal::new(n, Kind::Velocity))),
            OutputPort::state("theta", Some(Signal::new(self.parameters(), Kind::Scalar))),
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
        check_joint_list("kd", &self.kd, n, false, "N m s/rad", &mut p);
        if !(self.dead_zone.is_finite() && self.dead_zone >= 0.0) {
            p.push(ParamProblem::new(
                "dead_zone",
                format!("must be finite and >= 0 (rad/s), got {}", self.dead_zone),
            ));
        }
        let Some(theta) = self.model.regressor_parameters() else {
            p.push(ParamProblem::new(
                "model",
                format!(
                    "the model `{}` has no regressor form (its parameters do not enter its equations linearly): \
                     Slotine-Li control needs a model whose `fpiac dynamics --regressor` works \
                     (a URDF robot, Arm3 or PlanarArm)",
                    self.model.typetag_name()
                ),
            ));
            return p;
        };
        let np = theta.len();
        let lists: [(&str, &[f64]); 3] = [
            ("gamma", &self.gamma),
            ("lower", &self.lower),
            ("upper", &self.upper),
        ];
        check_components(&lists, &mut p);
        for (name, v) in lists {
            if v.len() > 1 && v.len() != np {
                p.push(ParamProblem::new(
                    name,
                    format!(
                        "has {} values but the model has {np} parameters: give one value (for every parameter) or {np}",
                        v.len()
                    ),
                ));
            }
        }
        if let Some(x) = self.gamma.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
            p.push(ParamProblem::new(
                "gamma",
                format!("must be finite and >= 0 (an adaptation gain), got {x}"),
            ));
        }
        if p.is_empty() {
            check_limits(("lower", &self.lower), ("upper", &self.upper), true, &mut p);
        }
        if p.is_empty() {
            let names = self.model.regressor_parameter_names();
            let (lo, hi) = (
                per_component(&self.lower, np),
                per_component(&self.upper, np),
            );
            for (i, &t) in theta.iter().enumerate() {
                let name = names.get(i).map_or(String::new(), |s| format!(" ({s})"));
                if t < lo[i] || t > hi[i] {
                    let (which, bound) = if t < lo[i] {
                        ("lower", lo[i])
                    } else {
                        ("upper", hi[i])
                    };
                    p.push(ParamProblem::new(
                        which,
                        format!(
                            "the model's parameter {i}{name} = {t} is outside [{}, {}]: the initial estimates must lie within the bounds (bound {bound})",
                            lo[i], hi[i]
                        ),
                    ));
                    break;
                }
            }
        }
        p
    }

    fn prepare(&mut self, setup: &Setup<'_>) -> Result<(), ParamProblem> {
        let n = self.model.dof();
        let initial = self.model.regressor_parameters().unwrap_or_default();
        let np = initial.len();
        self.scratch = Some(Scratch {
            evaluator: self.model.regressor_evaluator(),
            lambda: per_component(&self.lambda, n),
            kd: per_component(&self.kd, n),
            gamma: per_component(&self.gamma, np),
            lower: per_component(&self.lower, np),
            upper: per_component(&self.upper, np),
            theta: initial.clone(),
            initial,
            y: DMatrix::zeros(n, np),
            s: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            t: setup.dt,
            computed: None,
        });
        Ok(())
    }

    fn reset(&mut self) {
        if let Some(s) = self.scratch.as_mut() {
            s.theta.copy_from_slice(&s.initial);
            s.computed = None;
        }
    }

    #[inline]
    fn output(&mut self, c: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let Some(sc) = self.scratch.as_mut() else {
            return Err(not_prepared("SlotineLi"));
        };
        sc.compute(c.k, u)?;
        let n = sc.s.len();
        let yv = sc.y.as_slice();
        let out = y.get_mut(0);
        for (i, o) in out.iter_mut().enumerate() {
            *o = -sc.kd[i] * sc.s[i];
        }
        // u += Y theta_hat, column by column (Y is column-major)
        for (col, &t) in yv.chunks_exact(n.max(1)).zip(&sc.theta) {
            for (o, &yij) in out.iter_mut().zip(col) {
                *o += yij * t;
            }
        }
        check_output(out)?;
        y.get_mut(1).copy_from_slice(&sc.s);
        y.get_mut(2).copy_from_slice(&sc.theta);
        Ok(())
    }

    #[inline]
    fn update(&mut self, c: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        if !self.adaptive {
            return Ok(());
        }
        let dead_zone = self.dead_zone;
        let Some(sc) = self.scratch.as_mut() else {
            return Err(not_prepared("SlotineLi"));
        };
        sc.compute(c.k, u)?;
        let norm = sc.s.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm <= dead_zone {
            return Ok(());
        }
        let n = sc.s.len();
        let each = sc
            .theta
            .iter_mut()
            .zip(&sc.gamma)
            .zip(&sc.lower)
            .zip(&sc.upper);
        for (col, (((t, &g), &lo), &hi)) in sc.y.as_slice().chunks_exact(n.max(1)).zip(each) {
            let yts: f64 = col.iter().zip(&sc.s).map(|(a, b)| a * b).sum();
            *t = (*t - sc.t * g * yts).clamp(lo, hi);
        }
        if !crate::blocks::all_finite(&sc.theta) {
            return Err(Fault::new(
                "the estimates theta_hat are not finite: the adaptation diverged",
            ));
        }
        Ok(())
    }
}

crate::register_block!(
    SlotineLi,
    "Slotine-Li adaptive control: v = qd_n - Lambda e, s = qd - v, u = Y(q, qd, v, v') theta_hat - K_D s, theta_hat' = -Gamma Y^T s (projected, with a dead zone)",
    || Box::new(SlotineLi::new(
        Box::new(crate::models::Arm3::approximate()),
        vec![6.0],
        vec![300.0],
        vec![10.0],
    )),
    params: [
        crate::engine::ParamInfo::new("model", "", "a valid model with a regressor form (a URDF robot, Arm3, PlanarArm), every coordinate actuated", "the controller's model; its parameters are the initial estimates"),
        super::joint_space::LAMBDA,
        crate::engine::ParamInfo::new("kd", "N m s/rad", ">= 0, finite; one value or one per joint", "gains K_D on s"),
        crate::engine::ParamInfo::new("gamma", "", ">= 0, finite; one value or one per parameter", "adaptation gains").or("[1.0]"),
        crate::engine::ParamInfo::new("lower", "units of each parameter", "below inf, <= upper; one value or one per parameter; the model's parameters within", "lower bounds of the estimates (projection)").or("[-inf]: none"),
        crate::engine::ParamInfo::new("upper", "units of each parameter", "above -inf, >= lower; one value or one per parameter", "upper bounds of the estimates (projection)").or("[inf]: none"),
        crate::engine::ParamInfo::new("dead_zone", "rad/s", ">= 0, finite", "norm of s at or below which the estimates are frozen").or("0.0"),
        crate::engine::ParamInfo::new("adaptive", "", "true or false", "whether the estimates adapt").or("true"),
    ],
    ports: "`q`, `nominal_q` (position), `qd`, `nominal_qd`, `s` (velocity), `nominal_qdd` (acceleration) and `u` (force) have the model's dof; `theta` has the model's number of parameters"
);
