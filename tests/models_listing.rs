//! `fpiac models` and `fpiac blocks`: the listings match the types they
//! describe (every parameter listed is a field of the serialized example and
//! the other way round) and every printed model example loads into a Plant
//! that runs.

use fpiac::engine::{Graph, ParamInfo, registered_blocks};
use fpiac::models::{Model, registered_models, rust_path};
use std::collections::BTreeSet;
use std::process::Command;

fn fpiac(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The field names of the struct inside `{"Type": (fields)}`, from its RON.
fn fields(ron_text: &str) -> BTreeSet<String> {
    let v: ron::Value = ron::from_str(ron_text).unwrap();
    let ron::Value::Map(outer) = v else {
        panic!("not a tagged value: {ron_text}")
    };
    let (_, inner) = outer.iter().next().unwrap();
    match inner {
        ron::Value::Map(m) => m
            .keys()
            .map(|k| match k {
                ron::Value::String(s) => s.clone(),
                other => panic!("field name {other:?} in {ron_text}"),
            })
            .collect(),
        ron::Value::Unit => BTreeSet::new(),
        other => panic!("not a struct: {other:?} in {ron_text}"),
    }
}

fn names(params: &[ParamInfo]) -> BTreeSet<String> {
    params.iter().map(|p| p.name.to_string()).collect()
}

#[test]
fn every_block_lists_exactly_the_parameters_of_its_example() {
    let blocks = registered_blocks();
    assert!(blocks.len() >= 20);
    for info in blocks {
        let text = ron::to_string(&(info.example)()).unwrap();
        assert_eq!(
            names(info.params),
            fields(&text),
            "block {}: listed parameters vs its serialized example {text}",
            info.name
        );
        for p in info.params {
            assert!(!p.range.is_empty(), "{}.{} has no range", info.name, p.name);
            assert!(
                !p.meaning.is_empty(),
                "{}.{} has no meaning",
                info.name,
                p.name
            );
        }
    }
}

#[test]
fn every_model_lists_exactly_the_parameters_of_its_example() {
    let models = registered_models();
    let listed: Vec<&str> = models.iter().map(|m| m.name).collect();
    for expected in ["Arm3", "CoupledSprings", "PlanarArm", "Urdf"] {
        assert!(
            listed.contains(&expected),
            "{expected} not registered: {listed:?}"
        );
    }
    for info in models {
        let m: Box<dyn Model> = ron::from_str(info.example)
            .unwrap_or_else(|e| panic!("{}: example {}: {e}", info.name, info.example));
        assert_eq!(rust_path(m.as_ref()), Some(info.rust_path), "{}", info.name);
        assert_eq!(
            info.rust_path,
            format!("fpiac::models::{}", info.name),
            "fpiac's own models are named through fpiac::models"
        );
        let text = ron::to_string(&m).unwrap();
        assert_eq!(names(info.params), fields(&text), "model {}", info.name);
        assert!(text.starts_with(&format!("{{\"{}\":", info.name)), "{text}");
        assert!(
            m.check_parameters().is_empty(),
            "{}: example invalid",
            info.name
        );
        for s in [info.coordinates, info.gravity, info.domain] {
            assert!(!s.is_empty(), "{}", info.name);
        }
    }
}

/// The `model: {...}` examples printed by `fpiac models`, by model name.
fn printed_model_examples() -> Vec<(String, String)> {
    let out = fpiac(&["models"]);
    let mut found = Vec::new();
    let mut current = None;
    for line in out.lines() {
        if !line.starts_with(' ')
            && let Some((name, _)) = line.split_once(": ")
            && !name.contains(' ')
        {
            current = Some(name.to_string());
        }
        if let Some(ex) = line.strip_prefix("  example: model: ") {
            found.push((current.clone().unwrap(), ex.to_string()));
        }
    }
    found
}

#[test]
fn every_printed_model_example_loads_into_a_plant_that_runs() {
    let examples = printed_model_examples();
    assert_eq!(examples.len(), registered_models().len(), "{examples:?}");
    for (name, example) in examples {
        let model: Box<dyn Model> = ron::from_str(&example)
            .unwrap_or_else(|e| panic!("{name}: printed example does not parse: {e}\n{example}"));
        let n = model.dof();
        let q0 = model.reference_state();
        let text = format!(
            "(name: \"listing\", dt: 0.001, duration: 0.01,\n blocks: {{\n  \"plant\": {{\"Plant\": (\n    model: {example},\n    actuated: [],\n    q0: {q0:?},\n    qd0: {qd0:?})}},\n }},\n wires: [])",
            qd0 = vec![0.0; n],
        );
        let graph =
            Graph::from_ron(&text, "listing.ron").unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        let mut sim = graph
            .build()
            .unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        sim.run().unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let q = sim.output("plant", "q").unwrap();
        assert_eq!(q.len(), n);
        assert!(q.iter().all(|x| x.is_finite()), "{name}: {q:?}");
    }
}

#[test]
fn the_listings_print_ranges_units_and_port_dependencies() {
    let models = fpiac(&["models"]);
    for needle in [
        "link_mass Point or Rod (default Point): where a link's mass is: Point = at the link's far end",
        "lengths at least one, each > 0 (finite) [m]",
        "gravity: +g along q: downwards",
        "k1 > 0 (finite) [N/m]",
    ] {
        assert!(models.contains(needle), "`{needle}` not in:\n{models}");
    }
    let blocks = fpiac(&["blocks"]);
    for needle in [
        "lambda_a in [0, 1]: ",
        "r_a > 0 (finite)",
        "order in 1..=16: ",
        "inputs in 1..=1024: ",
        "sigma >= 0 (finite) [units of the signal]",
        "Kinematic: ",
        "ports depend on the parameters: with `m` poles and base order `b`",
        "ports depend on the parameters: `u` has `actuated.len()` components",
        "ports depend on the parameters: the inputs are `u0` .. `u{inputs-1}`",
        "ports depend on the parameters: one input `u0` .. `u{n-1}` per entry of `signs`",
        "`qdd_free` (`n - prescribed.len()`) exists only when",
        "see `fpiac models`",
    ] {
        assert!(blocks.contains(needle), "`{needle}` not in `fpiac blocks`");
    }
}

#[test]
fn every_printed_block_example_parses_back_as_its_block() {
    let out = fpiac(&["blocks"]);
    let mut current = None;
    let mut seen = 0;
    for line in out.lines() {
        if !line.starts_with(' ')
            && let Some((name, _)) = line.split_once(": ")
            && !name.contains(' ')
        {
            current = Some(name.to_string());
        }
        if let Some(ex) = line.strip_prefix("  example: ") {
            let name = current.clone().unwrap();
            let text = format!("{{\"{name}\": {ex}}}");
            let opts = ron::Options::default()
                .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
            let block: Box<dyn fpiac::engine::Block> = opts
                .from_str(&text)
                .unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
            assert!(block.check_parameters().is_empty(), "{name}: {text}");
            seen += 1;
        }
    }
    assert_eq!(seen, registered_blocks().len());
}
