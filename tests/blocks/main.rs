//! Each block driven alone (bdsim style), mirroring `src/blocks`.

mod control;
mod control_robots;
mod deformation;
mod dynamics;
mod expression;
mod fast_paths;
mod fixed_sizes;
mod kinematic;
mod linear;
mod math;
mod measurement;
mod nonlinear;
mod plant;
mod routing;
mod signals;
mod sources;
