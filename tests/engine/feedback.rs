//! Feedback through a delay follows the recursion by hand; without the
//! delay the loop is algebraic (see `errors.rs`).

use fpiac::blocks::{Constant, Delay, Gain, Sum};
use fpiac::engine::Graph;

#[test]
fn loop_through_delay_matches_the_recursion() {
    let g = Graph::load("tests/engine/graphs/feedback_delay.ron").unwrap();
    let mut sim = g.build().unwrap();
    assert_eq!(sim.schedule(), vec!["one", "delay", "half", "sum"]);
    sim.run().unwrap();
    let y = sim.log().column("sum.y[0]").unwrap();
    let d = sim.log().column("delay.y[0]").unwrap();
    assert_eq!(y.len(), 20);
    // y(k) = 1 + 0.5 y(k-1), y(-1) = 0; the delay outputs y(k-1), 0 at k = 0
    let mut prev = 0.0;
    for k in 0..20 {
        let expect = 1.0 + 0.5 * prev;
        assert_eq!(y[k], expect, "cycle {k}");
        assert_eq!(d[k], prev, "cycle {k}");
        prev = expect;
    }
}

#[test]
fn the_same_loop_without_delay_is_rejected_with_every_port() {
    let mut g = Graph::new("loop", 1e-3, 1.0);
    g.add("one", Constant::new(vec![1.0]))
        .add("a", Sum::new(vec![1.0, 1.0]))
        .add("b", Gain::new(0.5))
        .add("c", Gain::new(1.0))
        .add("d", Gain::new(1.0))
        .connect("one.q", "a.u0")
        .connect("a.y", "b.u")
        .connect("b.y", "c.u")
        .connect("c.y", "d.u")
        .connect("d.y", "a.u1");
    let e = g.build().unwrap_err().to_string();
    assert_eq!(
        e,
        "error: <code>: algebraic loop: a.y -> b.u, b.y -> c.u, c.y -> d.u, d.y -> a.u1 (every output on this loop is direct feedthrough)
  help: break the loop with a `Delay` (or any block whose output is not feedthrough)
1 problem found in <code>"
    );
}

#[test]
fn a_self_loop_is_an_algebraic_loop() {
    let mut g = Graph::new("self", 1e-3, 1.0);
    g.add("one", Constant::new(vec![1.0]))
        .add("s", Sum::new(vec![1.0, 1.0]))
        .connect("one.q", "s.u0")
        .connect("s.y", "s.u1");
    let e = g.build().unwrap_err().to_string();
    assert!(e.contains("algebraic loop: s.y -> s.u1 "), "{e}");
}

#[test]
fn a_delay_fed_by_itself_holds_its_value() {
    let mut g = Graph::new("hold", 1e-3, 0.005);
    let mut d = Delay::new(vec![3.0]);
    d.kind = Some(fpiac::engine::Kind::Scalar);
    g.add("d", d).connect("d.y", "d.u");
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    assert_eq!(sim.log().column("d.y[0]").unwrap(), vec![3.0; 5]);
}
