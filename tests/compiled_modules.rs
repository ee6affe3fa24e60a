//! The compiled modules checked in under `examples/compiled/` (used by
//! `examples/compiled.rs` and `benches/compiled.rs`) are what
//! `fpiac::codegen::module_source` writes today, they compute the engine's
//! signals bit for bit in memory, and a compiled cycle allocates nothing.
//! `UPDATE_COMPILED=1 cargo test --test compiled_modules` rewrites them.

#[path = "common/counting.rs"]
mod counting;
#[rustfmt::skip]
#[path = "../examples/compiled/fig05.rs"]
mod fig05;
#[rustfmt::skip]
#[path = "../examples/compiled/fig13.rs"]
mod fig13;
#[rustfmt::skip]
#[path = "../examples/compiled/mit_rule.rs"]
mod mit_rule;

use counting::{allocations, count_this_thread};
use fpiac::codegen::CompileError;
use fpiac::engine::{Graph, Kernel, Simulation};

const MODULES: &[(&str, &str)] = &[
    (
        "examples/compiled/fig13.rs",
        "graphs/fig13_springs_affine.ron",
    ),
    (
        "examples/compiled/fig05.rs",
        "graphs/fig05_corrupted_arm.ron",
    ),
    ("examples/compiled/mit_rule.rs", "graphs/demo_mit_rule.ron"),
];

#[test]
fn the_checked_in_modules_are_up_to_date() {
    for (module, graph) in MODULES {
        let code = fpiac::codegen::module_source(graph.as_ref()).unwrap();
        if std::env::var("UPDATE_COMPILED").is_ok_and(|v| v == "1") {
            std::fs::write(module, &code).unwrap();
            continue;
        }
        let have = std::fs::read_to_string(module).unwrap();
        assert!(
            have == code,
            "{module} is not what fpiac::codegen::module_source({graph}) writes: UPDATE_COMPILED=1 cargo test --test compiled_modules"
        );
    }
}

fn same_signals<K: Kernel>(graph: &str, make: fn(&Simulation) -> Result<K, CompileError>) {
    let mut engine = Graph::load(graph).unwrap().build().unwrap();
    let mut compiled = engine.clone();
    let mut kernel = make(&compiled).unwrap();
    engine.run().unwrap();
    compiled.run_kernel(&mut kernel).unwrap();
    assert!(engine.log().rows() > 1000);
    assert_eq!(engine.log().to_csv(), compiled.log().to_csv(), "{graph}");
    // after a reset of both, the same run again
    compiled.reset();
    kernel.reset();
    compiled.run_kernel(&mut kernel).unwrap();
    assert_eq!(
        engine.log().to_csv(),
        compiled.log().to_csv(),
        "{graph}, reset"
    );
}

#[test]
fn compiled_modules_compute_the_engines_signals() {
    same_signals(fig13::GRAPH, fig13::Compiled::new);
    same_signals(fig05::GRAPH, fig05::Compiled::new);
    same_signals(mit_rule::GRAPH, mit_rule::Compiled::new);
}

fn allocations_while_running<K: Kernel>(
    graph: &str,
    make: fn(&Simulation) -> Result<K, CompileError>,
    recording: bool,
) -> usize {
    let mut sim = Graph::load(graph).unwrap().build().unwrap();
    sim.set_recording(recording);
    let mut kernel = make(&sim).unwrap();
    sim.step_kernel(&mut kernel).unwrap();
    count_this_thread();
    let before = allocations();
    sim.run_kernel(&mut kernel).unwrap();
    allocations() - before
}

#[test]
fn a_compiled_cycle_does_not_allocate() {
    for recording in [false, true] {
        assert_eq!(
            allocations_while_running(fig13::GRAPH, fig13::Compiled::new, recording),
            0
        );
        assert_eq!(
            allocations_while_running(fig05::GRAPH, fig05::Compiled::new, recording),
            0
        );
        assert_eq!(
            allocations_while_running(mit_rule::GRAPH, mit_rule::Compiled::new, recording),
            0
        );
    }
}

#[test]
fn a_formula_is_compiled_as_rust_and_its_parameters_stay_run_time_values() {
    let code = std::fs::read_to_string("examples/compiled/mit_rule.rs").unwrap();
    assert!(
        code.contains("-p_gamma * (u_y - u_ym) * u_ym"),
        "the law as Rust:\n{code}"
    );
    // a parameter set after the compile is the compiled graph's too
    let mut graph = Graph::load(mit_rule::GRAPH).unwrap();
    graph.set("law.parameters.gamma", "3.0").unwrap();
    let mut engine = graph.build().unwrap();
    let mut compiled = engine.clone();
    let mut kernel = mit_rule::Compiled::new(&compiled).unwrap();
    engine.run().unwrap();
    compiled.run_kernel(&mut kernel).unwrap();
    assert_eq!(engine.log().to_csv(), compiled.log().to_csv());
    let mut default = Graph::load(mit_rule::GRAPH).unwrap().build().unwrap();
    default.run().unwrap();
    assert_ne!(default.log().to_csv(), engine.log().to_csv());
    // another formula is another structure
    let mut graph = Graph::load(mit_rule::GRAPH).unwrap();
    graph.set("law.expr", "\"-gamma * (y - ym)\"").unwrap();
    let e = mit_rule::Compiled::new(&graph.build().unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("block `law` (Expression): law.expr (in Rust): compiled \"|p: &[f64], u: &[f64]| -> f64 { let (&[p_gamma], &[u_y, u_ym]) = (p, u) else { return f64::NAN }; -p_gamma * (u_y - u_ym) * u_ym }\", given \"|p: &[f64], u: &[f64]| -> f64 { let (&[p_gamma], &[u_y, u_ym]) = (p, u) else { return f64::NAN }; -p_gamma * (u_y - u_ym) }\"\n"),
        "{e}"
    );
}

#[test]
fn a_module_refuses_a_simulation_of_another_graph() {
    let sim = Graph::load("graphs/fig05_corrupted_arm.ron")
        .unwrap()
        .build()
        .unwrap();
    let e = fig13::Compiled::new(&sim).unwrap_err().to_string();
    assert!(
        e.starts_with("the graph's structure differs from the one compiled from `graphs/fig13_springs_affine.ron`: "),
        "{e}"
    );
}

/// `check_layout` on Fig. 13's layout changed by `change`: its message.
fn differs(change: impl FnOnce(&mut fpiac::engine::Layout)) -> String {
    let expected = fig13::layout();
    let mut actual = expected.clone();
    change(&mut actual);
    fpiac::codegen::check_layout(&expected, &actual, "g.ron")
        .unwrap_err()
        .to_string()
}

#[test]
fn every_difference_of_structure_is_named() {
    let lead = "the graph's structure differs from the one compiled from `g.ron`: ";
    let help = "\n  help: parameters may change, the structure (blocks, wires, port sizes, rates, structural parameters such as index sets and integrators) may not; regenerate with `fpiac compile`";
    let cases: Vec<(String, &str)> = vec![
        (
            differs(|l| drop(l.blocks.pop())),
            "9 blocks, compiled for 10",
        ),
        (
            differs(|l| l.blocks[3].type_name = "Sum".into()),
            "block `filter` (Sum) where the compiled graph has `filter` (ChainFilter)",
        ),
        (
            differs(|l| l.blocks[3].name = "smoother".into()),
            "block `smoother` (ChainFilter) where the compiled graph has `filter` (ChainFilter)",
        ),
        (
            differs(|l| l.blocks[2].inputs[0] = (4, 5)),
            "block `noise` (GaussianNoise): its inputs",
        ),
        (
            differs(|l| l.blocks[2].outputs[0] = (0, 1)),
            "block `noise` (GaussianNoise): its outputs (sizes)",
        ),
        (
            differs(|l| l.blocks[8].rate = 3),
            "block `delay` (Delay): its rate",
        ),
        (
            differs(|l| l.blocks[8].reads_own = true),
            "block `delay` (Delay): its wiring to itself",
        ),
        (
            differs(|l| l.blocks[2].type_args = vec![fpiac::dims::fixed(3)]),
            "block `noise` (GaussianNoise): its sizes or model",
        ),
        (
            differs(|l| l.blocks[1].structure.as_mut().unwrap().value = "X".into()),
            "block `plant` (Plant): its structural parameters are X, compiled for fpiac::blocks::PlantStructure { actuated: &[0], integrator: fpiac::blocks::PlantIntegrator::Euler, substeps: 1 }",
        ),
        (
            differs(|l| l.blocks[6].structure = None),
            "block `response` (InverseDynamics): its structural parameters are none, compiled for fpiac::blocks::InverseDynamicsStructure { prescribed: &[0], actuated: &[0], free: &[1], decoupled: true, recursive: false, constant_mass: true }",
        ),
        (differs(|l| l.order.swap(0, 1)), "the schedule"),
        (
            differs(|l| l.signal_len += 1),
            "29 signal values, compiled for 28",
        ),
    ];
    for (message, what) in cases {
        assert_eq!(message, format!("{lead}{what}{help}"));
    }
}

#[test]
fn a_blocks_compiled_type_is_data_printed_as_rust() {
    use fpiac::engine::{GenericArg, RustType};
    let model = GenericArg::Type(RustType::new("crate::CartPole", vec![]));
    let structure = GenericArg::Type(RustType::new("S2", vec![]));
    let plant = RustType::new(
        "fpiac::blocks::Plant",
        vec![model, fpiac::dims::fixed(2), structure],
    );
    assert_eq!(
        plant.to_string(),
        "fpiac::blocks::Plant<crate::CartPole, fpiac::dims::Const<2>, S2>"
    );
    let delay = RustType::new("fpiac::blocks::Delay", vec![]);
    assert_eq!(delay.to_string(), "fpiac::blocks::Delay");
    // the layout a module was compiled for holds its blocks' arguments as data
    assert_eq!(
        fig13::layout().blocks[3].type_args,
        vec![fpiac::dims::fixed(2), fpiac::dims::fixed(4)]
    );
}

/// `graph` with `set`, built.
fn built_with(graph: &str, set: &str) -> Simulation {
    let mut g = Graph::load(graph).unwrap();
    g.set_all(&[set.to_string()]).unwrap();
    g.build().unwrap()
}

#[test]
fn a_module_refuses_other_structural_parameters() {
    let lead = |graph: &str| {
        format!("the graph's structure differs from the one compiled from `{graph}`: ")
    };
    // the plant's method, Fig. 13
    let e = fig13::Compiled::new(&built_with(fig13::GRAPH, "plant.integrator=Rk4"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!(
            "{}block `plant` (Plant): plant.integrator: compiled Euler, given Rk4\n",
            lead(fig13::GRAPH)
        )),
        "{e}"
    );
    // an index set of the same size, Fig. 5
    let e = fig05::Compiled::new(&built_with(fig05::GRAPH, "response.prescribed=[0, 1]"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!(
            "{}block `response` (InverseDynamics): response.prescribed: compiled [0, 2], given [0, 1]; response.free (derived from the others): compiled [1], given [2]\n",
            lead(fig05::GRAPH)
        )),
        "{e}"
    );
    // a parameter's value is not structure
    let sim = built_with(fig13::GRAPH, "plant.q0=[1.1, 2.4]");
    assert!(fig13::Compiled::new(&sim).is_ok());
}

#[test]
fn from_prepared_refuses_another_structure() {
    use fpiac::blocks::{Plant, PlantStructure};
    use fpiac::engine::FromPrepared;
    let sim = built_with(fig13::GRAPH, "plant.substeps=4");
    let plant: Plant = fpiac::codegen::take(&sim, 1).unwrap();
    assert_eq!(
        plant.structure(),
        PlantStructure {
            actuated: &[0],
            integrator: fpiac::blocks::PlantIntegrator::Euler,
            substeps: 4
        }
    );
    let e =
        <Plant<fpiac::models::CoupledSprings, fpiac::dims::Const<2>, fig13::S1> as FromPrepared<
            Plant,
        >>::from_prepared(plant)
        .unwrap_err();
    assert!(matches!(e, fpiac::engine::FormError::Structure { .. }));
    assert_eq!(
        e.to_string(),
        "the plant's structure differs (substeps: compiled 1, given 4): regenerate with `fpiac compile`"
    );
}

#[test]
fn a_block_of_another_type_is_not_taken() {
    let sim = Graph::load(fig13::GRAPH).unwrap().build().unwrap();
    let e = fpiac::codegen::take::<fpiac::blocks::Gain>(&sim, 0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "block `nominal` (TanhSine) is not a `fpiac::blocks::routing::gain::Gain`: the compiled module does not match this fpiac"
    );
    let e = fpiac::codegen::take::<fpiac::blocks::Gain>(&sim, 99).unwrap_err();
    assert_eq!(e, CompileError::NoBlock(99));
    assert_eq!(e.to_string(), "the graph has no block 99");
}

#[test]
fn a_signal_buffer_of_another_length_is_a_fault_not_a_panic() {
    let sim = Graph::load(fig13::GRAPH).unwrap().build().unwrap();
    let mut k = fig13::Compiled::new(&sim).unwrap();
    let c = fpiac::engine::Cycle::new(0, 0.001);
    let e = k.outputs(&c, &mut [0.0; 3]).unwrap_err();
    assert_eq!(
        e.fault.message,
        "the signal buffer's length differs from the compiled one"
    );
    assert!(k.updates(&c, &[0.0; 3]).is_err());
}

#[test]
fn write_project_refuses_no_graph_and_a_missing_fpiac() {
    use fpiac::codegen::{ProjectError, ProjectOptions, write_project};
    let dir = std::env::temp_dir().join(format!("fpiac-project-{}", std::process::id()));
    let e = write_project(&[], &dir, &ProjectOptions::default()).unwrap_err();
    assert_eq!(e, ProjectError::Graph("error: no graph to compile".into()));
    let options = ProjectOptions {
        fpiac: "/no/such/fpiac".into(),
        name: None,
    };
    let graphs = ["graphs/fig13_springs_affine.ron".into()];
    let e = write_project(&graphs, &dir, &options).unwrap_err();
    assert_eq!(
        e,
        ProjectError::Io(
            "error: cannot find the fpiac crate `/no/such/fpiac`: No such file or directory (os error 2)"
                .into()
        )
    );
    assert!(!dir.exists());
}
