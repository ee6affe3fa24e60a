//! Every load-time error class with its exact message.

use super::load_error;
use fpiac::engine::{Graph, ProblemKind};

#[test]
fn syntax_error_names_file_line_column_and_line() {
    assert_eq!(
        load_error("syntax_missing_comma"),
        "error: tests/engine/graphs/syntax_missing_comma.ron:7:9: syntax error: Expected comma
   |
 7 |         \"b\": {\"Gain\": (k: 2.0)},
   |         ^
  help: entries of lists and maps are separated by commas
1 problem found in tests/engine/graphs/syntax_missing_comma.ron"
    );
}

#[test]
fn unknown_block_type_lists_the_known_ones() {
    let e = load_error("unknown_type");
    assert!(
        e.starts_with(
            "error: tests/engine/graphs/unknown_type.ron:7:16: block `b`: unknown block type `Gainn`; the known ones are: "
        ),
        "{e}"
    );
    for known in ["Constant", "Gain", "ChainFilter", "Delay", "TanhSine"] {
        assert!(
            e.contains(&format!(" {known},")) || e.contains(&format!(" {known}\n")),
            "{known} in {e}"
        );
    }
    assert!(e.contains("\n  help: did you mean `Gain`?\n"), "{e}");
}

#[test]
fn misspelt_parameter_suggests_the_right_one() {
    assert_eq!(
        load_error("misspelt_param"),
        "error: tests/engine/graphs/misspelt_param.ron:7:41: block `f` (ChainFilter): unknown parameter `lamda`; the parameters are: order, lambda, initial
   |
 7 |         \"f\": {\"ChainFilter\": (order: 2, lamda: 10.0, initial: [0.0])},
   |                                         ^
  help: did you mean `lambda`?
1 problem found in tests/engine/graphs/misspelt_param.ron"
    );
}

#[test]
fn wire_to_unknown_port_or_block_lists_what_exists() {
    assert_eq!(
        load_error("wire_errors"),
        "error: tests/engine/graphs/wire_errors.ron:10: wire (\"a.qq\", \"g.u\"): block `a` (Constant) has no output `qq`; its outputs are: q, qd, qdd, qddd
    |
 10 |         (\"a.qq\", \"g.u\"),
  help: did you mean `a.q`?
error: tests/engine/graphs/wire_errors.ron:11: wire (\"a.q\", \"h.u\"): unknown block `h` (the blocks are: a, g)
    |
 11 |         (\"a.q\", \"h.u\"),
error: tests/engine/graphs/wire_errors.ron:7: block `g` (Gain): input `g.u` is not connected
   |
 7 |         \"g\": {\"Gain\": (k: 2.0)},
  help: add a wire (\"<block>.<output>\", \"g.u\")
3 problems found in tests/engine/graphs/wire_errors.ron"
    );
}

#[test]
fn dimension_and_kind_mismatch_name_both_ends() {
    assert_eq!(
        load_error("type_mismatch"),
        "error: tests/engine/graphs/type_mismatch.ron:12: wire (\"a.q\", \"f.u\"): dimension mismatch: `a.q` has 2 components but `f.u` takes 1
    |
 12 |         (\"a.q\", \"f.u\"),
error: tests/engine/graphs/type_mismatch.ron:13: wire (\"force.q\", \"d.u\"): kind mismatch: `force.q` is a force signal but `d.u` takes a position signal
    |
 13 |         (\"force.q\", \"d.u\"),
  help: where a factor makes the force signal a position, state the kind: a `Gain` with `kind: Position` between them (`{\"Gain\": (k: 1.0, kind: Position)}`)
2 problems found in tests/engine/graphs/type_mismatch.ron"
    );
}

#[test]
fn input_fed_twice_and_input_unconnected() {
    assert_eq!(
        load_error("unconnected_and_twice"),
        "error: tests/engine/graphs/unconnected_and_twice.ron:12: wire (\"b.q\", \"s.u0\"): input `s.u0` is fed twice: by `a.q` (line 11) and by `b.q`
    |
 12 |         (\"b.q\", \"s.u0\"),
  help: an input takes exactly one wire; add the signals with a `Sum` block
error: tests/engine/graphs/unconnected_and_twice.ron:8: block `s` (Sum): input `s.u1` is not connected
   |
 8 |         \"s\": {\"Sum\": (signs: [1.0, 1.0])},
  help: add a wire (\"<block>.<output>\", \"s.u1\")
2 problems found in tests/engine/graphs/unconnected_and_twice.ron"
    );
}

#[test]
fn invalid_values_are_all_reported() {
    assert_eq!(
        load_error("bad_values"),
        "error: tests/engine/graphs/bad_values.ron:3: `dt` must be a positive, finite number of seconds, got 0
   |
 3 |     dt: 0.0,
  help: the paper's cycle time is `dt: 0.001`
error: tests/engine/graphs/bad_values.ron:4: `duration` must be a positive, finite number of seconds, got -1
   |
 4 |     duration: -1.0,
  help: for example `duration: 10.0`
error: tests/engine/graphs/bad_values.ron:7: block `f` (ChainFilter): parameter `lambda`: must be positive (a non-positive cut-off makes the filter unstable), got -5
   |
 7 |         \"f\": {\"ChainFilter\": (order: 3, lambda: -5.0, initial: [0.0])},
3 problems found in tests/engine/graphs/bad_values.ron"
    );
}

#[test]
fn algebraic_loop_is_walked_port_by_port() {
    assert_eq!(
        load_error("algebraic_loop"),
        "error: tests/engine/graphs/algebraic_loop.ron:14: algebraic loop: sum.y -> half.u, half.y -> sum.u1 (every output on this loop is direct feedthrough)
    |
 14 |         (\"sum.y\", \"half.u\"),
  help: break the loop with a `Delay` (or any block whose output is not feedthrough)
1 problem found in tests/engine/graphs/algebraic_loop.ron"
    );
}

#[test]
fn a_missing_file_is_an_error_not_a_panic() {
    let e = load_error("does_not_exist");
    assert!(
        e.starts_with(
            "error: tests/engine/graphs/does_not_exist.ron: cannot read the graph file: "
        ),
        "{e}"
    );
    assert!(
        e.contains("help: check the path; bundled graphs are in `graphs/`"),
        "{e}"
    );
}

#[test]
fn a_syntax_error_on_a_very_long_line_shows_a_window_around_it() {
    let text = format!("({}{})", "[".repeat(100_000), "]".repeat(100_000));
    let e = fpiac::engine::Graph::from_ron(&text, "long.ron")
        .unwrap_err()
        .to_string();
    assert!(e.len() < 1_000, "{} characters:\n{e}", e.len());
    assert!(e.starts_with("error: long.ron:1:"), "{e}");
    assert!(e.contains("..."), "{e}");
}

#[test]
fn one_component_is_singular_in_messages() {
    let text = r#"(name: "c", dt: 0.1, duration: 1.0, blocks: {"s": {"Sine": (amplitude: [1.0, 2.0], omega: [1.0, 1.0], phase: [0.0])}})"#;
    let e = fpiac::engine::Graph::from_ron(text, "c.ron")
        .unwrap()
        .build()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("parameter `phase`: has 1 component but `amplitude` has 2"),
        "{e}"
    );
    assert_eq!(fpiac::engine::count(3, "component"), "3 components");
}

/// The kinds of the problems of one bad graph file, in order.
fn kinds(name: &str) -> Vec<ProblemKind> {
    let path = format!("tests/engine/graphs/{name}.ron");
    let e = Graph::load(&path)
        .and_then(|g| g.build().map(|_| ()))
        .expect_err(&path);
    e.problems.iter().map(|p| p.kind).collect()
}

#[test]
fn every_problem_says_what_it_is_about() {
    use ProblemKind::*;
    assert_eq!(kinds("syntax_missing_comma"), [Syntax]);
    assert_eq!(kinds("unknown_type"), [Syntax]);
    assert_eq!(kinds("algebraic_loop"), [AlgebraicLoop]);
    assert_eq!(kinds("bad_values"), [Settings, Settings, Parameter]);
    assert!(kinds("type_mismatch").iter().all(|k| *k == Wiring));
    assert!(kinds("unconnected_and_twice").iter().all(|k| *k == Wiring));
    assert!(kinds("wire_errors").iter().all(|k| *k == Wiring));
    let e = Graph::load("tests/engine/graphs/no_such_file.ron").unwrap_err();
    assert_eq!(e.problems[0].kind, Read);
    let mut g = Graph::load("tests/engine/graphs/feedback_delay.ron").unwrap();
    let e = g.set("nothing.k", "1.0").unwrap_err();
    assert_eq!(e.problems[0].kind, Override);
}

#[test]
fn a_gain_with_kind_force_feeds_a_plant() {
    // the mismatch of tests/bad_inputs/cases/kind_mismatch_gain.ron, with
    // the way out its help names: a P loop on a position error into a force
    let text = std::fs::read_to_string("tests/bad_inputs/cases/kind_mismatch_gain.ron").unwrap();
    assert!(Graph::from_ron(&text, "case.ron").unwrap().build().is_err());
    let fixed = text.replace(
        r#"{"Gain": (k: 50.0)}"#,
        r#"{"Gain": (k: 50.0, kind: Force)}"#,
    );
    assert_ne!(fixed, text);
    let mut sim = Graph::from_ron(&fixed, "case.ron")
        .unwrap()
        .build()
        .unwrap();
    sim.run().unwrap();
    let u = sim.log().column("pd.y[0]").unwrap();
    assert!(u.iter().any(|u| *u != 0.0));
}
