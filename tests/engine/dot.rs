//! `Graph::to_dot`: records without empty port boxes, edges labelled with
//! the resolved kind and dimension, feedback drawn so that it does not
//! constrain the layout, and a legend.

use fpiac::blocks::{Constant, Delay, Gain, Sum};
use fpiac::engine::Graph;

/// `y(k) = c[1] + 0.5 y(k-1)`: a source, a selection, a loop through a delay.
fn small() -> Graph {
    let mut g = Graph::new("small", 0.001, 0.01);
    g.add("c", Constant::new(vec![1.0, 2.0]))
        .add("sum", Sum::new(vec![1.0, 1.0]))
        .add("half", Gain::new(0.5))
        .add("delay", Delay::new(vec![0.0]))
        .connect("c.q[1]", "sum.u0")
        .connect("delay.y", "half.u")
        .connect("half.y", "sum.u1")
        .connect("sum.y", "delay.u");
    g
}

#[test]
fn records_have_no_empty_port_boxes() {
    let dot = small().to_dot();
    assert!(!dot.contains("{}"), "{dot}");
    // a source: name and outputs, no input group
    assert!(
        dot.contains(
            r#""c" [label="{c\n(Constant)|{<o_q> q|<o_qd> qd|<o_qdd> qdd|<o_qddd> qddd}}"];"#
        ),
        "{dot}"
    );
    assert!(
        dot.contains(r#""sum" [label="{{<i_u0> u0|<i_u1> u1}|sum\n(Sum)|{<o_y> y}}"];"#),
        "{dot}"
    );
}

#[test]
fn edges_carry_the_resolved_kind_and_dimension() {
    let dot = small().to_dot();
    // a selection of a state output (a source's): dashed, components named
    assert!(
        dot.contains(r##""c":o_q:s -> "sum":i_u0:n [label="[1]: position[1]", style=dashed, color="#3465a4", fontcolor="#3465a4"];"##),
        "{dot}"
    );
    // a feedthrough output whose type is known only from its input
    assert!(
        dot.contains(r#""half":o_y:s -> "sum":i_u1:n [label="position[1]"];"#),
        "{dot}"
    );
}

#[test]
fn wires_into_state_blocks_do_not_constrain_the_layout() {
    let dot = small().to_dot();
    assert!(
        dot.contains(r##""sum":e -> "delay":i_u:e [label="y: position[1]", color="#a40000", fontcolor="#a40000", constraint=false];"##),
        "{dot}"
    );
    // the only unconstrained wire of the graph (the legend aside)
    let graph_edges: Vec<&str> = dot
        .lines()
        .filter(|l| l.contains(" -> ") && l.contains("constraint=false"))
        .collect();
    assert_eq!(graph_edges.len(), 1, "{dot}");
}

#[test]
fn a_legend_explains_the_edges() {
    let dot = small().to_dot();
    let legend = dot
        .find("\"legend\" [shape=plaintext")
        .expect("legend node");
    let text = &dot[legend..];
    for needle in [
        "feedthrough output: read in the same cycle",
        "state output (sources, plants, delays)",
        "into a plant or delay, read by its update: the loop closes",
        "kind[n]",
    ] {
        assert!(
            text.contains(needle),
            "`{needle}` not in the legend:\n{dot}"
        );
    }
}

#[test]
fn a_graph_that_does_not_build_is_drawn_with_the_types_known() {
    let mut g = small();
    g.add("lonely", Gain::new(1.0)); // input not connected: does not build
    assert!(g.build().is_err());
    let dot = g.to_dot();
    assert!(dot.contains(r#"[label="[1]: position[1]""#), "{dot}");
    assert!(
        dot.contains(r#""half":o_y:s -> "sum":i_u1:n [label="?"];"#),
        "{dot}"
    );
}
