//! Linear systems: continuous and discrete transfer functions and state
//! spaces. Each holds its discrete matrices (a continuous system is
//! discretised at the block's own period when the graph is built, by
//! [`crate::linear::discretize`]) in one [`DiscreteCore`], which computes
//! `y(k) = C x(k) + D u(k)` and `x(k+1) = A x(k) + B u(k)` for all four.
//! And the discrete-time `Integrator`, by one of the methods of
//! [`DiscreteIntegration`].

mod discrete_state_space;
mod discrete_transfer_function;
mod integrator;
mod stability;
mod state_space;
mod transfer_function;

pub use discrete_state_space::DiscreteStateSpace;
pub use discrete_transfer_function::DiscreteTransferFunction;
pub use integrator::{DiscreteIntegration, Integrator};
pub use state_space::StateSpace;
pub use transfer_function::TransferFunction;

use stability::forward_euler_stability;

use crate::engine::{Fault, InputPort, Kind, OutputPort, ParamProblem, PortProblem, Signal, count};
use crate::linear::{LinearError, Lti};

/// The discrete system a linear block runs, its matrices stored by rows,
/// and its state: `y(k) = C x(k) + D u(k)`, `x(k+1) = A x(k) + B u(k)`,
/// `x(0) = x0`. Made in `prepare`; the cycle does not allocate.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DiscreteCore {
    n: usize,
    m: usize,
    p: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
    x0: Vec<f64>,
    /// The state `x(k)`.
    pub x: Vec<f64>,
    next: Vec<f64>,
}

/// The entries of `m` row by row.
fn by_rows(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

impl DiscreteCore {
    /// The core of the discrete system `sys` starting at `x0` (zeros when
    /// empty).
    pub fn new(sys: &Lti, x0: &[f64]) -> Self {
        let n = sys.states();
        let x0 = if x0.is_empty() {
            vec![0.0; n]
        } else {
            x0.to_vec()
        };
        DiscreteCore {
            n,
            m: sys.inputs(),
            p: sys.outputs(),
            a: by_rows(&sys.a),
            b: by_rows(&sys.b),
            c: by_rows(&sys.c),
            d: by_rows(&sys.d),
            x: x0.clone(),
            next: vec![0.0; n],
            x0,
        }
    }

    /// Restores `x(0)`.
    pub fn reset(&mut self) {
        self.x.copy_from_slice(&self.x0);
    }

    /// `y = C x + D u`; a fault when an output is not finite.
    #[inline]
    pub fn output(&self, u: &[f64], y: &mut [f64]) -> Result<(), Fault> {
        let (n, m) = (self.n, self.m);
        for (i, yi) in y.iter_mut().enumerate() {
            let c = &self.c[i * n..(i + 1) * n];
            let d = &self.d[i * m..(i + 1) * m];
            let cx: f64 = c.iter().zip(&self.x).map(|(c, x)| c * x).sum();
            let du: f64 = d.iter().zip(u).map(|(d, u)| d * u).sum();
            *yi = cx + du;
        }
        if !crate::blocks::all_finite(y) {
            return Err(Fault::new(
                "the output is not finite: the input is not, or the system diverged",
            ));
        }
        Ok(())
    }

    /// `x <- A x + B u`.
    #[inline]
    pub fn update(&mut self, u: &[f64]) {
        let (n, m) = (self.n, self.m);
        for (i, next) in self.next.iter_mut().enumerate() {
            let a = &self.a[i * n..(i + 1) * n];
            let b = &self.b[i * m..(i + 1) * m];
            let ax: f64 = a.iter().zip(&self.x).map(|(a, x)| a * x).sum();
            let bu: f64 = b.iter().zip(u).map(|(b, u)| b * u).sum();
            *next = ax + bu;
        }
        std::mem::swap(&mut self.x, &mut self.next);
    }

    /// The number of outputs.
    pub fn outputs(&self) -> usize {
        self.p
    }
}

/// A linear system's error as the problem of the parameter it is about.
pub(crate) fn problem(e: LinearError) -> ParamProblem {
    ParamProblem::new(e.param(), e.to_string())
}

/// Checks `x0` (empty: zeros) against the number of states `n`.
pub(crate) fn check_x0(x0: &[f64], n: usize, problems: &mut Vec<ParamProblem>) {
    if !x0.is_empty() && x0.len() != n {
        problems.push(ParamProblem::new(
            "x0",
            format!(
                "has {} but the system has {} (one per row of `a`; or leave it out for zeros)",
                count(x0.len(), "value"),
                count(n, "state")
            ),
        ));
    }
    if let Some(x) = x0.iter().find(|x| !x.is_finite()) {
        problems.push(ParamProblem::new("x0", format!("must be finite, got {x}")));
    }
}

/// The input `u` of `m` components, read by `output` when `direct`.
pub(crate) fn input(m: usize, direct: bool) -> Vec<InputPort> {
    vec![InputPort {
        name: "u".into(),
        dim: Some(m),
        kind: None,
        feedthrough: Some(direct),
    }]
}

/// The output `y` of `p` components of kind `kind` (scalar by default),
/// feedthrough when `direct`; a problem when `u` has another size than `m`.
pub(crate) fn output(
    inputs: &[Option<Signal>],
    m: usize,
    p: usize,
    kind: Option<Kind>,
    direct: bool,
) -> Result<Vec<OutputPort>, PortProblem> {
    if let Some(u) = inputs[0]
        && u.dim != m
    {
        return Err(PortProblem::new(
            "u",
            format!(
                "has {} but the system has {}",
                count(u.dim, "component"),
                count(m, "input")
            ),
        ));
    }
    let s = Some(Signal::new(p, kind.unwrap_or(Kind::Scalar)));
    Ok(vec![if direct {
        OutputPort::feedthrough("y", s)
    } else {
        OutputPort::state("y", s)
    }])
}

/// The numbers of inputs and outputs of a state space: the columns and
/// rows of `d`.
pub(crate) fn sizes(d: &[Vec<f64>]) -> (usize, usize) {
    (d.first().map_or(0, Vec::len), d.len())
}

/// The parameter problems of a system (`x0` checked against its states).
pub(crate) fn check(system: Result<Lti, ParamProblem>, x0: &[f64]) -> Vec<ParamProblem> {
    let mut p = Vec::new();
    match system {
        Ok(sys) => check_x0(x0, sys.states(), &mut p),
        Err(e) => p.push(e),
    }
    p
}

/// The methods of a linear block's `Block` impl that are the same for the
/// four: the ports (from the type's `sizes`, `direct` and `kind`), the
/// parameter check (of its `system` and `x0`) and the cycle (its
/// [`DiscreteCore`]).
macro_rules! linear_block {
    () => {
        fn inputs(&self) -> Vec<$crate::engine::InputPort> {
            let (m, _) = self.sizes();
            super::input(m, self.direct())
        }
        fn outputs(
            &self,
            inputs: &[Option<$crate::engine::Signal>],
        ) -> Result<Vec<$crate::engine::OutputPort>, $crate::engine::PortProblem> {
            let (m, p) = self.sizes();
            super::output(inputs, m, p, self.kind, self.direct())
        }
        fn check_parameters(&self) -> Vec<$crate::engine::ParamProblem> {
            super::check(self.system(), self.x0())
        }
        fn reset(&mut self) {
            self.core.reset();
        }
        #[inline]
        fn output(
            &mut self,
            _: &$crate::engine::Cycle,
            u: &$crate::engine::Inputs<'_>,
            y: &mut $crate::engine::Outputs<'_>,
        ) -> Result<(), $crate::engine::Fault> {
            self.core.output(u.get(0), y.get_mut(0))
        }
        #[inline]
        fn update(
            &mut self,
            _: &$crate::engine::Cycle,
            u: &$crate::engine::Inputs<'_>,
        ) -> Result<(), $crate::engine::Fault> {
            self.core.update(u.get(0));
            Ok(())
        }
    };
}
use linear_block;
