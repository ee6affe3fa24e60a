//! `fpiac figures`: every figure panel of the paper reproduced here, and
//! the two stability maps, regenerated into `docs/figures/` (PNG). The
//! panels are the `plots` of the figure graphs (and of the control
//! library's examples, `graphs/control/`); each configuration below
//! is a graph plus `--set` overrides, as in `tests/paper`.

use super::error::{CliError, finish};
use super::sweep::{Job, run_job};
use super::{GraphArgs, load};
use fpiac::plot::{Format, write_panel};
use fpiac::sweep::{ScaleKind, SweepOptions};
use std::path::PathBuf;

/// `fpiac figures` arguments.
#[derive(clap::Args)]
pub struct FiguresArgs {
    /// Output folder.
    #[arg(long, default_value = "docs/figures")]
    out: PathBuf,
    /// Only these folders of the output (`fig13_a7`, `control/mrac_mit`,
    /// `map_fig13_a_lambda_a`, ...), separated by commas; default: all.
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
}

/// The two stability maps' folders.
const MAPS: [&str; 2] = ["map_fig13_a_lambda_a", "map_fig05_lambda_sigma"];

/// Refuses a folder of `--only` that `fpiac figures` does not write.
fn check_only(only: &[String]) -> Result<(), CliError> {
    let known: Vec<&str> = VARIANTS.iter().map(|v| v.dir).chain(MAPS).collect();
    match only.iter().find(|o| !known.contains(&o.as_str())) {
        Some(o) => Err(CliError::Input(format!(
            "--only: no figure folder `{o}`; the folders are: {}",
            known.join(", ")
        ))),
        None => Ok(()),
    }
}

/// A configuration and the panels drawn from it.
struct Variant {
    dir: &'static str,
    graph: &'static str,
    set: &'static [&'static str],
    label: &'static str,
    /// Plot file names of the graph's `plots`; empty: all of them.
    plots: &'static [&'static str],
}

const OFF: &str = "deformation.adaptive=false";
const SPRINGS_CMP: &[&str] = &[
    "q1_first_second",
    "q1_rest",
    "force_first_second",
    "force_rest",
    "tracking",
    "tracking_error",
];
const NOISE: &[&str] = &["tracking", "tracking_error", "q1", "force_zoom"];

const VARIANTS: &[Variant] = &[
    Variant {
        dir: "fig01",
        graph: "fig01_fpiac_arm",
        set: &[],
        label: "Fig. 1 FPIAC",
        plots: &[],
    },
    Variant {
        dir: "fig03",
        graph: "fig03_fpi_mrac_arm",
        set: &[],
        label: "Fig. 3 FPI-MRAC",
        plots: &[],
    },
    Variant {
        dir: "fig06_07_lambda4",
        graph: "fig05_corrupted_arm",
        set: &[],
        label: "Lambda = 4",
        plots: &[],
    },
    Variant {
        dir: "fig08_09_lambda8",
        graph: "fig05_corrupted_arm",
        set: &[
            "kinematic_q1.poles=[8.0]",
            "kinematic_q3.poles=[8.0,8.0,8.0]",
        ],
        label: "Lambda = 8",
        plots: &[],
    },
    Variant {
        dir: "fig10_11_noise",
        graph: "fig05_corrupted_arm",
        set: &["noise.sigma=1e-5"],
        label: "noise 1e-5 rad",
        plots: &[],
    },
    Variant {
        dir: "fig13_a7_nonadaptive",
        graph: "fig13_springs_affine",
        set: &[OFF],
        label: "A = 7, non-adaptive",
        plots: &[
            "tracking",
            "tracking_error",
            "q1",
            "force",
            "q1_first_second",
            "q1_rest",
            "force_first_second",
            "force_rest",
        ],
    },
    Variant {
        dir: "fig13_a7",
        graph: "fig13_springs_affine",
        set: &[],
        label: "A = 7, adaptive",
        plots: SPRINGS_CMP,
    },
    Variant {
        dir: "fig13_a5_nonadaptive",
        graph: "fig13_springs_affine",
        set: &["desired.a=5.0", OFF],
        label: "A = 5, non-adaptive",
        plots: SPRINGS_CMP,
    },
    Variant {
        dir: "fig13_a5",
        graph: "fig13_springs_affine",
        set: &["desired.a=5.0"],
        label: "A = 5, adaptive",
        plots: SPRINGS_CMP,
    },
    Variant {
        dir: "fig13_a04_nonadaptive",
        graph: "fig13_springs_affine",
        set: &["desired.a=0.4", OFF],
        label: "A = 0.4, non-adaptive",
        plots: &[
            "q1_first_two_seconds",
            "q1_after_two_seconds",
            "force_first_two_seconds",
            "force_after_two_seconds",
            "tracking",
            "tracking_error",
        ],
    },
    Variant {
        dir: "fig13_a04",
        graph: "fig13_springs_affine",
        set: &["desired.a=0.4"],
        label: "A = 0.4, adaptive",
        plots: &[
            "q1_first_three_seconds",
            "q1_after_three_seconds",
            "force_first_two_seconds",
            "force_after_two_seconds",
            "tracking",
            "tracking_error",
        ],
    },
    Variant {
        dir: "fig24_noise_nonadaptive",
        graph: "fig13_springs_affine",
        set: &["noise.sigma=1e-6", OFF],
        label: "A = 7, noise, non-adaptive",
        plots: NOISE,
    },
    Variant {
        dir: "fig25_noise",
        graph: "fig13_springs_affine",
        set: &["noise.sigma=1e-6"],
        label: "A = 7, noise, adaptive",
        plots: NOISE,
    },
    Variant {
        dir: "fig27_29_complex_nonadaptive",
        graph: "fig26_springs_complex",
        set: &[OFF],
        label: "complex, non-adaptive",
        plots: SPRINGS_CMP,
    },
    Variant {
        dir: "fig27_29_complex",
        graph: "fig26_springs_complex",
        set: &[],
        label: "complex, adaptive",
        plots: SPRINGS_CMP,
    },
    Variant {
        dir: "fig30_complex_noise",
        graph: "fig26_springs_complex",
        set: &["noise.sigma=1e-6"],
        label: "complex, noise, adaptive",
        plots: NOISE,
    },
    // the control library's examples (graphs/control/, docs/CONTROL.md)
    Variant {
        dir: "control/pid_dc_motor",
        graph: "control/pid_dc_motor",
        set: &[],
        label: "PID speed loop of a DC motor",
        plots: &[],
    },
    Variant {
        dir: "control/mrac_mit",
        graph: "control/mrac_mit",
        set: &[],
        label: "MRAC, MIT rule",
        plots: &[],
    },
    Variant {
        dir: "control/mrac_lyapunov",
        graph: "control/mrac_lyapunov",
        set: &[],
        label: "MRAC, Lyapunov rule",
        plots: &[],
    },
    Variant {
        dir: "control/gain_schedule",
        graph: "control/gain_schedule",
        set: &[],
        label: "gain schedule by Lookup1D",
        plots: &[],
    },
];

fn graph_args(graph: &str, set: &[&str]) -> GraphArgs {
    GraphArgs {
        graph: PathBuf::from(format!("graphs/{graph}.ron")),
        set: set.iter().map(|s| s.to_string()).collect(),
        duration: None,
        dt: None,
    }
}

fn panels(out: &std::path::Path, v: &Variant) -> Result<usize, CliError> {
    let graph = load(&graph_args(v.graph, v.set))?;
    let mut sim = graph.build()?;
    if let Err(f) = sim.run() {
        return Err(CliError::Run(fpiac::run::RunError::Fault {
            fault: f,
            note: format!("\n  note: in the figures of `{}`; nothing was drawn", v.dir),
        }));
    }
    let dir = out.join(v.dir);
    std::fs::create_dir_all(&dir)
        .map_err(|source| CliError::io("create the output folder", &dir, source))?;
    let plots = fpiac::plot::plots_of(&graph)?;
    let mut n = 0;
    for p in &plots {
        if v.plots.is_empty() || v.plots.contains(&p.file.as_str()) {
            write_panel(p, sim.log(), &dir, &[Format::Png], Some(v.label))?;
            n += 1;
        }
    }
    if let Some(missing) = v
        .plots
        .iter()
        .find(|f| !plots.iter().any(|p| p.file == **f))
    {
        return Err(CliError::Input(format!(
            "{}: the graph has no plot `{missing}`",
            v.graph
        )));
    }
    Ok(n)
}

/// `fpiac figures`; returns the exit code.
pub fn main(args: FiguresArgs) -> i32 {
    if let Err(e) = check_only(&args.only) {
        return finish(Err(e));
    }
    let wanted = |dir: &str| args.only.is_empty() || args.only.iter().any(|o| o == dir);
    let mut total = 0;
    for v in VARIANTS.iter().filter(|v| wanted(v.dir)) {
        match panels(&args.out, v) {
            Ok(n) => total += n,
            Err(e) => return finish(Err(e)),
        }
    }
    outln!("{total} panels in {}", args.out.display());
    let fig13 = [
        "desired.a=[-1.0,-0.5,0.1,0.2,0.4,0.7,1.0,2.0,3.0,5.0,7.0,9.0]".to_string(),
        "deformation.lambda_a=0.1:1.0:10".to_string(),
    ];
    let fig05 = [
        "Lambda=[1.0,2.0,3.0,4.0,6.0,8.0,10.0,12.0]".to_string(),
        "noise.sigma=[0.0,1e-6,1e-5,1e-4,1e-3]".to_string(),
    ];
    let maps = [
        (
            graph_args("fig13_springs_affine", &[]),
            &fig13[..],
            "desired.a",
            "deformation.lambda_a",
            MAPS[0],
            "Fig. 13, q2 after 3 s",
            Some("m"),
        ),
        (
            graph_args(
                "fig05_corrupted_arm",
                &[
                    "kinematic_q1.poles=[{Lambda}]",
                    "kinematic_q3.poles=[{Lambda},{Lambda},{Lambda}]",
                ],
            ),
            &fig05[..],
            "Lambda",
            "noise.sigma",
            MAPS[1],
            "Fig. 5, qd1 and q3 after 3 s",
            None,
        ),
    ];
    for (graph, grid, x, y, dir, title, unit) in maps {
        if !wanted(dir) {
            continue;
        }
        let code = run_job(&Job {
            graph,
            grid,
            opts: SweepOptions::default(),
            out: Some(args.out.join(dir)),
            threads: None,
            map: Some((x.into(), y.into(), "rms_error".into())),
            scale: ScaleKind::default(),
            unit: unit.map(String::from),
            title: Some(title.into()),
            formats: &[Format::Png],
            resume: super::resume::Resume::Auto,
            allow_invalid: true,
            overwrite: true,
        });
        if code != 0 {
            return code;
        }
    }
    0
}
