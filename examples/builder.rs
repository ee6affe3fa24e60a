//! Building `graphs/demo_filtered_sine.ron` in Rust, running it, and
//! comparing with the file: `cargo run --example builder`.

use fpiac::blocks::{ChainFilter, Delay, Gain, GaussianNoise, Sine, Sum};
use fpiac::engine::Graph;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut g = Graph::new("demo_filtered_sine", 0.001, 2.0);
    g.add("source", Sine::new(vec![1.0], vec![std::f64::consts::TAU]))
        .add("noise", GaussianNoise::new(0.05, 7))
        .add("filter", ChainFilter::new(2, 50.0, vec![0.0]))
        .add("error", Sum::new(vec![1.0, -1.0]))
        .add("gain", Gain::new(0.2))
        .add("next", Sum::new(vec![1.0, 1.0]))
        .add("delay", Delay::new(vec![0.0]))
        .connect("source.q", "noise.u")
        .connect("noise.y", "filter.u")
        .connect("filter.q", "error.u0")
        .connect("delay.y", "error.u1")
        .connect("error.y", "gain.u")
        .connect("delay.y", "next.u0")
        .connect("gain.y", "next.u1")
        .connect("next.y", "delay.u")
        .record(["source.q", "noise.y", "filter.q", "filter.qd", "delay.y"]);
    let mut in_code = g.build()?;
    in_code.run()?;
    let mut from_file = Graph::load("graphs/demo_filtered_sine.ron")?.build()?;
    from_file.run()?;
    let same = in_code.log() == from_file.log();
    let x = in_code.log().column("delay.y[0]").unwrap_or_default();
    println!(
        "{} cycles; final x = {:.6}; identical to the RON file: {same}",
        in_code.log().rows(),
        x.last().copied().unwrap_or(f64::NAN)
    );
    Ok(())
}
