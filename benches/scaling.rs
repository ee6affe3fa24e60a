//! Cost growth (issue #5, item 4), measured and plotted:
//!
//! - (a) cycles: Fig. 13, logging off, 1 s to 1000 s simulated; the log's
//!   memory with logging on;
//! - (b) graph size: K independent copies of the Fig. 13 loop, K = 1..1000;
//! - (c) degrees of freedom: an N-link planar arm under `InverseDynamics`
//!   (Fig. 3's FPI-MRAC structure), N = 2..200, and the dense solvers
//!   (elimination vs faer's LU) to find the crossover, and fpiac's
//!   fixed-size elimination against nalgebra's fixed-size LU for N = 2..8;
//! - (d) sweeps: full Fig. 13 runs per second on 1 and 2 threads.
//!
//! Every series is printed, written as CSV and rendered as SVG (into
//! `docs/perf/` with `FPIAC_PERF_DOCS=1`, else under the target directory).
//! Times are medians of repeated runs.
//!
//! `cargo bench --bench scaling`

#[path = "common/svg.rs"]
mod svg;
#[path = "common/timing.rs"]
mod timing;

use fpiac::blocks::{
    AbstractRotation, ChainFilter, Delay, GaussianNoise, InverseDynamics, Kinematic, Plant, Sine,
};
use fpiac::engine::{Graph, Simulation};
use fpiac::linalg::{FAER_MIN_DIM, LinearSolver, solve_in_place, solve_stack};
use fpiac::models::{Dynamics, LinkMass, PlanarArm, Terms};
use nalgebra::DMatrix;
use svg::{Plot, Series};
use timing::{median, out_dir, seconds, write_csv};

fn fig13() -> Graph {
    let path = format!(
        "{}/graphs/fig13_springs_affine.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    Graph::load(&path).unwrap()
}

/// Median seconds of `reps` full runs (after one untimed run).
fn run_time(sim: &mut Simulation, reps: usize) -> f64 {
    sim.run().unwrap();
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            seconds(|| {
                sim.reset();
                sim.run().unwrap();
            })
        })
        .collect();
    median(&mut t)
}

fn plot(name: &str, p: &Plot<'_>, series: &[Series]) {
    svg::write(&out_dir().join(name), p, series);
}

/// (a) run time against simulated duration, and the log's memory.
fn cycles() {
    println!("(a) cycles: fig13, logging off");
    let mut rows = Vec::new();
    for d in [1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0] {
        let mut g = fig13();
        g.duration = Some(d);
        let mut sim = g.build().unwrap();
        sim.set_recording(false);
        let reps = if d >= 300.0 { 3 } else { 7 };
        let t = run_time(&mut sim, reps);
        let n = sim.cycles() as f64;
        println!(
            "  {d:6} s: {n:8} cycles in {t:.4} s = {:.1} ns/cycle",
            t / n * 1e9
        );
        rows.push(vec![d, n, t, t / n * 1e9]);
    }
    write_csv("cycles.csv", "duration_s,cycles,wall_s,ns_per_cycle", &rows);
    plot(
        "cycles.svg",
        &Plot {
            title: "(a) Fig. 13, logging off: wall time vs simulated time",
            x_label: "simulated duration (s)",
            y_label: "wall time (s)",
            log_x: true,
            log_y: true,
        },
        &[Series {
            name: "measured".into(),
            points: rows.iter().map(|r| (r[0], r[2])).collect(),
        }],
    );
    println!("(a) log memory: fig13, logging on");
    let mut mem = Vec::new();
    for d in [1.0, 10.0, 100.0] {
        let mut g = fig13();
        g.duration = Some(d);
        let mut sim = g.build().unwrap();
        let t = run_time(&mut sim, 3);
        let width = sim.log().columns().len() + 1;
        let bytes = (sim.log().rows() * width * 8) as f64;
        println!(
            "  {d:6} s: {} rows x {width} values = {:.1} MB, {:.1} ns/cycle",
            sim.log().rows(),
            bytes / 1e6,
            t / sim.cycles() as f64 * 1e9
        );
        mem.push(vec![
            d,
            sim.log().rows() as f64,
            width as f64,
            bytes / 1e6,
            t / sim.cycles() as f64 * 1e9,
        ]);
    }
    write_csv(
        "log_memory.csv",
        "duration_s,rows,values_per_row,megabytes,ns_per_cycle",
        &mem,
    );
}

/// K prefixed copies of the Fig. 13 graph in one graph.
fn copies(k: usize, duration: f64) -> Graph {
    let one = fig13();
    let mut g = Graph::new("copies", one.dt.unwrap_or(1e-3), duration);
    for i in 0..k {
        for b in &one.blocks {
            g.blocks.push(fpiac::engine::NamedBlock {
                name: format!("c{i}_{}", b.name),
                node: b.node.clone(),
            });
        }
        for w in &one.wires {
            g.connect(format!("c{i}_{}", w.from), format!("c{i}_{}", w.to));
        }
    }
    g
}

/// (b) cost per block against the number of blocks.
fn graph_size() {
    println!("(b) graph size: K copies of fig13 (9 blocks each), logging off");
    let mut rows = Vec::new();
    for k in [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000] {
        let cycles = (20_000 / k).max(50);
        let g = copies(k, cycles as f64 * 1e-3);
        let mut sim = None;
        let build = seconds(|| sim = Some(g.build().unwrap()));
        let mut sim = sim.unwrap();
        sim.set_recording(false);
        let t = run_time(&mut sim, 5);
        let blocks = 9 * k;
        let per_block = t / cycles as f64 / blocks as f64 * 1e9;
        println!(
            "  K = {k:4}: {blocks:5} blocks, {:9.1} ns/cycle, {per_block:6.1} ns per block-cycle, build {build:.3} s",
            t / cycles as f64 * 1e9
        );
        rows.push(vec![
            k as f64,
            blocks as f64,
            t / cycles as f64 * 1e9,
            per_block,
            build,
        ]);
    }
    write_csv(
        "graph_size.csv",
        "copies,blocks,ns_per_cycle,ns_per_block_cycle,build_s",
        &rows,
    );
    plot(
        "graph_size.svg",
        &Plot {
            title: "(b) K copies of the Fig. 13 loop: cost per block",
            x_label: "blocks (9 K)",
            y_label: "ns per block per cycle",
            log_x: true,
            log_y: false,
        },
        &[Series {
            name: "measured".into(),
            points: rows.iter().map(|r| (r[1], r[3])).collect(),
        }],
    );
}

/// Fig. 3's structure on an N-link planar arm: exact plant, approximate
/// models (masses x 1.2), every joint prescribed and actuated.
fn arm_graph(n: usize, duration: f64) -> Graph {
    let exact = PlanarArm::uniform(n, 1.0, 1.0, 9.81, LinkMass::Rod);
    let approx = PlanarArm::uniform(n, 1.0, 1.2, 9.81, LinkMass::Rod);
    let all: Vec<usize> = (0..n).collect();
    // hanging down, small motions about the stable equilibrium
    let mut q0 = vec![0.0; n];
    q0[0] = -std::f64::consts::FRAC_PI_2;
    let mut nominal = Sine::new(vec![0.05; n], vec![1.0; n]);
    nominal.offset = q0.clone();
    let mut g = Graph::new("planar", 1e-3, duration);
    g.add("nominal", nominal)
        .add(
            "plant",
            Plant::new(Box::new(exact), all.clone(), q0.clone(), vec![0.0; n]),
        )
        .add("noise", GaussianNoise::new(0.0, 1))
        .add("filter", ChainFilter::new(3, 1000.0, q0))
        .add("kinematic", Kinematic::eq9b(6.0))
        .add(
            "desired",
            InverseDynamics::new(Box::new(approx.clone()), all.clone(), all.clone()),
        )
        .add(
            "response",
            InverseDynamics::new(Box::new(approx), all.clone(), all),
        )
        .add(
            "deformation",
            // R_a far above the torque norms, which grow like N^3.5 here
            AbstractRotation::new(1e4 * (n as f64).powf(3.5), 0.9),
        )
        .add("delay", Delay::new(vec![0.0; n]));
    for (a, b) in [
        ("plant.q", "noise.u"),
        ("noise.y", "filter.u"),
        ("nominal.q", "kinematic.nominal_q"),
        ("nominal.qd", "kinematic.nominal_qd"),
        ("nominal.qdd", "kinematic.nominal_qdd"),
        ("filter.q", "kinematic.q"),
        ("filter.qd", "kinematic.qd"),
        ("filter.q", "desired.q"),
        ("filter.qd", "desired.qd"),
        ("kinematic.desired", "desired.qdd"),
        ("filter.q", "response.q"),
        ("filter.qd", "response.qd"),
        ("plant.qdd", "response.qdd"),
        ("desired.u", "deformation.desired"),
        ("delay.y", "deformation.previous"),
        ("response.u", "deformation.response"),
        ("deformation.deformed", "delay.u"),
        ("deformation.deformed", "plant.u"),
    ] {
        g.connect(a, b);
    }
    g
}

const DOFS: [usize; 17] = [
    2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 72, 80, 96, 128, 160, 200,
];

/// Median ns of `f` over `reps` calls (7 samples).
fn per_call_ns(reps: usize, f: &mut dyn FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..7)
        .map(|_| {
            seconds(|| {
                for _ in 0..reps {
                    f();
                }
            }) / reps as f64
                * 1e9
        })
        .collect();
    median(&mut t)
}

/// The systems the solver series solve: the `n`-link arm's mass matrix at
/// a fixed pose and a right-hand side `1, 2, ..., n`.
fn arm_system(n: usize) -> (DMatrix<f64>, Vec<f64>) {
    let arm = PlanarArm::uniform(n, 1.0 / n as f64, 1.0 / n as f64, 9.81, LinkMass::Rod);
    let q: Vec<f64> = (0..n).map(|i| 0.3 * (i as f64).sin()).collect();
    let mut m = DMatrix::zeros(n, n);
    arm.evaluate(&mut (), &q, &[], Terms::Mass(&mut m)).unwrap();
    (m, (0..n).map(|i| 1.0 + i as f64).collect())
}

/// Median ns per solve of the arm's `N x N` mass matrix at a fixed pose on
/// the stack: fpiac's fixed-size elimination (`linalg::solve_stack`) and
/// nalgebra's fixed-size LU (`SMatrix::lu`, partial pivoting). A macro: the
/// nalgebra decomposition needs a concrete `N`.
macro_rules! small_solve_ns {
    ($n:literal) => {{
        const N: usize = $n;
        let (m0, b0) = arm_system(N);
        let s0 = nalgebra::SMatrix::<f64, N, N>::from_fn(|r, c| m0[(r, c)]);
        let sb0 = nalgebra::SVector::<f64, N>::from_fn(|i, _| b0[i]);
        let mut b = b0.clone();
        let ours = per_call_ns(200_000, &mut || {
            b.copy_from_slice(&b0);
            solve_stack::<N>(std::hint::black_box(&m0), &mut b).unwrap();
            std::hint::black_box(&b);
        });
        let mut sb = sb0;
        let theirs = per_call_ns(200_000, &mut || {
            sb = sb0;
            let lu = std::hint::black_box(s0).lu();
            assert!(lu.solve_mut(&mut sb));
            std::hint::black_box(&sb);
        });
        (ours, theirs)
    }};
}

/// Median ns per solve of the arm's mass matrix at a fixed pose.
fn solve_ns(n: usize, faer: bool) -> f64 {
    let (m0, b0) = arm_system(n);
    let mut solver = LinearSolver::with_threshold(n, 0);
    let (mut m, mut b) = (m0.clone(), b0.clone());
    let reps = (200_000 / (n * n)).clamp(3, 20_000);
    let mut t: Vec<f64> = (0..7)
        .map(|_| {
            seconds(|| {
                for _ in 0..reps {
                    m.copy_from(&m0);
                    b.copy_from_slice(&b0);
                    if faer {
                        solver.solve(&mut m, &mut b).unwrap();
                    } else {
                        solve_in_place(&mut m, &mut b).unwrap();
                    }
                    std::hint::black_box(&b);
                }
            }) / reps as f64
                * 1e9
        })
        .collect();
    median(&mut t)
}

/// (c) cost per cycle against the degrees of freedom, and the solvers.
fn dof() {
    println!("(c) degrees of freedom: N-link planar arm, FPI-MRAC, logging off");
    let mut rows = Vec::new();
    for n in DOFS {
        // short runs at large N: the explicit Euler loop of a long chain
        // diverges after ~140 cycles at N = 160 (the cost is what is measured)
        let cycles = (1_000_000 / (n * n)).clamp(20, 5_000);
        let mut sim = arm_graph(n, cycles as f64 * 1e-3).build().unwrap();
        sim.set_recording(false);
        let t = run_time(&mut sim, 5) / cycles as f64 * 1e9;
        let ge = solve_ns(n, false);
        let fa = solve_ns(n, true);
        println!(
            "  N = {n:3}: {t:11.0} ns/cycle; one {n}x{n} solve: elimination {ge:9.0} ns, faer LU {fa:9.0} ns",
        );
        rows.push(vec![n as f64, t, ge, fa]);
    }
    println!("  small systems on the stack (one solve of the arm's mass matrix):");
    let mut small = Vec::new();
    for (n, (ours, theirs)) in [
        (2, small_solve_ns!(2)),
        (3, small_solve_ns!(3)),
        (4, small_solve_ns!(4)),
        (6, small_solve_ns!(6)),
        (8, small_solve_ns!(8)),
    ] {
        println!(
            "  N = {n}: fpiac fixed-size elimination {ours:6.1} ns, nalgebra fixed-size LU {theirs:6.1} ns"
        );
        small.push(vec![n as f64, ours, theirs]);
    }
    write_csv(
        "small_solvers.csv",
        "dof,fpiac_fixed_ns_per_solve,nalgebra_fixed_lu_ns_per_solve",
        &small,
    );
    let cross = rows.iter().find(|r| r[3] < r[2]).map(|r| r[0]);
    match cross {
        Some(n) => println!(
            "  solver crossover: faer faster from N = {n} (LinearSolver switches at FAER_MIN_DIM = {FAER_MIN_DIM})"
        ),
        None => println!("  solver crossover: faer never faster up to N = 200"),
    }
    write_csv(
        "dof.csv",
        "dof,ns_per_cycle,elimination_ns_per_solve,faer_lu_ns_per_solve",
        &rows,
    );
    plot(
        "dof.svg",
        &Plot {
            title: "(c) N-link planar arm under InverseDynamics",
            x_label: "degrees of freedom N",
            y_label: "ns",
            log_x: true,
            log_y: true,
        },
        &[
            Series {
                name: "per cycle (graph)".into(),
                points: rows.iter().map(|r| (r[0], r[1])).collect(),
            },
            Series {
                name: "solve: elimination".into(),
                points: rows.iter().map(|r| (r[0], r[2])).collect(),
            },
            Series {
                name: "solve: faer LU".into(),
                points: rows.iter().map(|r| (r[0], r[3])).collect(),
            },
        ],
    );
}

/// (d) full Fig. 13 runs per second on 1 and 2 threads.
fn sweeps() {
    println!("(d) sweeps: full fig13 runs (10 s simulated, logging off) per second");
    let mut base = fig13().build().unwrap();
    base.set_recording(false);
    let runs = 64;
    let mut rows = Vec::new();
    for threads in [1usize, 2] {
        let mut rates: Vec<f64> = (0..5)
            .map(|_| {
                let t = seconds(|| {
                    std::thread::scope(|s| {
                        for th in 0..threads {
                            let mut sim = base.clone();
                            s.spawn(move || {
                                for _ in (th..runs).step_by(threads) {
                                    sim.reset();
                                    sim.run().unwrap();
                                }
                            });
                        }
                    });
                });
                runs as f64 / t
            })
            .collect();
        let r = median(&mut rates);
        println!("  {threads} thread(s): {r:.1} runs/s");
        rows.push(vec![threads as f64, r]);
    }
    write_csv("sweep.csv", "threads,runs_per_s", &rows);
    plot(
        "sweep.svg",
        &Plot {
            title: "(d) Fig. 13 sweep: runs per second",
            x_label: "threads",
            y_label: "runs per second",
            log_x: false,
            log_y: false,
        },
        &[Series {
            name: "measured".into(),
            points: rows.iter().map(|r| (r[0], r[1])).collect(),
        }],
    );
}

fn main() {
    cycles();
    graph_size();
    dof();
    sweeps();
    println!("series and plots written under {}", out_dir().display());
}
