//! Sample rates: a block of rate N computes its outputs and its update only
//! in cycles `k % N == 0`, sees its own cycle `k / N` and period `N dt`, and
//! holds its outputs in between (zero-order hold); the log keeps one row per
//! base cycle.

use fpiac::blocks::{BackwardDifference, Delay, Ramp};
use fpiac::engine::Graph;

const DT: f64 = 0.01;

#[test]
fn a_slow_block_holds_its_outputs_and_sees_its_own_period() {
    let mut g = Graph::new("rates", DT, 0.24);
    g.add("ramp", Ramp::new(vec![1.0], vec![0.0]))
        .add("slow", Ramp::new(vec![1.0], vec![0.0]))
        .add("diff", BackwardDifference::default())
        .add("delay", Delay::new(vec![-1.0]))
        .connect("ramp.q", "diff.u")
        .connect("ramp.q", "delay.u")
        .rate("slow", 3)
        .rate("diff", 4)
        .rate("delay", 2);
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    let log = sim.log();
    assert_eq!(log.rows(), 24, "one row per base cycle");
    let t = log.time();
    let slow = log.column("slow.q[0]").unwrap();
    let diff = log.column("diff.y[0]").unwrap();
    let delay = log.column("delay.y[0]").unwrap();
    for k in 0..24 {
        // the source is sampled at k = 0, 3, 6, ... and held
        assert_eq!(slow[k], t[3 * (k / 3)], "slow at {k}");
        // (u(k) - u(k - 4)) / (4 dt) at k = 4, 8, ...: the ramp's slope 1
        let expected = if k < 4 {
            0.0
        } else {
            (t[4 * (k / 4)] - t[4 * (k / 4) - 4]) / (4.0 * DT)
        };
        assert_eq!(diff[k], expected, "diff at {k}");
        // a delay of one of its own periods (2 cycles), held
        let expected = if k < 2 { -1.0 } else { t[2 * (k / 2) - 2] };
        assert_eq!(delay[k], expected, "delay at {k}");
    }
    assert!((diff[23] - 1.0).abs() < 1e-12);
}

#[test]
fn rates_can_be_set_like_parameters() {
    let mut g = Graph::new("rates", DT, 0.1);
    g.add("slow", Ramp::new(vec![1.0], vec![0.0]));
    g.set("rates.slow", "5").unwrap();
    assert_eq!(
        g.rates,
        [fpiac::engine::Rate {
            block: "slow".to_string(),
            every: 5
        }]
    );
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    assert_eq!(sim.log().column("slow.q[0]").unwrap()[9], 5.0 * DT);
    let e = g.set("rates.slo", "5").unwrap_err().to_string();
    assert!(e.contains("rates: unknown block `slo`"), "{e}");
    let e = g.set("rates.slow", "2.5").unwrap_err().to_string();
    assert!(e.contains("a rate is an integer"), "{e}");
    g.set("rates.slow", "0").unwrap();
    let e = g.build().unwrap_err().to_string();
    assert!(e.contains("must be an integer >= 1"), "{e}");
}
