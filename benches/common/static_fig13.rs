//! The Fig. 13 graph without the engine: the same block structs as
//! `graphs/fig13_springs_affine.ron`, with its parameters, called in a
//! valid schedule order by static dispatch over constant port ranges into
//! one fixed-size signal array (what a code generator would emit). It
//! separates the engine's cost (dynamic dispatch, port lookup, the
//! per-cycle bookkeeping) from the blocks' own: `benches/ratio.rs` times it
//! next to the graph and the hand-fused loop, and `tests/hand_fused.rs`
//! checks that it computes the graph's signals.

#![allow(dead_code)]

use crate::static_step::{Inlined, output, update};
use fpiac::blocks::{
    AbstractRotation, AffineModel, Base, ChainFilter, Delay, GaussianNoise, InverseDynamics,
    Kinematic, Plant, Sum, TanhSine,
};
use fpiac::engine::{Block, Cycle, Kind, Setup, Signal};
use fpiac::models::CoupledSprings;

const DT: f64 = 0.001;
/// Length of the signal array.
pub const LEN: usize = 28;

/// The signal array's columns, named as in the graph's log (blocks in graph
/// order, then ports, then components).
pub const STATIC_FIG13_COLUMNS: [&str; LEN] = [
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
    "response.qdd_free[0]",
    "deformation.deformed[0]",
    "deformation.angle[0]",
    "delay.y[0]",
    "tracking_error.y[0]",
];

/// The blocks of Fig. 13 and their signals.
pub struct StaticFig13 {
    /// Number of cycles of a run.
    pub cycles: usize,
    sig: [f64; LEN],
    nominal: TanhSine,
    plant: Plant,
    noise: GaussianNoise,
    filter: ChainFilter,
    kinematic: Kinematic,
    desired: AffineModel,
    response: InverseDynamics,
    deformation: AbstractRotation,
    delay: Delay,
    tracking_error: Sum,
}

fn prepare(b: &mut dyn Block, inputs: &[Signal]) {
    b.prepare(&Setup { dt: DT, inputs }).unwrap();
}

impl Default for StaticFig13 {
    fn default() -> Self {
        Self::new()
    }
}

impl StaticFig13 {
    /// The blocks with the parameters of `graphs/fig13_springs_affine.ron`.
    pub fn new() -> Self {
        let mut s = StaticFig13 {
            cycles: 10_000,
            sig: [0.0; LEN],
            nominal: TanhSine::new(3.0, 0.5, 2.0, 2.0, 2.5),
            plant: Plant::new(
                Box::new(CoupledSprings::exact()),
                vec![0],
                vec![1.0, 2.5],
                vec![0.0, 0.0],
            ),
            noise: GaussianNoise::new(0.0, 1),
            filter: ChainFilter::new(4, 1000.0, vec![1.0, 2.5]),
            kinematic: Kinematic::new(vec![12.0, 12.0, 12.0, 4.0], Base::Integral),
            desired: AffineModel::new(7.0, -15.0),
            response: InverseDynamics::new(
                Box::new(CoupledSprings::approximate()),
                vec![0],
                vec![0],
            ),
            deformation: AbstractRotation::new(1e6, 0.9),
            delay: Delay::new(vec![0.0]),
            tracking_error: Sum::new(vec![1.0, -1.0]),
        };
        let q1 = Signal::new(1, Kind::Position);
        let q2 = Signal::new(2, Kind::Position);
        let f1 = Signal::new(1, Kind::Force);
        let motion = |j| Signal::new(1, Kind::motion(j).unwrap());
        prepare(&mut s.nominal, &[]);
        prepare(&mut s.plant, &[f1]);
        prepare(&mut s.noise, &[q2]);
        prepare(&mut s.filter, &[q2]);
        let kin = [0, 1, 2, 3, 0, 1, 2].map(motion);
        prepare(&mut s.kinematic, &kin);
        prepare(&mut s.desired, &[motion(3)]);
        let vel = Signal::new(2, Kind::Velocity);
        prepare(&mut s.response, &[q2, vel, motion(2)]);
        prepare(&mut s.deformation, &[f1, f1, f1]);
        prepare(&mut s.delay, &[f1]);
        prepare(&mut s.tracking_error, &[q1, q1]);
        s
    }

    /// Back to cycle 0.
    pub fn reset(&mut self) {
        self.sig = [0.0; LEN];
        self.nominal.reset();
        self.plant.reset();
        self.noise.reset();
        self.filter.reset();
        self.kinematic.reset();
        self.desired.reset();
        self.response.reset();
        self.deformation.reset();
        self.delay.reset();
        self.tracking_error.reset();
    }

    /// Runs every cycle, handing each cycle's signals to `sink`.
    #[inline]
    pub fn run(&mut self, mut sink: impl FnMut(&[f64; LEN])) -> Result<(), String> {
        for k in 0..self.cycles {
            self.step(k)?;
            sink(&self.sig);
        }
        Ok(())
    }

    /// Cycle `k`: the outputs in schedule order, the finite check, the
    /// updates of the blocks with a state.
    #[inline]
    fn step(&mut self, k: usize) -> Result<(), String> {
        let c = Cycle::new(k, DT);
        let s = self;
        output!(
            Inlined,
            s,
            nominal,
            c,
            0,
            4,
            &[],
            &[(0, 1), (1, 2), (2, 3), (3, 4)]
        );
        output!(
            Inlined,
            s,
            plant,
            c,
            4,
            10,
            &[(24, 25)],
            &[(0, 2), (2, 4), (4, 6)]
        );
        output!(Inlined, s, noise, c, 10, 12, &[(4, 6)], &[(0, 2)]);
        output!(
            Inlined,
            s,
            filter,
            c,
            12,
            20,
            &[(10, 12)],
            &[(0, 2), (2, 4), (4, 6), (6, 8)]
        );
        output!(
            Inlined,
            s,
            kinematic,
            c,
            20,
            21,
            &[(0, 1), (1, 2), (2, 3), (3, 4), (13, 14), (15, 16), (17, 18)],
            &[(0, 1)]
        );
        output!(Inlined, s, desired, c, 21, 22, &[(20, 21)], &[(0, 1)]);
        output!(Inlined, s, delay, c, 26, 27, &[(24, 25)], &[(0, 1)]);
        output!(
            Inlined,
            s,
            response,
            c,
            22,
            24,
            &[(12, 14), (14, 16), (8, 9)],
            &[(0, 1), (1, 2)]
        );
        output!(
            Inlined,
            s,
            deformation,
            c,
            24,
            26,
            &[(21, 22), (26, 27), (22, 23)],
            &[(0, 1), (1, 2)]
        );
        output!(
            Inlined,
            s,
            tracking_error,
            c,
            27,
            28,
            &[(0, 1), (5, 6)],
            &[(0, 1)]
        );
        if !s.sig.iter().fold(true, |ok, x| ok & x.is_finite()) {
            return Err(format!("cycle {k}: an output is not finite"));
        }
        update!(Inlined, s, plant, c, &[(24, 25)]);
        update!(Inlined, s, noise, c, &[(4, 6)]);
        update!(Inlined, s, filter, c, &[(10, 12)]);
        update!(
            Inlined,
            s,
            kinematic,
            c,
            &[(0, 1), (1, 2), (2, 3), (3, 4), (13, 14), (15, 16), (17, 18)]
        );
        update!(Inlined, s, delay, c, &[(24, 25)]);
        Ok(())
    }
}
