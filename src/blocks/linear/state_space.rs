//! `StateSpace`: a continuous linear system, discretised at the block's
//! period.

use super::{DiscreteCore, problem};
use crate::engine::{Block, Kind, ParamProblem, Setup};
use crate::linear::{Lti, Method, discretize};
use serde::{Deserialize, Serialize};

/// A continuous MIMO linear system `x' = A x + B u`, `y = C x + D u`
/// (Simulink's State-Space block, python-control's `ss`), run as its
/// discretisation at the block's own period `T` (the graph's `dt` times
/// the block's rate) by `method` ([`crate::linear::Method`], the
/// definitions of `scipy.signal.cont2discrete`): `x(k+1) = Ad x(k) + Bd
/// u(k)`, `y(k) = Cd x(k) + Dd u(k)`.
///
/// - Parameters: `a` (`n x n`), `b` (`n x m`), `c` (`p x n`), `d` (`p x
///   m`), each a list of rows; `x0` (`n` values, default zeros; with `Foh`
///   it is the state of the discretised system, as in SciPy); `method`
///   (default `Zoh`); `kind` of the output (default `Scalar`).
/// - Inputs: `u` (`m`). Outputs: `y` (`p`), feedthrough when `D` is not
///   zero or the method is `Foh`, `Tustin` or `BackwardEuler` (whose
///   `Dd` reads `u(k)`); otherwise a state output, which breaks a loop as
///   a delay does.
/// - State: `x` (`n`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateSpace {
    /// State matrix `A`, by rows.
    pub a: Vec<Vec<f64>>,
    /// Input matrix `B`, by rows.
    pub b: Vec<Vec<f64>>,
    /// Output matrix `C`, by rows.
    pub c: Vec<Vec<f64>>,
    /// Feedthrough matrix `D`, by rows.
    pub d: Vec<Vec<f64>>,
    /// Initial state (empty: zeros).
    #[serde(default)]
    pub x0: Vec<f64>,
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

impl StateSpace {
    /// The system `(a, b, c, d)` from rest, by zero-order hold.
    pub fn new(a: Vec<Vec<f64>>, b: Vec<Vec<f64>>, c: Vec<Vec<f64>>, d: Vec<Vec<f64>>) -> Self {
        StateSpace {
            a,
            b,
            c,
            d,
            x0: Vec::new(),
            method: Method::Zoh,
            kind: None,
            core: DiscreteCore::default(),
        }
    }

    fn system(&self) -> Result<Lti, ParamProblem> {
        Lti::from_rows(&self.a, &self.b, &self.c, &self.d).map_err(problem)
    }

    fn direct(&self) -> bool {
        self.method.adds_feedthrough() || self.d.iter().flatten().any(|&x| x != 0.0)
    }

    /// The numbers of inputs and outputs.
    fn sizes(&self) -> (usize, usize) {
        super::sizes(&self.d)
    }

    fn x0(&self) -> &[f64] {
        &self.x0
    }
}

#[typetag::serde]
impl Block for StateSpace {
    super::linear_block!();
    fn stability(&self, period: f64) -> Vec<ParamProblem> {
        self.system()
            .map(|sys| super::forward_euler_stability(&sys, period, self.method))
            .unwrap_or_default()
    }

    fn prepare(&mut self, setup: &Setup<'_>) -> Result<(), ParamProblem> {
        let sys = discretize(&self.system()?, setup.dt, self.method).map_err(problem)?;
        self.core = DiscreteCore::new(&sys, &self.x0);
        Ok(())
    }
}

crate::register_block!(
    StateSpace,
    "continuous linear system x' = A x + B u, y = C x + D u, discretised at the block's period (Zoh, Foh, Tustin, ForwardEuler, BackwardEuler)",
    || {
        Box::new(StateSpace {
            x0: vec![0.0, 0.0],
            method: Method::Tustin,
            kind: Some(Kind::Velocity),
            ..StateSpace::new(
                vec![vec![0.0, 1.0], vec![-2.0, -3.0]],
                vec![vec![0.0], vec![1.0]],
                vec![vec![1.0, 0.0]],
                vec![vec![0.0]],
            )
        })
    },
    params: [
        crate::engine::ParamInfo::new("a", "1/s", "n x n, finite (n may be 0)", "state matrix A, a list of rows"),
        crate::engine::ParamInfo::new("b", "", "n x m, finite", "input matrix B, a list of rows"),
        crate::engine::ParamInfo::new("c", "", "p x n, finite", "output matrix C, a list of rows"),
        crate::engine::ParamInfo::new("d", "", "p x m with p, m >= 1, finite", "feedthrough matrix D, a list of rows: its size gives the numbers of outputs and inputs"),
        crate::engine::ParamInfo::new("x0", "units of the state", "n finite values", "initial state").or("zeros"),
        crate::engine::ParamInfo::new("method", "", "Zoh, Foh, Tustin, ForwardEuler or BackwardEuler", "discretisation at the block's period (scipy.signal.cont2discrete)").or("Zoh"),
        crate::engine::ParamInfo::new("kind", "", "Position, Velocity, Acceleration, Jerk, Force, Angle or Scalar", "kind of `y`").or("Scalar"),
    ],
    ports: "`u` has m components (the columns of `d`), `y` p (its rows)"
);
