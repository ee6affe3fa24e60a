//! The Fig. 5 graph with ideal blocks: the hand-fused loop of
//! `common/fused.rs` cut into one block per stage, wired like
//! `graphs/fig05_corrupted_arm.ron` (without its two tracking-error
//! helpers, which the fused loop does not compute) and run by the real
//! engine; the counterpart of `common/ideal_fig13.rs`.
//!
//! Each block has its sizes fixed at compile time, its parameters as
//! literal constants and no checks beyond the fused loop's, and calls the
//! fused loop's own functions, so what the graph adds is the cost of calling
//! blocks and the engine's. `benches/ratio.rs` times it next to the fused
//! loop and `tests/hand_fused.rs` checks that it computes the fused loop's
//! signals.

#![allow(dead_code, clippy::needless_range_loop)]

use crate::fused::{
    APPROX_ARM, arm_bias, arm_inverse, arm_mass, filter_coefficients, filter_step, finite,
    kinematic_coefficients, rotate,
};
use crate::ideal_fig13::{SIGMA, get, input, rng, state, through};
use crate::static_step::{Call, output, update};
use fpiac::engine::{
    Block, Cycle, Fault, Graph, InputPort, Inputs, Kind, OutputPort, Outputs, PortProblem, Setup,
    Signal,
};
use fpiac::linalg::solve_fixed;
use fpiac::models::Arm3;
use fpiac::rng::GaussianRng;
use serde::{Deserialize, Serialize};

/// The nominal motion `[q1_N, q3_N] = [t, -0.3]` and its derivatives.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Ideal05Ramp;

#[typetag::serde]
impl Block for Ideal05Ramp {
    fn inputs(&self) -> Vec<InputPort> {
        Vec::new()
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![
            through("q", 2, Kind::Position),
            through("qd", 2, Kind::Velocity),
            through("qdd", 2, Kind::Acceleration),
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
        let t = c.t;
        y.all_mut()[..6].copy_from_slice(&[0.0 + 1.0 * t, -0.3 + 0.0 * t, 1.0, 0.0, 0.0, 0.0]);
        Ok(())
    }
}

/// The exact arm (Table 1) with explicit Euler; `u` drives joints 1 and 2.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Ideal05Plant {
    #[serde(skip)]
    q: [f64; 3],
    #[serde(skip)]
    qd: [f64; 3],
    #[serde(skip)]
    qdd: [f64; 3],
}

#[typetag::serde]
impl Block for Ideal05Plant {
    fn inputs(&self) -> Vec<InputPort> {
        vec![input("u", 2, Kind::Force)]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![
            state("q", 3, Kind::Position),
            state("qd", 3, Kind::Velocity),
            state("qdd", 3, Kind::Acceleration),
        ])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        self.reset();
        Ok(())
    }
    fn reset(&mut self) {
        self.q = [0.0; 3];
        self.qd = [0.0; 3];
        self.qdd = [0.0; 3];
    }
    #[inline(always)]
    fn output(&mut self, _: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let v = y.all_mut();
        v[..3].copy_from_slice(&self.q);
        v[3..6].copy_from_slice(&self.qd);
        v[6..9].copy_from_slice(&self.qdd);
        Ok(())
    }
    #[inline(always)]
    fn update(&mut self, c: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        let deformed = get::<2>(u, 0);
        if !finite(&deformed) {
            return Err(Fault::new("plant input not finite"));
        }
        let exact = Arm3::exact();
        let mut m = arm_mass(&exact, &self.q);
        let h = arm_bias(&exact, &self.q, &self.qd);
        let mut acc = [-h[0], -h[1], -h[2]];
        acc[0] += deformed[0];
        acc[1] += deformed[1];
        solve_fixed(&mut m, &mut acc).map_err(|e| Fault::new(e.to_string()))?;
        if !finite(&acc) {
            return Err(Fault::new("acceleration not finite"));
        }
        for i in 0..3 {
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
pub struct Ideal05Noise {
    #[serde(skip, default = "rng")]
    rng: GaussianRng,
    #[serde(skip)]
    noise: [f64; 3],
}

impl Default for Ideal05Noise {
    fn default() -> Self {
        Ideal05Noise {
            rng: rng(),
            noise: [0.0; 3],
        }
    }
}

#[typetag::serde]
impl Block for Ideal05Noise {
    fn inputs(&self) -> Vec<InputPort> {
        vec![input("u", 3, Kind::Position)]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![through("y", 3, Kind::Position)])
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
        let q = get::<3>(u, 0);
        let mut qo = [0.0; 3];
        for i in 0..3 {
            qo[i] = if SIGMA == 0.0 {
                q[i]
            } else {
                q[i] + SIGMA * self.noise[i]
            };
        }
        y.get_mut(0)[..3].copy_from_slice(&qo);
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

/// The order-3 chain filter on the three joints (lambda = 1000).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Ideal05Filter {
    #[serde(skip)]
    gain: f64,
    #[serde(skip)]
    fc: [f64; 3],
    #[serde(skip)]
    z: [[f64; 3]; 3],
    #[serde(skip)]
    f: [[f64; 3]; 3],
}

impl Default for Ideal05Filter {
    fn default() -> Self {
        let (gain, fc) = filter_coefficients::<3>(1000.0);
        Ideal05Filter {
            gain,
            fc,
            z: [[0.0; 3]; 3],
            f: [[0.0; 3]; 3],
        }
    }
}

#[typetag::serde]
impl Block for Ideal05Filter {
    fn inputs(&self) -> Vec<InputPort> {
        vec![input("u", 3, Kind::Position)]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![
            through("q", 3, Kind::Position),
            through("qd", 3, Kind::Velocity),
            through("qdd", 3, Kind::Acceleration),
        ])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        self.reset();
        Ok(())
    }
    fn reset(&mut self) {
        self.z = [[0.0; 3]; 3];
    }
    #[inline(always)]
    fn output(&mut self, c: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        self.f = filter_step(&self.z, self.gain, &self.fc, &get::<3>(u, 0), c.dt);
        let v = y.all_mut();
        for j in 0..3 {
            v[3 * j..3 * j + 3].copy_from_slice(&self.f[j]);
        }
        Ok(())
    }
    #[inline(always)]
    fn update(&mut self, _: &Cycle, _: &Inputs<'_>) -> Result<(), Fault> {
        for i in 0..3 {
            for j in 0..3 {
                self.z[i][j] = self.f[j][i];
            }
        }
        Ok(())
    }
}

/// Eq. 9a on joint 1: `qdd1_des = qdd1_N + 4 (qd1_N - qd1)`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Ideal05KinematicQ1 {
    #[serde(skip)]
    kc: [f64; 1],
}

impl Default for Ideal05KinematicQ1 {
    fn default() -> Self {
        Ideal05KinematicQ1 {
            kc: kinematic_coefficients([4.0]),
        }
    }
}

#[typetag::serde]
impl Block for Ideal05KinematicQ1 {
    fn inputs(&self) -> Vec<InputPort> {
        vec![
            input("nominal_qd", 1, Kind::Velocity),
            input("nominal_qdd", 1, Kind::Acceleration),
            input("qd", 1, Kind::Velocity),
        ]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![through("desired", 1, Kind::Acceleration)])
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
        let mut d1 = u.get(1)[0];
        d1 += self.kc[0] * (u.get(0)[0] - u.get(2)[0]);
        y.get_mut(0)[0] = d1;
        Ok(())
    }
}

/// Eq. 9b on joint 3, with the integral of the error.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Ideal05KinematicQ3 {
    #[serde(skip)]
    kc: [f64; 3],
    #[serde(skip)]
    e_int: f64,
}

impl Default for Ideal05KinematicQ3 {
    fn default() -> Self {
        Ideal05KinematicQ3 {
            kc: kinematic_coefficients([4.0, 4.0, 4.0]),
            e_int: 0.0,
        }
    }
}

#[typetag::serde]
impl Block for Ideal05KinematicQ3 {
    fn inputs(&self) -> Vec<InputPort> {
        vec![
            input("nominal_q", 1, Kind::Position),
            input("nominal_qd", 1, Kind::Velocity),
            input("nominal_qdd", 1, Kind::Acceleration),
            input("q", 1, Kind::Position),
            input("qd", 1, Kind::Velocity),
        ]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![through("desired", 1, Kind::Acceleration)])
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
        let mut d3 = u.get(2)[0];
        d3 += c[0] * self.e_int;
        d3 += c[1] * (u.get(0)[0] - u.get(3)[0]);
        d3 += c[2] * (u.get(1)[0] - u.get(4)[0]);
        y.get_mut(0)[0] = d3;
        Ok(())
    }
    #[inline(always)]
    fn update(&mut self, c: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        self.e_int += c.dt * (u.get(0)[0] - u.get(3)[0]);
        Ok(())
    }
}

/// `[qdd1_des, qdd3_des]` from the two kinematic blocks.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Ideal05Mux;

#[typetag::serde]
impl Block for Ideal05Mux {
    fn inputs(&self) -> Vec<InputPort> {
        vec![
            input("u0", 1, Kind::Acceleration),
            input("u1", 1, Kind::Acceleration),
        ]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![through("y", 2, Kind::Acceleration)])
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
        let v = [u.get(0)[0], u.get(1)[0]];
        y.get_mut(0)[..2].copy_from_slice(&v);
        Ok(())
    }
}

/// `[qdd1, qdd3]` of the plant's accelerations.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Ideal05Select;

#[typetag::serde]
impl Block for Ideal05Select {
    fn inputs(&self) -> Vec<InputPort> {
        vec![input("u", 3, Kind::Acceleration)]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![through("y", 2, Kind::Acceleration)])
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
        let a = get::<3>(u, 0);
        y.get_mut(0)[..2].copy_from_slice(&[a[0], a[2]]);
        Ok(())
    }
}

/// The approximate arm's inverse dynamics, prescribed `[0, 2]`, actuated
/// `[0, 1]` (used twice: desired and response forces).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Ideal05Inverse;

#[typetag::serde]
impl Block for Ideal05Inverse {
    fn inputs(&self) -> Vec<InputPort> {
        vec![
            input("q", 3, Kind::Position),
            input("qd", 3, Kind::Velocity),
            input("qdd", 2, Kind::Acceleration),
        ]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![through("u", 2, Kind::Force)])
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
        let f = arm_inverse(&APPROX_ARM, &get(u, 0), &get(u, 1), &get(u, 2)).map_err(Fault::new)?;
        y.get_mut(0)[..2].copy_from_slice(&f);
        Ok(())
    }
}

/// The abstract rotation, `R_a = 1e4 N m`, `lambda_a = 0.9`, one cycle of
/// warm-up.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Ideal05Rotation;

#[typetag::serde]
impl Block for Ideal05Rotation {
    fn inputs(&self) -> Vec<InputPort> {
        vec![
            input("desired", 2, Kind::Force),
            input("previous", 2, Kind::Force),
            input("response", 2, Kind::Force),
        ]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![
            through("deformed", 2, Kind::Force),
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
        let u_des = get::<2>(u, 0);
        let (deformed, angle) = if c.k < 1 {
            (u_des, 0.0)
        } else {
            let (v, phi) =
                rotate::<2, 3>(1e4, 0.9, &u_des, &get(u, 1), &get(u, 2)).map_err(Fault::new)?;
            ([v[0], v[1]], phi)
        };
        let v = y.all_mut();
        v[..2].copy_from_slice(&deformed);
        v[2] = angle;
        Ok(())
    }
}

/// The one-cycle delay of the applied torques.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Ideal05Delay {
    #[serde(skip)]
    value: [f64; 2],
}

#[typetag::serde]
impl Block for Ideal05Delay {
    fn inputs(&self) -> Vec<InputPort> {
        vec![input("u", 2, Kind::Force)]
    }
    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![state("y", 2, Kind::Force)])
    }
    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        self.reset();
        Ok(())
    }
    fn reset(&mut self) {
        self.value = [0.0; 2];
    }
    #[inline(always)]
    fn output(&mut self, _: &Cycle, _: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        y.get_mut(0)[..2].copy_from_slice(&self.value);
        Ok(())
    }
    #[inline(always)]
    fn update(&mut self, _: &Cycle, u: &Inputs<'_>) -> Result<(), Fault> {
        self.value = get(u, 0);
        Ok(())
    }
}

/// The graph: the blocks above, named and wired as in
/// `graphs/fig05_corrupted_arm.ron` (dt = 1 ms, 20 s).
pub fn ideal_fig05() -> Graph {
    let mut g = Graph::new("ideal_fig05", 0.001, 20.0);
    g.add("nominal", Ideal05Ramp)
        .add("plant", Ideal05Plant::default())
        .add("noise", Ideal05Noise::default())
        .add("filter", Ideal05Filter::default())
        .add("kinematic_q1", Ideal05KinematicQ1::default())
        .add("kinematic_q3", Ideal05KinematicQ3::default())
        .add("prescribed", Ideal05Mux)
        .add("desired", Ideal05Inverse)
        .add("realised", Ideal05Select)
        .add("response", Ideal05Inverse)
        .add("deformation", Ideal05Rotation)
        .add("delay", Ideal05Delay::default());
    for (from, to) in [
        ("plant.q", "noise.u"),
        ("noise.y", "filter.u"),
        ("nominal.qd[0]", "kinematic_q1.nominal_qd"),
        ("nominal.qdd[0]", "kinematic_q1.nominal_qdd"),
        ("filter.qd[0]", "kinematic_q1.qd"),
        ("nominal.q[1]", "kinematic_q3.nominal_q"),
        ("nominal.qd[1]", "kinematic_q3.nominal_qd"),
        ("nominal.qdd[1]", "kinematic_q3.nominal_qdd"),
        ("filter.q[2]", "kinematic_q3.q"),
        ("filter.qd[2]", "kinematic_q3.qd"),
        ("kinematic_q1.desired", "prescribed.u0"),
        ("kinematic_q3.desired", "prescribed.u1"),
        ("filter.q", "desired.q"),
        ("filter.qd", "desired.qd"),
        ("prescribed.y", "desired.qdd"),
        ("plant.qdd", "realised.u"),
        ("filter.q", "response.q"),
        ("filter.qd", "response.qd"),
        ("realised.y", "response.qdd"),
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

/// Length of [`StaticIdeal05`]'s signal array.
pub const IDEAL05_LEN: usize = 42;

/// The Fig. 5 ideal blocks without the engine, as
/// [`crate::ideal_fig13::StaticIdeal`] for Fig. 13 (`common/static_step.rs`): static calls in a
/// schedule order over constant port ranges, each method inlined or called
/// as `C` says.
pub struct StaticIdeal05<C> {
    /// Number of cycles of a run.
    pub cycles: usize,
    /// The signals of the last cycle (the graph's layout).
    pub sig: [f64; IDEAL05_LEN],
    nominal: Ideal05Ramp,
    plant: Ideal05Plant,
    noise: Ideal05Noise,
    filter: Ideal05Filter,
    kinematic_q1: Ideal05KinematicQ1,
    kinematic_q3: Ideal05KinematicQ3,
    prescribed: Ideal05Mux,
    desired: Ideal05Inverse,
    realised: Ideal05Select,
    response: Ideal05Inverse,
    deformation: Ideal05Rotation,
    delay: Ideal05Delay,
    call: std::marker::PhantomData<C>,
}

impl<C: Call> Default for StaticIdeal05<C> {
    fn default() -> Self {
        Self::new()
    }
}

impl<C: Call> StaticIdeal05<C> {
    /// The ideal blocks at cycle 0.
    pub fn new() -> Self {
        let mut s = StaticIdeal05 {
            cycles: 20_000,
            sig: [0.0; IDEAL05_LEN],
            nominal: Ideal05Ramp,
            plant: Ideal05Plant::default(),
            noise: Ideal05Noise::default(),
            filter: Ideal05Filter::default(),
            kinematic_q1: Ideal05KinematicQ1::default(),
            kinematic_q3: Ideal05KinematicQ3::default(),
            prescribed: Ideal05Mux,
            desired: Ideal05Inverse,
            realised: Ideal05Select,
            response: Ideal05Inverse,
            deformation: Ideal05Rotation,
            delay: Ideal05Delay::default(),
            call: std::marker::PhantomData,
        };
        s.reset();
        s
    }

    /// Back to cycle 0.
    pub fn reset(&mut self) {
        self.sig = [0.0; IDEAL05_LEN];
        self.plant.reset();
        self.noise.reset();
        self.filter.reset();
        self.kinematic_q3.reset();
        self.delay.reset();
    }

    /// Runs every cycle, handing each cycle's signals to `sink`.
    #[inline]
    pub fn run(&mut self, mut sink: impl FnMut(&[f64; IDEAL05_LEN])) -> Result<(), String> {
        for k in 0..self.cycles {
            self.step(k)?;
            sink(&self.sig);
        }
        Ok(())
    }

    /// Cycle `k`, in a valid schedule order of [`ideal_fig05`].
    #[inline]
    fn step(&mut self, k: usize) -> Result<(), String> {
        let c = Cycle::new(k, 0.001);
        let s = self;
        output!(C, s, nominal, c, 0, 6, &[], &[(0, 2), (2, 4), (4, 6)]);
        output!(
            C,
            s,
            plant,
            c,
            6,
            15,
            &[(37, 39)],
            &[(0, 3), (3, 6), (6, 9)]
        );
        output!(C, s, delay, c, 40, 42, &[(37, 39)], &[(0, 2)]);
        output!(C, s, noise, c, 15, 18, &[(6, 9)], &[(0, 3)]);
        output!(
            C,
            s,
            filter,
            c,
            18,
            27,
            &[(15, 18)],
            &[(0, 3), (3, 6), (6, 9)]
        );
        output!(
            C,
            s,
            kinematic_q1,
            c,
            27,
            28,
            &[(2, 3), (4, 5), (21, 22)],
            &[(0, 1)]
        );
        output!(
            C,
            s,
            kinematic_q3,
            c,
            28,
            29,
            &[(1, 2), (3, 4), (5, 6), (20, 21), (23, 24)],
            &[(0, 1)]
        );
        output!(
            C,
            s,
            prescribed,
            c,
            29,
            31,
            &[(27, 28), (28, 29)],
            &[(0, 2)]
        );
        output!(
            C,
            s,
            desired,
            c,
            31,
            33,
            &[(18, 21), (21, 24), (29, 31)],
            &[(0, 2)]
        );
        output!(C, s, realised, c, 33, 35, &[(12, 15)], &[(0, 2)]);
        output!(
            C,
            s,
            response,
            c,
            35,
            37,
            &[(18, 21), (21, 24), (33, 35)],
            &[(0, 2)]
        );
        output!(
            C,
            s,
            deformation,
            c,
            37,
            40,
            &[(31, 33), (40, 42), (35, 37)],
            &[(0, 2), (2, 3)]
        );
        if !s.sig.iter().fold(true, |ok, x| ok & x.is_finite()) {
            return Err(format!("cycle {k}: an output is not finite"));
        }
        update!(C, s, plant, c, &[(37, 39)]);
        update!(C, s, noise, c, &[(6, 9)]);
        update!(C, s, filter, c, &[(15, 18)]);
        update!(
            C,
            s,
            kinematic_q3,
            c,
            &[(1, 2), (3, 4), (5, 6), (20, 21), (23, 24)]
        );
        update!(C, s, delay, c, &[(37, 39)]);
        Ok(())
    }
}

/// The columns of [`StaticIdeal05::sig`], named as in [`ideal_fig05`]'s log.
pub const IDEAL05_COLUMNS: [&str; IDEAL05_LEN] = [
    "nominal.q[0]",
    "nominal.q[1]",
    "nominal.qd[0]",
    "nominal.qd[1]",
    "nominal.qdd[0]",
    "nominal.qdd[1]",
    "plant.q[0]",
    "plant.q[1]",
    "plant.q[2]",
    "plant.qd[0]",
    "plant.qd[1]",
    "plant.qd[2]",
    "plant.qdd[0]",
    "plant.qdd[1]",
    "plant.qdd[2]",
    "noise.y[0]",
    "noise.y[1]",
    "noise.y[2]",
    "filter.q[0]",
    "filter.q[1]",
    "filter.q[2]",
    "filter.qd[0]",
    "filter.qd[1]",
    "filter.qd[2]",
    "filter.qdd[0]",
    "filter.qdd[1]",
    "filter.qdd[2]",
    "kinematic_q1.desired[0]",
    "kinematic_q3.desired[0]",
    "prescribed.y[0]",
    "prescribed.y[1]",
    "desired.u[0]",
    "desired.u[1]",
    "realised.y[0]",
    "realised.y[1]",
    "response.u[0]",
    "response.u[1]",
    "deformation.deformed[0]",
    "deformation.deformed[1]",
    "deformation.angle[0]",
    "delay.y[0]",
    "delay.y[1]",
];
