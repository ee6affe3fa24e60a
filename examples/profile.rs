//! A fixed workload for profilers (callgrind, perf): runs a figure graph, or
//! its hand-fused baseline, `ROUNDS` times with logging off.
//!
//! ```sh
//! cargo build --release --example profile
//! valgrind --tool=callgrind target/release/examples/profile fig13 graph 1
//! valgrind --tool=callgrind target/release/examples/profile fig13 fused 1
//! ```
//!
//! Arguments: `fig13` or `fig05`, `graph` or `fused`, the number of rounds
//! (default 1; each round is one full run of 10,000 cycles).

#[path = "../benches/common/fused.rs"]
mod fused;

use fpiac::engine::Graph;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let figure = args.first().map_or("fig13", String::as_str);
    let what = args.get(1).map_or("graph", String::as_str);
    let rounds: usize = args.get(2).map_or(Ok(1), |r| r.parse())?;
    let file = match figure {
        "fig13" => "graphs/fig13_springs_affine.ron",
        "fig05" => "graphs/fig05_corrupted_arm.ron",
        other => return Err(format!("unknown figure `{other}` (fig13 or fig05)").into()),
    };
    match what {
        "graph" => {
            let mut sim = Graph::load(file)?.build()?;
            sim.set_recording(false);
            for _ in 0..rounds {
                sim.reset();
                sim.run()?;
            }
        }
        "fused" => {
            for _ in 0..rounds {
                if figure == "fig13" {
                    let mut f = fused::Fig13::new();
                    f.run(|r| {
                        std::hint::black_box(r);
                    })?;
                } else {
                    let mut f = fused::Fig05::new();
                    f.run(|r| {
                        std::hint::black_box(r);
                    })?;
                }
            }
        }
        other => return Err(format!("unknown workload `{other}` (graph or fused)").into()),
    }
    Ok(())
}
