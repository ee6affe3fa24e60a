//! `GaussianNoise`: additive measurement noise.

use crate::blocks::check_finite;
use crate::engine::{
    Block, Cycle, Fault, InputPort, Inputs, OutputPort, Outputs, ParamProblem, PortProblem, Setup,
    Signal,
};
use crate::rng::GaussianRng;
use serde::{Deserialize, Serialize};

/// Additive Gaussian noise (SPEC §4.2): `y = u + N(0, sigma^2)`, one
/// independent deviate per component per cycle, drawn component by
/// component from a seeded portable generator ([`GaussianRng`]).
/// `sigma = 0` is an exact pass-through. In the paper `q^o = q + N(t)`.
///
/// - Parameters: `sigma` (>= 0, units of the signal), `seed` (default 1).
/// - Inputs: `u` (any). Outputs: `y` (type of `u`, feedthrough).
/// - State: the generator and the deviates of the current cycle, drawn in
///   the previous update (so that `output` leaves the state alone);
///   reseeded on reset.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaussianNoise {
    /// Standard deviation.
    pub sigma: f64,
    /// Seed of the generator.
    #[serde(default = "default_seed")]
    pub seed: u64,
    #[serde(skip, default = "fresh")]
    rng: GaussianRng,
    #[serde(skip)]
    current: Vec<f64>,
}

fn default_seed() -> u64 {
    1
}

fn fresh() -> GaussianRng {
    GaussianRng::new(1)
}

impl GaussianNoise {
    /// Noise of standard deviation `sigma` from generator seed `seed`.
    pub fn new(sigma: f64, seed: u64) -> Self {
        GaussianNoise {
            sigma,
            seed,
            rng: GaussianRng::new(seed),
            current: Vec::new(),
        }
    }
}

impl GaussianNoise {
    fn draw(&mut self) {
        for z in &mut self.current {
            *z = self.rng.normal();
        }
    }
}

#[typetag::serde]
impl Block for GaussianNoise {
    fn inputs(&self) -> Vec<InputPort> {
        vec![InputPort::any("u")]
    }
    fn outputs(&self, inputs: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        Ok(vec![OutputPort::feedthrough("y", inputs[0])])
    }
    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        check_finite("sigma", self.sigma, &mut p);
        if self.sigma < 0.0 {
            p.push(ParamProblem::new(
                "sigma",
                format!(
                    "a standard deviation cannot be negative, got {}",
                    self.sigma
                ),
            ));
        }
        p
    }
    fn prepare(&mut self, setup: &Setup<'_>) -> Result<(), String> {
        self.current = vec![0.0; setup.inputs[0].dim];
        self.reset();
        Ok(())
    }
    fn reset(&mut self) {
        self.rng = GaussianRng::new(self.seed);
        self.draw();
    }
    #[inline]
    fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let y = y.get_mut(0);
        for ((y, u), z) in y.iter_mut().zip(u.get(0)).zip(&self.current) {
            *y = if self.sigma == 0.0 {
                *u
            } else {
                u + self.sigma * z
            };
        }
        Ok(())
    }
    #[inline]
    fn update(&mut self, _: &Cycle, _: &Inputs<'_>) -> Result<(), Fault> {
        self.draw();
        Ok(())
    }
}

crate::register_block!(
    GaussianNoise,
    "measurement noise y = u + N(0, sigma^2), seeded and portable (SPEC 4.2)",
    || Box::new(GaussianNoise::new(1e-5, 1)),
    params: [
        crate::engine::ParamInfo::new("sigma", "units of the signal", ">= 0 (finite)", "standard deviation; 0 passes `u` through exactly"),
        crate::engine::ParamInfo::new("seed", "", "any u64", "seed of the portable generator").or("1"),
    ]
);
