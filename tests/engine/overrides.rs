//! `--set` on any parameter through serde.

use fpiac::engine::Graph;

fn demo() -> Graph {
    Graph::load("graphs/demo_filtered_sine.ron").unwrap()
}

#[test]
fn set_changes_a_parameter() {
    let mut g = demo();
    g.set("gain.k", "0.5").unwrap();
    g.set("noise.sigma", "0").unwrap();
    g.set("source.amplitude", "[2.0]").unwrap();
    let text = ron::to_string(&g.block("gain").unwrap()).unwrap();
    assert_eq!(text, "{\"Gain\":(k:0.5)}");
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    let q = sim.log().column("source.q[0]").unwrap();
    let y = sim.log().column("noise.y[0]").unwrap();
    assert_eq!(q, y, "sigma = 0 is an exact pass-through");
    assert!(q.iter().any(|v| *v > 1.9));
}

#[test]
fn set_errors_are_clear() {
    let cases = [
        (
            "gain.kk",
            "1",
            "error: graphs/demo_filtered_sine.ron: --set gain.kk=1: block `gain` (Gain) has no parameter `kk`; its parameters are: k\n  help: did you mean `k`?",
        ),
        (
            "gainn.k",
            "1",
            "error: graphs/demo_filtered_sine.ron: --set gainn.k=1: unknown block `gainn` (the blocks are: source, noise, filter, error, gain, next, delay)\n  help: did you mean `gain`?",
        ),
        (
            "filter.order",
            "1.5",
            "error: graphs/demo_filtered_sine.ron: --set filter.order=1.5: `order` of block `filter` (ChainFilter) takes an integer (it is `2`), got a number",
        ),
        (
            "gain.k",
            "[1",
            "error: graphs/demo_filtered_sine.ron: --set gain.k=[1: the value is not valid RON: Expected comma",
        ),
        (
            "source.amplitude",
            "1.0",
            "error: graphs/demo_filtered_sine.ron: --set source.amplitude=1.0: `amplitude` of block `source` (Sine) takes a list (it is `[1.0]`), got a number",
        ),
        (
            "source.kind",
            "Forcee",
            "error: graphs/demo_filtered_sine.ron: --set source.kind=Forcee: bad value for `kind` of block `source` (Sine): Unexpected enum variant named `Forcee`, expected one of `Position`, `Velocity`, `Acceleration`, `Jerk`, `Force`, `Angle`, or `Scalar` instead",
        ),
        (
            "gain",
            "1",
            "error: graphs/demo_filtered_sine.ron: --set gain=1: the path must be `block.param`",
        ),
    ];
    for (path, value, expect) in cases {
        let e = demo().set(path, value).unwrap_err();
        assert_eq!(e.problems[0].to_string(), expect);
    }
}

#[test]
fn a_set_value_goes_through_the_same_checks() {
    let mut g = demo();
    g.set("filter.lambda", "-1.0").unwrap();
    let e = g.build().unwrap_err().to_string();
    assert!(
        e.contains("block `filter` (ChainFilter): parameter `lambda`: must be positive"),
        "{e}"
    );
}

/// Setting every number, boolean and list of every block of every figure
/// graph to its own value (through the tree of serde values, no text round
/// trip) leaves the block as it was; a variant name and a number change
/// what they name.
#[test]
fn set_through_the_tree_is_exact_for_every_block() {
    let mut checked = 0;
    for entry in std::fs::read_dir("graphs").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "ron") {
            continue;
        }
        let mut g = Graph::load(&path).unwrap();
        for b in 0..g.blocks.len() {
            let name = g.blocks[b].name.clone();
            let Some(block) = g.block(&name) else {
                continue; // a subsystem
            };
            let before = ron::to_string(&block).unwrap();
            let ron::Value::Map(tag) = ron::from_str::<ron::Value>(&before).unwrap() else {
                panic!("{before}")
            };
            let Some((_, ron::Value::Map(fields))) = tag.into_iter().next() else {
                continue;
            };
            for (k, v) in fields {
                let ron::Value::String(k) = k else { continue };
                let settable = match &v {
                    ron::Value::Number(_) | ron::Value::Bool(_) => true,
                    ron::Value::Seq(s) => s.iter().all(|x| matches!(x, ron::Value::Number(_))),
                    _ => false,
                };
                if !settable {
                    continue;
                }
                let text = ron::to_string(&v).unwrap();
                g.set(&format!("{name}.{k}"), &text)
                    .unwrap_or_else(|e| panic!("{}: {name}.{k}={text}: {e}", path.display()));
                let after = ron::to_string(&g.block(&name).unwrap()).unwrap();
                assert_eq!(after, before, "{}: {name}.{k}", path.display());
                checked += 1;
            }
        }
    }
    assert!(checked > 50, "{checked} parameters");
    let mut g = demo();
    g.set("source.kind", "Velocity").unwrap();
    g.set("gain.k", "3").unwrap();
    let sine = ron::to_string(&g.block("source").unwrap()).unwrap();
    assert!(sine.contains("kind:Velocity"), "{sine}");
    let gain = ron::to_string(&g.block("gain").unwrap()).unwrap();
    assert_eq!(gain, "{\"Gain\":(k:3.0)}");
}

/// A parameter set on a built simulation gives the signals of the graph
/// set and built anew; a value out of range, one that changes the block's
/// ports and an unknown path are refused, each as what it is, and leave
/// the simulation as it was.
#[test]
fn a_built_simulation_takes_a_new_value_or_says_why_not() {
    use fpiac::engine::SetError;
    let file = "graphs/fig13_springs_affine.ron";
    let mut g = fpiac::engine::Graph::load(file).unwrap();
    g.duration = Some(0.5);
    let mut sim = g.build().unwrap();
    sim.run().unwrap();
    sim.set("desired.a", "5.0").unwrap();
    sim.set("plant.model.m1", "1.5").unwrap();
    assert_eq!(sim.cycle(), 0);
    sim.run().unwrap();
    let mut h = g.clone();
    h.set("desired.a", "5.0").unwrap();
    h.set("plant.model.m1", "1.5").unwrap();
    let mut anew = h.build().unwrap();
    anew.run().unwrap();
    assert!(sim.log() == anew.log(), "the same signals, bit for bit");
    let before = sim.output("desired", "u").map(<[f64]>::to_vec);
    match sim.set("deformation.lambda_a", "3.0") {
        Err(SetError::Invalid(m)) => assert_eq!(
            m,
            "block `deformation` (AbstractRotation): parameter `lambda_a`: must be in [0, 1], got 3"
        ),
        other => panic!("{other:?}"),
    }
    match sim.set("delay.initial", "[0.0, 0.0]") {
        Err(SetError::Structure(m)) => assert_eq!(
            m,
            "block `delay` (Delay): `initial` = [0.0, 0.0] changes the block's ports or state; build the graph again"
        ),
        other => panic!("{other:?}"),
    }
    match sim.set("nosuch.k", "1.0") {
        Err(SetError::Path(e)) => assert!(
            e.to_string()
                .contains("no block of this simulation has the path `nosuch.k`"),
            "{e}"
        ),
        other => panic!("{other:?}"),
    }
    assert_eq!(sim.output("desired", "u").map(<[f64]>::to_vec), before);
}

/// A plant and an inverse dynamics serialise as their parameters, as graph
/// files write them, and `--set` reaches into their models.
#[test]
fn set_changes_a_model_parameter_of_a_plant_and_an_inverse_dynamics() {
    let mut g = Graph::load("graphs/fig13_springs_affine.ron").unwrap();
    let plant = ron::to_string(&g.block("plant").unwrap()).unwrap();
    assert_eq!(
        plant,
        "{\"Plant\":(model:{\"CoupledSprings\":(l1:1.0,l2:1.5,m1:1.5,m2:2.0,k1:100.0,k2:200.0,b1:2.5,b2:3.0,g:9.81)},actuated:[0],q0:[1.0,2.5],qd0:[0.0,0.0],integrator:Euler,substeps:1)}"
    );
    g.set("plant.model.m1", "2.0").unwrap();
    g.set("response.model.k2", "150.0").unwrap();
    let plant = ron::to_string(&g.block("plant").unwrap()).unwrap();
    assert!(plant.contains("m1:2.0,"), "{plant}");
    let response = ron::to_string(&g.block("response").unwrap()).unwrap();
    assert!(
        response.starts_with("{\"InverseDynamics\":(model:{\"CoupledSprings\":(")
            && response.contains("k2:150.0,")
            && response.ends_with(",prescribed:[0],actuated:[0])}"),
        "{response}"
    );
    let e = g.set("plant.model.mass", "1.0").unwrap_err().to_string();
    assert!(e.contains("mass"), "{e}");
    g.build().unwrap().run().unwrap();
}
