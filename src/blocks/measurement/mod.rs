//! Measurement (docs/SPECIFICATION.md §4.2): what stands between the plant and the
//! controller: noise, the chain low-pass filter, and differences.

mod backward_difference;
mod chain_filter;
mod gaussian_noise;

pub use backward_difference::BackwardDifference;
pub use chain_filter::ChainFilter;
pub use gaussian_noise::GaussianNoise;
