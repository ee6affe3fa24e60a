//! `ChainFilter`: the chain low-pass filter of Eqs. 10 and 17.

use crate::blocks::{check_finite, check_vector, copy_values, derivative_signal, rounded};
use crate::dims::{self, size};
use crate::engine::FormError;
use crate::engine::{
    Block, CompiledForm, Cycle, Fault, FromPrepared, GenericArg, InputPort, Inputs, OutputPort,
    Outputs, ParamProblem, PortProblem, Setup, Signal,
};
use nalgebra::{Dim, Dyn};
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

/// Chain low-pass filter (Eq. 10 with `order = 3`, Eq. 17 with `order = 4`;
/// docs/SPECIFICATION.md §4.2): `(lambda + d/dt)^n q_s = lambda^n q_o`, discretised with
/// explicit Euler. Per component, with state `z = [z_0 .. z_{n-1}]`
/// estimating `q, qd, ..., q^(n-1)` and input `u = q_o(k)`:
///
/// ```text
/// z+_j     = z_j + dt*z_{j+1}                                    (j < n-1)
/// z+_{n-1} = z_{n-1} + dt*(lambda^n u - sum_{j<n} C(n,j) lambda^(n-j) z_j)
/// ```
///
/// The outputs at cycle `k` are `z+` (they already use `q_o(k)`: the block
/// is feedthrough) and the update stores `z+`. With `lambda*dt = 1` the
/// update matrix is nilpotent: the filter is a finite impulse response that
/// settles exactly in `n` cycles (docs/SPECIFICATION.md §7), a property of the paper's
/// settings.
///
/// - Parameters: `order` (`n >= 1`), `lambda` (1/s, > 0), `initial`
///   (`q(0)`, one per component; the derivatives start at 0). Without
///   `initial` (or with `initial: []`) the filter starts from its first
///   input: `q(0) = u(0)`, the derivatives 0, so that its outputs at cycle 0
///   are exactly `[u(0), 0, ..]` (a filter of a plant's `q` starts from the
///   plant's `q0`, stated once).
/// - Inputs: `u` (dimension of `initial`, or of its wire without one; any
///   motion kind).
/// - Outputs: `q`, `qd`, `qdd`, `qddd`, then `q4`, `q5`, ... (`n` in all;
///   kinds shifted from the input's), all feedthrough.
/// - State: `z` (`n` values per component).
///
/// `D` (the dimension) and `O` (the order) are `Dyn` in the engine; a
/// compiled graph fixes them (`ChainFilter<Const<2>, Const<4>>`, made by
/// [`FromPrepared`]), so that its loops have constant lengths.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainFilter<D: Dim = Dyn, O: Dim = Dyn> {
    /// Order `n` of the chain.
    pub order: usize,
    /// Cut-off `lambda` (1/s).
    pub lambda: f64,
    /// Initial value of `q`, per component; empty: the first input.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub initial: Vec<f64>,
    /// State `z`, component-major (`z[i*n + j]` is derivative `j` of
    /// component `i`).
    #[serde(skip)]
    pub z: Vec<f64>,
    #[serde(skip)]
    coeff: Vec<f64>,
    /// The dimension (of `initial`, or of the input without it).
    #[serde(skip)]
    dim: usize,
    /// Whether the state is still to be taken from the first input
    /// (`initial` empty, before the first `output`).
    #[serde(skip)]
    from_input: bool,
    #[serde(skip)]
    gain: f64,
    #[serde(skip)]
    dt: f64,
    /// `z+` as computed by the last `output`, for the input `next_for`.
    #[serde(skip)]
    next: Vec<f64>,
    #[serde(skip)]
    next_for: Vec<f64>,
    /// Whether `next` holds `z+` of the current state (for `next_for`).
    #[serde(skip)]
    next_valid: bool,
    /// The run-time form's kernel, chosen for the order in `prepare`.
    #[serde(skip)]
    kernel: Kernel,
    /// The dimension `D` and the order `O`, fixed or `Dyn`.
    #[serde(skip)]
    sizes: PhantomData<(D, O)>,
}

/// The outputs of the run-time form for one order:
/// [`ChainFilter::output`] compiled for it.
type OutputFn = fn(&mut ChainFilter, &Cycle, &Inputs<'_>, &mut Outputs<'_>) -> Result<(), Fault>;

/// The update of the run-time form for one order.
type UpdateFn = fn(&mut ChainFilter, &Cycle, &Inputs<'_>) -> Result<(), Fault>;

/// The kernels of the run-time form, chosen for its order in `prepare`.
#[derive(Clone, Copy)]
struct Kernel(OutputFn, UpdateFn);

impl Default for Kernel {
    fn default() -> Self {
        Kernel(
            ChainFilter::output_for::<Dyn, Dyn>,
            ChainFilter::update_for::<Dyn, Dyn>,
        )
    }
}

impl std::fmt::Debug for Kernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Kernel")
    }
}

/// The highest order of a chain filter (its coefficients grow as
/// `lambda^n`).
pub const MAX_ORDER: usize = 16;

/// Output port names of a filter of order `n`.
fn port_name(j: usize) -> String {
    match j {
        0 => "q".into(),
        1 => "qd".into(),
        2 => "qdd".into(),
        3 => "qddd".into(),
        j => format!("q{j}"),
    }
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

impl ChainFilter {
    /// A filter of order `order` and cut-off `lambda` starting at `initial`.
    pub fn new(order: usize, lambda: f64, initial: Vec<f64>) -> Self {
        ChainFilter {
            dim: initial.len(),
            order,
            lambda,
            initial,
            z: Vec::new(),
            coeff: Vec::new(),
            from_input: false,
            gain: 0.0,
            dt: 0.0,
            next: Vec::new(),
            next_for: Vec::new(),
            next_valid: false,
            kernel: Kernel::default(),
            sizes: PhantomData,
        }
    }
}

impl<D: Dim, O: Dim> ChainFilter<D, O> {
    /// Restores the initial state: `z = [q(0), 0, ..]` per component.
    #[inline]
    pub fn reset(&mut self) {
        let n = self.order;
        self.z.fill(0.0);
        for (i, q0) in self.initial.iter().enumerate() {
            self.z[i * n] = *q0;
        }
        self.from_input = self.initial.is_empty();
        self.next_valid = false;
    }

    /// The outputs `z+` for the input of this cycle (the block is
    /// feedthrough), port-major.
    #[inline(always)]
    pub fn output(&mut self, c: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        self.output_for::<D, O>(c, u, y)
    }

    /// Stores `z+` (computed by `output` for the same input, else again).
    #[inline(always)]
    pub fn update(&mut self, c: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        self.update_for::<D, O>(c, u)
    }

    /// [`ChainFilter::output`] for dimension `D2` and order `O2` (the
    /// block's, or the run-time form's compiled for its order).
    #[inline(always)]
    fn output_for<D2: Dim, O2: Dim>(
        &mut self,
        _: &Cycle,
        u: &Inputs<'_>,
        y: &mut Outputs<'_>,
    ) -> Result<(), Fault> {
        let (dim, n) = (size::<D2>(self.dim), size::<O2>(self.order));
        let u = &u.get(0)[..dim];
        if self.from_input {
            // no `initial`: q(0) = u(0), the derivatives 0 (the state
            // starts here, once: `update` stores z+ of this state)
            for (i, &ui) in u.iter().enumerate() {
                self.z[i * n] = ui;
            }
            self.from_input = false;
        }
        steps::<D2, O2>(&self.z, &self.coeff, self.gain, self.dt, u, &mut self.next);
        copy_values(&mut self.next_for[..dim], u);
        self.next_valid = true;
        // the outputs are port-major (derivative j of component i at
        // j*dim + i), the state component-major
        let (out, next) = (&mut y.all_mut()[..n * dim], &self.next[..n * dim]);
        for i in 0..dim {
            for j in 0..n {
                out[j * dim + i] = next[i * n + j];
            }
        }
        Ok(())
    }

    /// [`ChainFilter::update`] for dimension `D2` and order `O2`.
    #[inline(always)]
    fn update_for<D2: Dim, O2: Dim>(&mut self, _: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        let dim = size::<D2>(self.dim);
        let u = &u.get(0)[..dim];
        // the outputs of this cycle already computed z+ (for this input)
        if !(self.next_valid && self.next_for[..dim] == *u) {
            steps::<D2, O2>(&self.z, &self.coeff, self.gain, self.dt, u, &mut self.next);
        }
        std::mem::swap(&mut self.z, &mut self.next);
        self.next_valid = false;
        Ok(())
    }
}

impl<D: Dim, O: Dim> FromPrepared<ChainFilter> for ChainFilter<D, O> {
    fn from_prepared(f: ChainFilter) -> Result<Self, FormError> {
        dims::check::<D>("the dimension", f.dim)?;
        dims::check::<O>("the order", f.order)?;
        Ok(ChainFilter {
            order: f.order,
            lambda: f.lambda,
            initial: f.initial,
            z: f.z,
            coeff: f.coeff,
            dim: f.dim,
            from_input: f.from_input,
            gain: f.gain,
            dt: f.dt,
            next: f.next,
            next_for: f.next_for,
            next_valid: f.next_valid,
            kernel: f.kernel,
            sizes: PhantomData,
        })
    }
}

/// `z+` of every component (dimension `D`, order `O`, constants when
/// fixed) for input `u`, into `next`.
#[inline(always)]
fn steps<D: Dim, O: Dim>(
    z: &[f64],
    coeff: &[f64],
    gain: f64,
    dt: f64,
    u: &[f64],
    next: &mut [f64],
) {
    let (dim, n) = (size::<D>(u.len()), size::<O>(coeff.len()));
    let (z, next, coeff) = (&z[..n * dim], &mut next[..n * dim], &coeff[..n]);
    for (i, &ui) in u[..dim].iter().enumerate() {
        let r = i * n..(i + 1) * n;
        step(&z[r.clone()], coeff, gain, dt, ui, &mut next[r]);
    }
}

/// One Euler step of one component: `next = z+` for input `u`.
#[inline(always)]
fn step(z: &[f64], coeff: &[f64], gain: f64, dt: f64, u: f64, next: &mut [f64]) {
    let n = z.len();
    let acc = z
        .iter()
        .zip(coeff)
        .fold(gain * u, |acc, (z, c)| acc - c * z);
    for j in 0..n - 1 {
        next[j] = z[j] + dt * z[j + 1];
    }
    next[n - 1] = z[n - 1] + dt * acc;
}

#[typetag::serde]
impl Block for ChainFilter {
    fn inputs(&self) -> Vec<InputPort> {
        let u = InputPort::any("u");
        if self.initial.is_empty() {
            vec![u]
        } else {
            vec![u.with_dim(self.initial.len())]
        }
    }
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        // derivatives past `jerk` have no named kind: they are `scalar`
        let input = inputs[0];
        let dim = |s: Signal| {
            if self.initial.is_empty() {
                s.dim
            } else {
                self.initial.len()
            }
        };
        Ok((0..self.order)
            .map(|j| {
                let s = input.map(|s| derivative_signal(dim(s), s.kind, j));
                OutputPort::feedthrough(port_name(j), s)
            })
            .collect())
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        if self.order == 0 || self.order > MAX_ORDER {
            p.push(ParamProblem::new(
                "order",
                format!(
                    "must be from 1 to {MAX_ORDER} (the paper uses 3 for the arm, 4 for the springs), got {}",
                    self.order
                ),
            ));
        }
        check_finite("lambda", self.lambda, &mut p);
        if self.lambda <= 0.0 {
            p.push(ParamProblem::new(
                "lambda",
                format!(
                    "must be positive (a non-positive cut-off makes the filter unstable), got {}",
                    self.lambda
                ),
            ));
        }
        if !self.initial.is_empty() {
            check_vector("initial", &self.initial, &mut p);
        }
        p
    }
    fn stability(&self, period: f64) -> Vec<ParamProblem> {
        let lt = self.lambda * period;
        if lt < 2.0 {
            return Vec::new();
        }
        vec![ParamProblem::new(
            "lambda",
            format!(
                "lambda T = {} * {period} = {} >= 2: the Euler step is unstable (its pole 1 - lambda T = {} is on or outside the unit circle)\n  help: lambda T <= 1 settles without overshoot: `lambda` <= {} (1/s) or a period <= {} s",
                self.lambda,
                rounded(lt),
                rounded(1.0 - lt),
                rounded(1.0 / period),
                rounded(1.0 / self.lambda)
            ),
        )]
    }

    fn prepare(&mut self, setup: &Setup<'_>) -> Result<(), ParamProblem> {
        let n = self.order;
        self.dt = setup.dt;
        if self.initial.is_empty() {
            self.dim = setup.inputs[0].dim;
        } else {
            self.dim = self.initial.len();
        }
        self.gain = self.lambda.powi(n as i32);
        self.coeff = (0..n)
            .map(|j| binomial(n, j) * self.lambda.powi((n - j) as i32))
            .collect();
        self.z = vec![0.0; n * self.dim];
        self.next = self.z.clone();
        self.next_for = vec![0.0; self.dim];
        self.kernel = crate::by_size!(dims::KernelSize::of::<Dyn>(n), |O| Kernel(
            Self::output_for::<Dyn, O>,
            Self::update_for::<Dyn, O>
        ));
        self.reset();
        Ok(())
    }
    fn compiled_form(&self) -> Option<&dyn CompiledForm> {
        Some(self)
    }
    fn reset(&mut self) {
        Self::reset(self)
    }
    fn output(&mut self, c: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        (self.kernel.0)(self, c, u, y)
    }
    fn update(&mut self, c: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        (self.kernel.1)(self, c, u)
    }
}

impl CompiledForm for ChainFilter {
    /// `[Const<d>, Const<n>]`: the dimension and the order.
    fn type_args(&self) -> Vec<GenericArg> {
        vec![dims::fixed(self.dim), dims::fixed(self.order)]
    }
}

crate::register_block!(
    ChainFilter,
    "Eqs. 10, 17: (lambda + d/dt)^n q_s = lambda^n q_o, Euler-discretised (docs/SPECIFICATION.md §4.2)",
    || Box::new(ChainFilter::new(4, 1000.0, vec![1.0, 2.5])),
    params: [
        crate::engine::ParamInfo::new("order", "", "in 1..=16", "order `n` of the chain (the paper: 3 for the arm, Eq. 10; 4 for the springs, Eq. 17)"),
        crate::engine::ParamInfo::new("lambda", "1/s", "> 0 (finite)", "cut-off `lambda`; `lambda dt = 1` settles exactly in `n` cycles"),
        crate::engine::ParamInfo::new("initial", "units of the signal", "each finite (optional)", "`q(0)` per component (the derivatives start at 0); its length is the dimension of `u`; without it the filter starts from its first input (`q(0) = u(0)`)"),
    ],
    ports: "the outputs are `q`, `qd`, `qdd`, `qddd`, then `q4` .. (`order` in all); `u` has the dimension of `initial` (of its wire without one)"
);
