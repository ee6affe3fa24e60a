//! The Fig. 13 graph with ideal blocks: the hand-fused loop of
//! `common/fused.rs` cut into one block per stage, wired like
//! `graphs/fig13_springs_affine.ron` (without its `tracking_error` helper,
//! which the fused loop does not compute) and run by the real engine.
//!
//! Each block has its sizes fixed at compile time, its parameters as
//! literal constants and no checks beyond the fused loop's, so it costs what
//! the fused stage costs; what the graph adds is then the engine's alone
//! (one dynamic call per block method, port views, the per-cycle
//! bookkeeping). `benches/ratio.rs` times it next to the fused loop: the
//! floor of any graph of dynamically dispatched blocks, and
//! `tests/hand_fused.rs` checks that it computes the fused loop's signals.

#![allow(dead_code, clippy::needless_range_loop)]

use crate::fused::{
    APPROX_SPRINGS, EXACT_SPRINGS, filter_coefficients, filter_step, finite,
    kinematic_coefficients, rotate, tanh_sine,
};
use crate::static_step::{Call, output, update};
use fpiac::engine::{
    Block, Cycle, Fault, Graph, InputPort, Inputs, Kind, OutputPort, Outputs, PortProblem, Setup,
    Signal,
};
use fpiac::rng::GaussianRng;
use serde::{Deserialize, Serialize};

pub(crate) fn input(name: &str, dim: usize, kind: Kind) -> InputPort {
    InputPort::typed(name, Signal::new(dim, kind))
}

pub(crate) fn through(name: &str, dim: usize, kind: Kind) -> OutputPort {
    OutputPort::feedthrough(name, Some(Signal::new(dim, kind)))
}

pub(crate) fn state(name: &str, dim: usize, kind: Kind) -> OutputPort {
    OutputPort::state(name, Some(Signal::new(dim, kind)))
}

/// The first `N` components of input port `i`.
#[inline(always)]
pub(crate) fn get<const N: usize>(u: &Inputs<'_>, i: usize) -> [f64; N] {
    let mut out = [0.0; N];
    out.copy_from_slice(&u.get(i)[..N]);
    out
}

/// Eq. 18's nominal motion (no inputs).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct IdealTrajectory;

#[typetag::serde]
impl Block for IdealTrajectory {
    fn inputs(&self) -> Vec<InputPort> {
        Vec::new()
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![
            through("q", 1, Kind::Position),
            through("qd", 1, Kind::Velocity),
            through("qdd", 1, Kind::Acceleration),
            through("qddd", 1, Kind::Jerk),
        ])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        Ok(())
    }
    fn reset(&mut self) {}
    fn has_state(&self) -> bool {
        false
    }
    #[inline(always)]
    fn output(&mut self, c: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let q = tanh_sine(c.t);
        y.all_mut()[..4].copy_from_slice(&q);
        Ok(())
    }
}

/// The springs plant with explicit Euler.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct IdealPlant {
    #[serde(skip)]
    q: [f64; 2],
    #[serde(skip)]
    qd: [f64; 2],
    #[serde(skip)]
    qdd: [f64; 2],
}

#[typetag::serde]
impl Block for IdealPlant {
    fn inputs(&self) -> Vec<InputPort> {
        vec![input("u", 1, Kind::Force)]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![
            state("q", 2, Kind::Position),
            state("qd", 2, Kind::Velocity),
            state("qdd", 2, Kind::Acceleration),
        ])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        self.reset();
        Ok(())
    }
    fn reset(&mut self) {
        self.q = [1.0, 2.5];
        self.qd = [0.0, 0.0];
        self.qdd = [0.0, 0.0];
    }
    #[inline(always)]
    fn output(&mut self, _: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let v = y.all_mut();
        v[..2].copy_from_slice(&self.q);
        v[2..4].copy_from_slice(&self.qd);
        v[4..6].copy_from_slice(&self.qdd);
        Ok(())
    }
    #[inline(always)]
    fn update(&mut self, c: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        let deformed = u.get(0)[0];
        if !deformed.is_finite() {
            return Err(Fault::new("plant input not finite"));
        }
        let e = EXACT_SPRINGS;
        let h = e.bias(&self.q, &self.qd).map_err(Fault::new)?;
        let acc = [(-h[0] + deformed) / e.m1, -h[1] / e.m2];
        if !finite(&acc) {
            return Err(Fault::new("acceleration not finite"));
        }
        for i in 0..2 {
            self.q[i] += c.dt * self.qd[i];
            self.qd[i] += c.dt * acc[i];
        }
        if !(finite(&self.q) && finite(&self.qd)) {
            return Err(Fault::new("state not finite"));
        }
        self.qdd = acc;
        Ok(())
    }
}

/// The measurement noise (sigma = 0, seed 1: the draws are made but not
/// added, as in the fused loop).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IdealNoise {
    #[serde(skip, default = "rng")]
    rng: GaussianRng,
    #[serde(skip)]
    noise: [f64; 2],
}

pub(crate) fn rng() -> GaussianRng {
    GaussianRng::new(1)
}

impl Default for IdealNoise {
    fn default() -> Self {
        IdealNoise {
            rng: rng(),
            noise: [0.0; 2],
        }
    }
}

pub(crate) const SIGMA: f64 = 0.0;

#[typetag::serde]
impl Block for IdealNoise {
    fn inputs(&self) -> Vec<InputPort> {
        vec![input("u", 2, Kind::Position)]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![through("y", 2, Kind::Position)])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        self.reset();
        Ok(())
    }
    fn reset(&mut self) {
        self.rng = rng();
        for z in &mut self.noise {
            *z = self.rng.normal();
        }
    }
    #[inline(always)]
    fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let q = get::<2>(u, 0);
        let mut qo = [0.0; 2];
        for i in 0..2 {
            qo[i] = if SIGMA == 0.0 {
                q[i]
            } else {
                q[i] + SIGMA * self.noise[i]
            };
        }
        y.get_mut(0)[..2].copy_from_slice(&qo);
        Ok(())
    }
    #[inline(always)]
    fn update(&mut self, _: &Cycle, _: &Inputs<'_>) -> Result<(), Fault> {
        for z in &mut self.noise {
            *z = self.rng.normal();
        }
        Ok(())
    }
}

/// The order-4 chain filter on two coordinates (lambda = 1000).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IdealFilter {
    #[serde(skip)]
    gain: f64,
    #[serde(skip)]
    fc: [f64; 4],
    #[serde(skip)]
    z: [[f64; 4]; 2],
    #[serde(skip)]
    f: [[f64; 2]; 4],
}

impl Default for IdealFilter {
    fn default() -> Self {
        let (gain, fc) = filter_coefficients::<4>(1000.0);
        IdealFilter {
            gain,
            fc,
            z: [[0.0; 4]; 2],
            f: [[0.0; 2]; 4],
        }
    }
}

#[typetag::serde]
impl Block for IdealFilter {
    fn inputs(&self) -> Vec<InputPort> {
        vec![input("u", 2, Kind::Position)]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![
            through("q", 2, Kind::Position),
            through("qd", 2, Kind::Velocity),
            through("qdd", 2, Kind::Acceleration),
            through("qddd", 2, Kind::Jerk),
        ])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        self.reset();
        Ok(())
    }
    fn reset(&mut self) {
        self.z = [[1.0, 0.0, 0.0, 0.0], [2.5, 0.0, 0.0, 0.0]];
    }
    #[inline(always)]
    fn output(&mut self, c: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        self.f = filter_step(&self.z, self.gain, &self.fc, &get::<2>(u, 0), c.dt);
        let v = y.all_mut();
        for j in 0..4 {
            v[2 * j..2 * j + 2].copy_from_slice(&self.f[j]);
        }
        Ok(())
    }
    #[inline(always)]
    fn update(&mut self, _: &Cycle, _: &Inputs<'_>) -> Result<(), Fault> {
        for i in 0..2 {
            for j in 0..4 {
                self.z[i][j] = self.f[j][i];
            }
        }
        Ok(())
    }
}

/// The kinematic block of order 3 on mass 2 (Eq. 16).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IdealKinematic {
    #[serde(skip)]
    kc: [f64; 4],
    #[serde(skip)]
    e_int: f64,
}

impl Default for IdealKinematic {
    fn default() -> Self {
        IdealKinematic {
            kc: kinematic_coefficients([12.0, 12.0, 12.0, 4.0]),
            e_int: 0.0,
        }
    }
}

#[typetag::serde]
impl Block for IdealKinematic {
    fn inputs(&self) -> Vec<InputPort> {
        vec![
            input("nominal_q", 1, Kind::Position),
            input("nominal_qd", 1, Kind::Velocity),
            input("nominal_qdd", 1, Kind::Acceleration),
            input("nominal_qddd", 1, Kind::Jerk),
            input("q", 1, Kind::Position),
            input("qd", 1, Kind::Velocity),
            input("qdd", 1, Kind::Acceleration),
        ]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![through("desired", 1, Kind::Jerk)])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        self.reset();
        Ok(())
    }
    fn reset(&mut self) {
        self.e_int = 0.0;
    }
    #[inline(always)]
    fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let c = &self.kc;
        let mut desired = u.get(3)[0];
        desired += c[0] * self.e_int;
        desired += c[1] * (u.get(0)[0] - u.get(4)[0]);
        desired += c[2] * (u.get(1)[0] - u.get(5)[0]);
        desired += c[3] * (u.get(2)[0] - u.get(6)[0]);
        y.get_mut(0)[0] = desired;
        Ok(())
    }
    #[inline(always)]
    fn update(&mut self, c: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        self.e_int += c.dt * (u.get(0)[0] - u.get(4)[0]);
        Ok(())
    }
}

/// The affine model `Q1 = 7 q2''' - 15 N` (Eq. 15).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct IdealAffine;

#[typetag::serde]
impl Block for IdealAffine {
    fn inputs(&self) -> Vec<InputPort> {
        vec![input("desired", 1, Kind::Jerk)]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![through("u", 1, Kind::Force)])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        Ok(())
    }
    fn reset(&mut self) {}
    fn has_state(&self) -> bool {
        false
    }
    #[inline(always)]
    fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        y.get_mut(0)[0] = 7.0 * u.get(0)[0] + -15.0;
        Ok(())
    }
}

/// The approximate reference model: Eq. 14a solved for `Q1`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct IdealResponse;

#[typetag::serde]
impl Block for IdealResponse {
    fn inputs(&self) -> Vec<InputPort> {
        vec![
            input("q", 2, Kind::Position),
            input("qd", 2, Kind::Velocity),
            input("qdd", 1, Kind::Acceleration),
        ]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![through("u", 1, Kind::Force)])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        Ok(())
    }
    fn reset(&mut self) {}
    fn has_state(&self) -> bool {
        false
    }
    #[inline(always)]
    fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let (q, qd, qdd_p) = (get::<2>(u, 0), get::<2>(u, 1), u.get(2)[0]);
        if !(finite(&q) && finite(&qd) && qdd_p.is_finite()) {
            return Err(Fault::new("response input not finite"));
        }
        let a = APPROX_SPRINGS;
        let h = a.bias(&q, &qd).map_err(Fault::new)?;
        let mut x0 = -h[0];
        x0 -= a.m1 * qdd_p;
        y.get_mut(0)[0] = -x0;
        Ok(())
    }
}

/// The abstract rotation, `R_a = 1e6 N`, `lambda_a = 0.9`, one cycle of
/// warm-up.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct IdealRotation;

#[typetag::serde]
impl Block for IdealRotation {
    fn inputs(&self) -> Vec<InputPort> {
        vec![
            input("desired", 1, Kind::Force),
            input("previous", 1, Kind::Force),
            input("response", 1, Kind::Force),
        ]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![
            through("deformed", 1, Kind::Force),
            through("angle", 1, Kind::Angle),
        ])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        Ok(())
    }
    fn reset(&mut self) {}
    fn has_state(&self) -> bool {
        false
    }
    #[inline(always)]
    fn output(&mut self, c: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let u_des = u.get(0)[0];
        let (deformed, angle) = if c.k < 1 {
            (u_des, 0.0)
        } else {
            let (v, phi) = rotate::<1, 2>(1e6, 0.9, &[u_des], &[u.get(1)[0]], &[u.get(2)[0]])
                .map_err(Fault::new)?;
            (v[0], phi)
        };
        let v = y.all_mut();
        v[0] = deformed;
        v[1] = angle;
        Ok(())
    }
}

/// The one-cycle delay of the applied force.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct IdealDelay {
    #[serde(skip)]
    value: f64,
}

#[typetag::serde]
impl Block for IdealDelay {
    fn inputs(&self) -> Vec<InputPort> {
        vec![input("u", 1, Kind::Force)]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![state("y", 1, Kind::Force)])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        self.reset();
        Ok(())
    }
    fn reset(&mut self) {
        self.value = 0.0;
    }
    #[inline(always)]
    fn output(&mut self, _: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        y.get_mut(0)[0] = self.value;
        Ok(())
    }
    #[inline(always)]
    fn update(&mut self, _: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        self.value = u.get(0)[0];
        Ok(())
    }
}

/// The graph: the blocks above, named and wired as in
/// `graphs/fig13_springs_affine.ron` (dt = 1 ms, 10 s).
pub fn ideal_fig13() -> Graph {
    let mut g = Graph::new("ideal_fig13", 0.001, 10.0);
    g.add("nominal", IdealTrajectory)
        .add("plant", IdealPlant::default())
        .add("noise", IdealNoise::default())
        .add("filter", IdealFilter::default())
        .add("kinematic", IdealKinematic::default())
        .add("desired", IdealAffine)
        .add("response", IdealResponse)
        .add("deformation", IdealRotation)
        .add("delay", IdealDelay::default());
    for (from, to) in [
        ("plant.q", "noise.u"),
        ("noise.y", "filter.u"),
        ("nominal.q", "kinematic.nominal_q"),
        ("nominal.qd", "kinematic.nominal_qd"),
        ("nominal.qdd", "kinematic.nominal_qdd"),
        ("nominal.qddd", "kinematic.nominal_qddd"),
        ("filter.q[1]", "kinematic.q"),
        ("filter.qd[1]", "kinematic.qd"),
        ("filter.qdd[1]", "kinematic.qdd"),
        ("kinematic.desired", "desired.desired"),
        ("filter.q", "response.q"),
        ("filter.qd", "response.qd"),
        ("plant.qdd[0]", "response.qdd"),
        ("desired.u", "deformation.desired"),
        ("delay.y", "deformation.previous"),
        ("response.u", "deformation.response"),
        ("deformation.deformed", "delay.u"),
        ("deformation.deformed", "plant.u"),
    ] {
        g.connect(from, to);
    }
    g
}

/// Length of [`StaticIdeal`]'s signal array.
pub const IDEAL_LEN: usize = 26;

/// The ideal blocks without the engine: called in the graph's schedule
/// order by static dispatch over constant port ranges into one fixed-size
/// signal array, each method inlined or called as `C` says. Between the
/// fused loop and [`ideal_fig13`] run by the engine, it splits the
/// engine's cost from the cost of calling blocks at all.
pub struct StaticIdeal<C> {
    /// Number of cycles of a run.
    pub cycles: usize,
    /// The signals of the last cycle (the graph's layout: blocks in graph
    /// order, then ports, then components).
    pub sig: [f64; IDEAL_LEN],
    nominal: IdealTrajectory,
    plant: IdealPlant,
    noise: IdealNoise,
    filter: IdealFilter,
    kinematic: IdealKinematic,
    desired: IdealAffine,
    response: IdealResponse,
    deformation: IdealRotation,
    delay: IdealDelay,
    call: std::marker::PhantomData<C>,
}

impl<C: Call> Default for StaticIdeal<C> {
    fn default() -> Self {
        Self::new()
    }
}

impl<C: Call> StaticIdeal<C> {
    /// The ideal blocks at cycle 0.
    pub fn new() -> Self {
        let mut s = StaticIdeal {
            cycles: 10_000,
            sig: [0.0; IDEAL_LEN],
            nominal: IdealTrajectory,
            plant: IdealPlant::default(),
            noise: IdealNoise::default(),
            filter: IdealFilter::default(),
            kinematic: IdealKinematic::default(),
            desired: IdealAffine,
            response: IdealResponse,
            deformation: IdealRotation,
            delay: IdealDelay::default(),
            call: std::marker::PhantomData,
        };
        s.reset();
        s
    }

    /// Back to cycle 0.
    pub fn reset(&mut self) {
        self.sig = [0.0; IDEAL_LEN];
        self.plant.reset();
        self.noise.reset();
        self.filter.reset();
        self.kinematic.reset();
        self.delay.reset();
    }

    /// Runs every cycle, handing each cycle's signals to `sink`.
    #[inline]
    pub fn run(&mut self, mut sink: impl FnMut(&[f64; IDEAL_LEN])) -> Result<(), String> {
        for k in 0..self.cycles {
            self.step(k)?;
            sink(&self.sig);
        }
        Ok(())
    }

    /// Cycle `k`, in the engine's schedule order for [`ideal_fig13`].
    #[inline]
    fn step(&mut self, k: usize) -> Result<(), String> {
        let c = Cycle::new(k, 0.001);
        let s = self;
        output!(
            C,
            s,
            nominal,
            c,
            0,
            4,
            &[],
            &[(0, 1), (1, 2), (2, 3), (3, 4)]
        );
        output!(
            C,
            s,
            plant,
            c,
            4,
            10,
            &[(23, 24)],
            &[(0, 2), (2, 4), (4, 6)]
        );
        output!(C, s, noise, c, 10, 12, &[(4, 6)], &[(0, 2)]);
        output!(
            C,
            s,
            filter,
            c,
            12,
            20,
            &[(10, 12)],
            &[(0, 2), (2, 4), (4, 6), (6, 8)]
        );
        output!(
            C,
            s,
            kinematic,
            c,
            20,
            21,
            &[(0, 1), (1, 2), (2, 3), (3, 4), (13, 14), (15, 16), (17, 18)],
            &[(0, 1)]
        );
        output!(C, s, desired, c, 21, 22, &[(20, 21)], &[(0, 1)]);
        output!(C, s, delay, c, 25, 26, &[(23, 24)], &[(0, 1)]);
        output!(
            C,
            s,
            response,
            c,
            22,
            23,
            &[(12, 14), (14, 16), (8, 9)],
            &[(0, 1)]
        );
        output!(
            C,
            s,
            deformation,
            c,
            23,
            25,
            &[(21, 22), (25, 26), (22, 23)],
            &[(0, 1), (1, 2)]
        );
        if !s.sig.iter().fold(true, |ok, x| ok & x.is_finite()) {
            return Err(format!("cycle {k}: an output is not finite"));
        }
        update!(C, s, plant, c, &[(23, 24)]);
        update!(C, s, noise, c, &[(4, 6)]);
        update!(C, s, filter, c, &[(10, 12)]);
        update!(
            C,
            s,
            kinematic,
            c,
            &[(0, 1), (1, 2), (2, 3), (3, 4), (13, 14), (15, 16), (17, 18)]
        );
        update!(C, s, delay, c, &[(23, 24)]);
        Ok(())
    }
}

/// The columns of [`StaticIdeal::sig`], named as in [`ideal_fig13`]'s log.
pub const IDEAL_COLUMNS: [&str; IDEAL_LEN] = [
    "nominal.q[0]",
    "nominal.qd[0]",
    "nominal.qdd[0]",
    "nominal.qddd[0]",
    "plant.q[0]",
    "plant.q[1]",
    "plant.qd[0]",
    "plant.qd[1]",
    "plant.qdd[0]",
    "plant.qdd[1]",
    "noise.y[0]",
    "noise.y[1]",
    "filter.q[0]",
    "filter.q[1]",
    "filter.qd[0]",
    "filter.qd[1]",
    "filter.qdd[0]",
    "filter.qdd[1]",
    "filter.qddd[0]",
    "filter.qddd[1]",
    "kinematic.desired[0]",
    "desired.u[0]",
    "response.u[0]",
    "deformation.deformed[0]",
    "deformation.angle[0]",
    "delay.y[0]",
];
