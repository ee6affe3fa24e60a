//! `TransferFunction`: a continuous SISO transfer function, discretised at
//! the block's period.

use super::{DiscreteCore, problem};
use crate::engine::{Block, Kind, ParamProblem, Setup};
use crate::linear::{Lti, Method, discretize, realize};
use serde::{Deserialize, Serialize};

/// A continuous SISO transfer function `G(s) = num(s) / den(s)`,
/// coefficients in descending powers of `s` (Simulink's Transfer Fcn,
/// python-control's `tf`), realised in the controllable canonical form of
/// `scipy.signal.tf2ss` ([`crate::linear::realize`]) and run as its
/// discretisation at the block's own period by `method`, from rest.
///
/// - Parameters: `num`, `den` (`deg num <= deg den`, no leading zero in
///   `den`); `method` (default `Zoh`); `kind` of the output (default
///   `Scalar`).
/// - Inputs: `u` (1). Outputs: `y` (1), feedthrough when `deg num = deg
///   den` or the method is `Foh`, `Tustin` or `BackwardEuler`; otherwise
///   a state output, which breaks a loop as a delay does.
/// - State: `deg den` values.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransferFunction {
    /// Numerator coefficients, highest power first.
    pub num: Vec<f64>,
    /// Denominator coefficients, highest power first.
    pub den: Vec<f64>,
    /// How the system is discretised.
    #[serde(default)]
    pub method: Method,
    /// Kind of the output (default `Scalar`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<Kind>,
    /// The discretised system and its state.
    #[serde(skip)]
    pub core: DiscreteCore,
}

impl TransferFunction {
    /// `num(s) / den(s)` by zero-order hold.
    pub fn new(num: Vec<f64>, den: Vec<f64>) -> Self {
        TransferFunction {
            num,
            den,
            method: Method::Zoh,
            kind: None,
            core: DiscreteCore::default(),
        }
    }

    fn system(&self) -> Result<Lti, ParamProblem> {
        realize(&self.num, &self.den).map_err(problem)
    }

    fn direct(&self) -> bool {
        self.method.adds_feedthrough() || self.system().is_ok_and(|s| s.has_feedthrough())
    }

    /// The numbers of inputs and outputs.
    fn sizes(&self) -> (usize, usize) {
        (1, 1)
    }

    fn x0(&self) -> &[f64] {
        &[]
    }
}

#[typetag::serde]
impl Block for TransferFunction {
    super::linear_block!();
    fn stability(&self, period: f64) -> Vec<ParamProblem> {
        self.system()
            .map(|sys| super::forward_euler_stability(&sys, period, self.method))
            .unwrap_or_default()
    }

    fn prepare(&mut self, setup: &Setup<'_>) -> Result<(), ParamProblem> {
        let sys = discretize(&self.system()?, setup.dt, self.method).map_err(problem)?;
        self.core = DiscreteCore::new(&sys, &[]);
        Ok(())
    }
}

crate::register_block!(
    TransferFunction,
    "continuous SISO transfer function num(s)/den(s), discretised at the block's period (Zoh, Foh, Tustin, ForwardEuler, BackwardEuler)",
    || {
        Box::new(TransferFunction {
            method: Method::Zoh,
            kind: Some(Kind::Scalar),
            ..TransferFunction::new(vec![1.0], vec![1.0, 2.0, 1.0])
        })
    },
    params: [
        crate::engine::ParamInfo::new("num", "", "finite, deg num <= deg den", "numerator coefficients, highest power of s first"),
        crate::engine::ParamInfo::new("den", "", "finite, leading coefficient not 0", "denominator coefficients, highest power of s first"),
        crate::engine::ParamInfo::new("method", "", "Zoh, Foh, Tustin, ForwardEuler or BackwardEuler", "discretisation at the block's period (scipy.signal.cont2discrete)").or("Zoh"),
        crate::engine::ParamInfo::new("kind", "", "Position, Velocity, Acceleration, Jerk, Force, Angle or Scalar", "kind of `y`").or("Scalar"),
    ],
    ports: "`u` and `y` have one component"
);
