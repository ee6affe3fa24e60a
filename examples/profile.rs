//! A fixed workload for profilers (callgrind, perf): runs a figure graph, or
//! its hand-fused baseline, `ROUNDS` times with logging off.
//!
//! ```sh
//! cargo build --release --example profile
//! valgrind --tool=callgrind target/release/examples/profile fig13 graph 1
//! valgrind --tool=callgrind target/release/examples/profile fig13 fused 1
//! ```
//!
//! Arguments: `fig13`, `fig05` or a graph file (`graph` only), `graph`,
//! `compiled` (the modules of `examples/compiled/`, fig13 or fig05) or
//! `fused` (`fig13` or `fig05`), `floor` (`fig13` or `fig05`: the fused
//! loop doing the graph's work besides, `run_as_graph`), the number of rounds
//! (default 1; each round is one full run).
//! Prints the time per cycle.

#[rustfmt::skip]
#[path = "compiled/fig05.rs"]
mod compiled_fig05;
#[rustfmt::skip]
#[path = "compiled/fig13.rs"]
mod compiled_fig13;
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
        other if other.ends_with(".ron") => other,
        other => {
            return Err(format!("unknown figure `{other}` (fig13, fig05 or a .ron file)").into());
        }
    };
    match what {
        "graph" => {
            let mut sim = Graph::load(file)?.build()?;
            sim.set_recording(false);
            let t = std::time::Instant::now();
            for _ in 0..rounds {
                sim.reset();
                sim.run()?;
            }
            let per = t.elapsed().as_secs_f64() / (rounds * sim.cycles()).max(1) as f64;
            println!("{:.1} ns/cycle", per * 1e9);
        }
        "compiled" => {
            let mut sim = Graph::load(file)?.build()?;
            sim.set_recording(false);
            let t = std::time::Instant::now();
            if figure == "fig13" {
                let mut k = compiled_fig13::Compiled::new(&sim)?;
                for _ in 0..rounds {
                    sim.reset();
                    fpiac::engine::Kernel::reset(&mut k);
                    sim.run_kernel(&mut k)?;
                }
            } else if figure == "fig05" {
                let mut k = compiled_fig05::Compiled::new(&sim)?;
                for _ in 0..rounds {
                    sim.reset();
                    fpiac::engine::Kernel::reset(&mut k);
                    sim.run_kernel(&mut k)?;
                }
            } else {
                return Err("`compiled`: fig13 or fig05 (examples/compiled/)".into());
            }
            let per = t.elapsed().as_secs_f64() / (rounds * sim.cycles()).max(1) as f64;
            println!("{:.1} ns/cycle", per * 1e9);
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
        "floor" => {
            for _ in 0..rounds {
                if figure == "fig13" {
                    let mut f = fused::Fig13::new();
                    f.run_as_graph(f64::INFINITY, |s| {
                        std::hint::black_box(s);
                    })?;
                } else {
                    let mut f = fused::Fig05::new();
                    f.run_as_graph(f64::INFINITY, |s| {
                        std::hint::black_box(s);
                    })?;
                }
            }
        }
        other => {
            return Err(
                format!("unknown workload `{other}` (graph, compiled, fused or floor)").into(),
            );
        }
    }
    Ok(())
}
