//! The cycle loop does not allocate: a counting global allocator sees no
//! allocation while a built graph runs (recording into the preallocated log
//! included).

#[path = "common/counting.rs"]
mod counting;

use counting::{allocations, count_this_thread};

/// Allocations made while running `path` (built beforehand), with and
/// without recording.
fn allocations_while_running(path: &str) -> (usize, usize) {
    let mut sim = fpiac::engine::Graph::load(path).unwrap().build().unwrap();
    let before = allocations();
    sim.run().unwrap();
    let recorded = allocations() - before;
    sim.reset();
    sim.set_recording(false);
    let before = allocations();
    sim.run().unwrap();
    let silent = allocations() - before;
    (recorded, silent)
}

/// One test only: the counter is global, and tests run on parallel threads.
#[test]
fn cycle_loop_does_not_allocate() {
    count_this_thread();
    // the counter counts
    let before = allocations();
    let v = std::hint::black_box(vec![1u8; 10]);
    assert!(allocations() > before);
    drop(v);
    // Every graph under graphs/ runs without a single allocation, and so do
    // the control library's examples (graphs/control/) and those of
    // tests/compiled/ (with the nonlinear, math and routing blocks and the
    // discrete integrators) and the controller comparison's
    // (graphs/comparison/).
    let mut graphs: Vec<_> = [
        "graphs",
        "graphs/control",
        "graphs/comparison",
        "tests/compiled",
    ]
    .iter()
    .flat_map(|folder| std::fs::read_dir(folder).unwrap())
    .map(|e| e.unwrap().path())
    .filter(|p| p.extension().is_some_and(|e| e == "ron"))
    .collect();
    graphs.sort();
    assert!(!graphs.is_empty());
    for g in graphs {
        let (recorded, silent) = allocations_while_running(g.to_str().unwrap());
        assert_eq!(recorded, 0, "{}: allocations while recording", g.display());
        assert_eq!(silent, 0, "{}: allocations without recording", g.display());
    }
    // the regressor form evaluates without allocating: Terms::Coriolis
    // and Terms::Regressor of a URDF tree, the arm and the planar arm
    regressor_form_does_not_allocate();
}

/// `Terms::Coriolis` and `Terms::Regressor` with evaluators and buffers
/// made beforehand.
fn regressor_form_does_not_allocate() {
    use fpiac::models::{Arm3, LinkMass, Model, PlanarArm, Urdf};
    use nalgebra::DMatrix;
    let models: Vec<Box<dyn Model>> = vec![
        Box::new(Urdf::from_file("robots/panda.urdf").unwrap()),
        Box::new(Arm3::exact()),
        Box::new(PlanarArm::uniform(5, 0.5, 1.0, 9.81, LinkMass::Rod)),
    ];
    for model in models {
        let n = model.dof();
        let p = model.regressor_parameters().unwrap().len();
        let mut e = model.regressor_evaluator();
        let (mut c, mut y) = (DMatrix::zeros(n, n), DMatrix::zeros(n, p));
        let (q, qd, v, a) = (vec![0.3; n], vec![-0.7; n], vec![0.2; n], vec![1.1; n]);
        let before = allocations();
        e.coriolis(&q, &qd, &mut c).unwrap();
        e.regressor(&q, &qd, &v, &a, &mut y).unwrap();
        assert_eq!(allocations() - before, 0, "{model:?}: allocations");
    }
}
