//! Subsystems: the figures' controllers as subsystem files give the flat
//! figures' signals bit for bit; one file used twice with different `set`;
//! nesting three files deep; loops through a subsystem; the Rust API.
//! The error messages are in `tests/bad_inputs/cases/subsystem_*`.

use fpiac::blocks::{Constant, Delay, Gain, Sum};
use fpiac::engine::{Graph, SignalLog};

const DIR: &str = "tests/engine/graphs/subsystems";

fn run(graph: Graph) -> SignalLog {
    let mut sim = graph.build().unwrap();
    sim.run().unwrap();
    sim.log().clone()
}

fn run_file(path: &str, set: &[(&str, &str)]) -> SignalLog {
    let mut g = Graph::load(path).unwrap();
    for (p, v) in set {
        g.set(p, v).unwrap();
    }
    run(g)
}

/// Every column of `flat` equals, bit for bit, the column of `nested` named
/// by `rename` (the flat name of a block inside the subsystem gets its
/// prefix).
fn same_signals(flat: &SignalLog, nested: &SignalLog, rename: impl Fn(&str) -> String) {
    assert_eq!(flat.rows(), nested.rows());
    assert_eq!(flat.time(), nested.time());
    let mut compared = 0;
    for c in flat.columns() {
        let n = rename(c);
        let (Some(a), Some(b)) = (flat.column(c), nested.column(&n)) else {
            panic!("column {c} (as {n}) missing: {:?}", nested.columns());
        };
        assert!(a == b, "{c} differs from {n}");
        compared += 1;
    }
    assert_eq!(compared, nested.columns().len(), "no extra columns");
}

/// `block.port[i]` of a block inside subsystem `sub` named `inner` becomes
/// `sub.block.port[i]`.
fn prefixed<'a>(sub: &'a str, inner: &'a [&'a str]) -> impl Fn(&str) -> String + 'a {
    move |c: &str| {
        let block = c.split('.').next().unwrap_or(c);
        if inner.contains(&block) {
            format!("{sub}.{c}")
        } else {
            c.to_string()
        }
    }
}

const SPRINGS_CONTROLLER: &[&str] = &[
    "filter",
    "kinematic",
    "desired",
    "response",
    "deformation",
    "delay",
    "jerk",
];

#[test]
fn figure_controllers_as_subsystems_give_the_flat_figures_bit_for_bit() {
    let arm: &[&str] = &[
        "filter",
        "kinematic_q1",
        "kinematic_q3",
        "prescribed",
        "desired",
        "realised",
        "response",
        "deformation",
        "delay",
    ];
    for (flat, composed, inner, set) in [
        ("fig13_springs_affine", "fig13", SPRINGS_CONTROLLER, &[][..]),
        (
            "fig13_springs_affine",
            "fig13",
            SPRINGS_CONTROLLER,
            &[("noise.sigma", "1e-6")][..],
        ),
        (
            "fig26_springs_complex",
            "fig26",
            SPRINGS_CONTROLLER,
            &[][..],
        ),
        ("fig05_corrupted_arm", "fig05", arm, &[][..]),
    ] {
        let flat_log = run_file(&format!("graphs/{flat}.ron"), set);
        let mut g = Graph::load(format!("graphs/{flat}.ron")).unwrap();
        g.log = None; // the composed graphs record everything
        for (p, v) in set {
            g.set(p, v).unwrap();
        }
        let flat_all = run(g);
        assert_eq!(flat_log.rows(), flat_all.rows());
        let nested = run_file(&format!("{DIR}/{composed}_composed.ron"), set);
        same_signals(&flat_all, &nested, prefixed("controller", inner));
    }
}

#[test]
fn one_controller_file_used_twice_with_different_set() {
    let twice = run_file(&format!("{DIR}/fig13_twice.ron"), &[]);
    let a7 = run_file("graphs/fig13_springs_affine.ron", &[]);
    let a5_off = run_file(
        "graphs/fig13_springs_affine.ron",
        &[("desired.a", "5.0"), ("deformation.adaptive", "false")],
    );
    for (flat, sub, plant) in [(&a7, "a", "plant_a"), (&a5_off, "b", "plant_b")] {
        for c in ["plant.q[1]", "desired.u[0]", "deformation.deformed[0]"] {
            let name = match c.strip_prefix("plant.") {
                Some(rest) => format!("{plant}.{rest}"),
                None => format!("{sub}.{c}"),
            };
            assert_eq!(flat.column(c), twice.column(&name), "{c} vs {name}");
        }
    }
    assert_ne!(
        twice.column("a.desired.u[0]"),
        twice.column("b.desired.u[0]")
    );
}

#[test]
fn an_instance_is_set_by_its_dotted_path() {
    let mut g = Graph::load(format!("{DIR}/fig13_twice.ron")).unwrap();
    g.set("b.desired.a", "7.0").unwrap();
    g.set("b.deformation.adaptive", "true").unwrap();
    let log = run(g);
    assert_eq!(
        log.column("a.deformation.deformed[0]"),
        log.column("b.deformation.deformed[0]")
    );
    let e = Graph::load(format!("{DIR}/fig13_twice.ron"))
        .unwrap()
        .set("b.desird.a", "7.0")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown block `b.desird`"), "{e}");
    assert!(e.contains("did you mean `b.desired`?"), "{e}");
}

#[test]
fn three_files_deep_with_rates_multiplying_down() {
    let mut g = Graph::load(format!("{DIR}/nest_top.ron")).unwrap();
    let sim = g.clone().build().unwrap();
    assert_eq!(
        sim.schedule(),
        ["source", "mid.leaf.gain", "mid.delay", "out"],
        "{:?}",
        sim.schedule()
    );
    let log = run(g.clone());
    let t = log.time();
    let source = log.column("source.q[0]").unwrap();
    let gain = log.column("mid.leaf.gain.y[0]").unwrap();
    let delay = log.column("mid.delay.y[0]").unwrap();
    let out = log.column("out.y[0]").unwrap();
    for k in 0..t.len() {
        assert_eq!(source[k], t[k]);
        // the leaf runs every 2 x 3 = 6 base cycles with k = 3.0 (its
        // instance's `set`) and holds its output in between
        let sampled = 6 * (k / 6);
        assert_eq!(gain[k], 3.0 * source[sampled], "cycle {k}");
        // the delay runs every 2 cycles: it shows the gain of 2 cycles ago
        let held = 2 * (k / 2);
        let expected = if held == 0 { 0.0 } else { gain[held - 2] };
        assert_eq!(delay[k], expected, "cycle {k}");
        assert_eq!(out[k], delay[k], "cycle {k}");
    }
    // the deepest parameter by its path
    g.set("mid.leaf.gain.k", "-1.0").unwrap();
    let log = run(g);
    assert_eq!(
        log.column("mid.leaf.gain.y[0]").unwrap()[6],
        -0.6000000000000001
    );
}

/// `y = 1 + 0.5 y`, the 0.5 (and, if `delayed`, the delay) inside a
/// subsystem built in code.
fn loop_through_subsystem(delayed: bool) -> Graph {
    let mut inner = Graph::new("half", f64::NAN, f64::NAN);
    inner
        .add("gain", Gain::new(0.5))
        .expose_input("u", ["gain.u"]);
    if delayed {
        inner
            .add("delay", Delay::new(vec![0.0]))
            .connect("gain.y", "delay.u")
            .expose_output("y", "delay.y");
    } else {
        inner.expose_output("y", "gain.y");
    }
    let mut g = Graph::new("loop", 1e-3, 0.01);
    g.add("one", Constant::new(vec![1.0]))
        .add("sum", Sum::new(vec![1.0, 1.0]))
        .add_subsystem("half", inner)
        .connect("one.q", "sum.u0")
        .connect("sum.y", "half.u")
        .connect("half.y", "sum.u1");
    g
}

#[test]
fn a_loop_through_a_subsystem_is_accepted_exactly_when_the_flat_loop_would_be() {
    let log = run(loop_through_subsystem(true));
    let y = log.column("sum.y[0]").unwrap();
    let mut prev = 0.0;
    for v in y {
        assert_eq!(v, 1.0 + 0.5 * prev);
        prev = v;
    }
    let e = loop_through_subsystem(false)
        .build()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("algebraic loop: sum.y -> half.gain.u, half.gain.y -> sum.u1"),
        "{e}"
    );
}

#[test]
fn log_entries_use_inner_paths_and_interface_outputs() {
    let mut g = Graph::load(format!("{DIR}/fig13_composed.ron")).unwrap();
    g.record(["controller.u", "controller.kinematic.desired", "plant.q[1]"]);
    let sim = g.build().unwrap();
    assert_eq!(
        sim.log().columns(),
        [
            "controller.deformation.deformed[0]",
            "controller.kinematic.desired[0]",
            "plant.q[1]"
        ]
    );
    g.record(["controller.kinematik.desired"]);
    let e = g.build().unwrap_err().to_string();
    assert!(
        e.contains("log: unknown block `controller.kinematik`"),
        "{e}"
    );
}

#[test]
fn dot_draws_subsystems_as_nested_clusters() {
    let dot = Graph::load(format!("{DIR}/nest_top.ron")).unwrap().to_dot();
    let mid = dot.find("subgraph \"cluster_mid\"").expect("mid cluster");
    let leaf = dot
        .find("subgraph \"cluster_mid.leaf\"")
        .expect("leaf cluster");
    assert!(mid < leaf, "{dot}");
    assert!(dot.contains("\"mid.leaf.gain\" [label="), "{dot}");
    assert!(
        dot.contains("\"source\":o_q:s -> \"mid.leaf.gain\":i_u:n"),
        "{dot}"
    );
}

/// A relative URDF path inside a subsystem file resolves against that
/// file's folder (`urdf/ctl/model.ron` names `robots/two_link.urdf`, which
/// is `urdf/ctl/robots/`), not against the including file's: the
/// subsystem gives the flat graph's signals, which names the same URDF
/// from `urdf/`.
#[test]
fn a_urdf_path_in_a_subsystem_is_relative_to_the_subsystem_file() {
    let nested = run_file(&format!("{DIR}/urdf/top.ron"), &[]);
    let flat = run_file(&format!("{DIR}/urdf/flat.ron"), &[]);
    same_signals(&flat, &nested, prefixed("ctl", &["m"]));
}
