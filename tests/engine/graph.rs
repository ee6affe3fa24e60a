//! The builder API gives the same graph as the RON file, and a graph can be
//! reset and run again.

use fpiac::blocks::{ChainFilter, Delay, Gain, GaussianNoise, Sine, Sum};
use fpiac::engine::Graph;

/// `graphs/demo_filtered_sine.ron`, built in code.
fn demo_in_code() -> Graph {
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
    g
}

#[test]
fn code_built_graph_equals_the_ron_file() {
    let mut from_file = Graph::load("graphs/demo_filtered_sine.ron")
        .unwrap()
        .build()
        .unwrap();
    let mut from_code = demo_in_code().build().unwrap();
    from_file.run().unwrap();
    from_code.run().unwrap();
    assert_eq!(from_file.log().columns(), from_code.log().columns());
    assert_eq!(from_file.log().rows(), 2000);
    assert_eq!(from_file.log(), from_code.log(), "bit-identical signals");
}

#[test]
fn reset_runs_again_identically() {
    let mut sim = demo_in_code().build().unwrap();
    sim.run().unwrap();
    let first = sim.log().clone();
    sim.reset();
    assert_eq!(sim.cycle(), 0);
    assert_eq!(sim.log().rows(), 0);
    sim.run().unwrap();
    assert_eq!(&first, sim.log());
}

#[test]
fn block_order_in_the_file_does_not_change_the_signals() {
    let text = std::fs::read_to_string("graphs/demo_filtered_sine.ron").unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.contains("\"source\":"))
        .unwrap();
    let mut shuffled: Vec<&str> = lines.clone();
    shuffled[start..start + 7].reverse();
    let a = Graph::from_ron(&text, "a.ron").unwrap();
    let b = Graph::from_ron(&shuffled.join("\n"), "b.ron").unwrap();
    assert_ne!(a.blocks[0].name, b.blocks[0].name);
    let (mut a, mut b) = (a.build().unwrap(), b.build().unwrap());
    a.run().unwrap();
    b.run().unwrap();
    assert_eq!(a.log(), b.log());
}

#[test]
fn wires_can_select_components() {
    let mut g = Graph::new("sel", 0.1, 0.2);
    g.add("s", fpiac::blocks::Constant::new(vec![1.0, 2.0, 3.0]))
        .add("g", Gain::new(10.0))
        .add("h", Gain::new(1.0))
        .connect("s.q[1..3]", "g.u")
        .connect("s.q[0]", "h.u")
        .record(["g.y", "h.y", "s.q[2]"]);
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    assert_eq!(
        sim.log().columns(),
        ["g.y[0]", "g.y[1]", "h.y[0]", "s.q[2]"]
    );
    assert_eq!(sim.log().row(1), [0.1, 20.0, 30.0, 1.0, 3.0]);
    let mut bad = g.clone();
    bad.connect("s.q[3]", "x.u");
    let e = bad.build().unwrap_err().to_string();
    assert!(e.contains("unknown block `x`"), "{e}");
}

mod properties {
    use fpiac::engine::Graph;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(12))]

        /// Listing the blocks of a graph in any order gives the same signals,
        /// bit for bit: the schedule depends on the wiring only (ties are
        /// broken by a deterministic order) and every block's state is its own.
        #[test]
        fn signals_do_not_depend_on_block_order(
            keys in proptest::collection::vec(any::<u32>(), 10),
            file in prop::sample::select(vec![
                "graphs/fig13_springs_affine.ron",
                "graphs/fig05_corrupted_arm.ron",
                "graphs/fig26_springs_complex.ron",
            ]),
        ) {
            let mut g = Graph::load(file).unwrap();
            g.duration = Some(0.5);
            let mut shuffled = g.clone();
            let mut order: Vec<usize> = (0..shuffled.blocks.len()).collect();
            order.sort_by_key(|&i| keys[i % keys.len()].wrapping_mul(i as u32 + 1));
            shuffled.blocks = order.iter().map(|&i| g.blocks[i].clone()).collect();
            let (mut a, mut b) = (g.build().unwrap(), shuffled.build().unwrap());
            a.run().unwrap();
            b.run().unwrap();
            for c in a.log().columns() {
                prop_assert_eq!(a.log().column(c), b.log().column(c), "{}", c);
            }
        }
    }
}

/// Types reach the end of a chain of generic blocks listed against the flow
/// of its signals (each block before the one feeding it): one block learns
/// its type per sweep of the inference, which asks again only the blocks
/// whose inputs changed.
#[test]
fn types_are_inferred_along_a_chain_listed_against_its_flow() {
    let n = 300;
    let mut blocks = String::new();
    let mut wires = String::new();
    for i in (1..=n).rev() {
        blocks.push_str(&format!("\"g{i}\": {{\"Gain\": (k: 0.5)}},\n"));
        let from = if i == 1 { "q" } else { "y" };
        wires.push_str(&format!("(\"g{}.{from}\", \"g{i}.u\"),\n", i - 1));
    }
    let text = format!(
        "(name: \"rev\", dt: 0.001, duration: 0.003, blocks: {{\n{blocks}\
         \"g0\": {{\"Sine\": (amplitude: [1.0, 2.0], omega: [1.0, 3.0])}},\n}}, \
         wires: [\n{wires}], log: [\"g{n}.y\"])"
    );
    let mut sim = Graph::from_ron(&text, "rev.ron").unwrap().build().unwrap();
    assert_eq!(
        sim.recorder().columns(),
        [format!("g{n}.y[0]"), format!("g{n}.y[1]")]
    );
    assert_eq!(sim.schedule().first().copied(), Some("g0"));
    sim.run().unwrap();
}
