//! The controller comparison of `docs/COMPARISON.md`: FPIAC against computed
//! torque, PD with gravity compensation, a PID per joint, Slotine-Li
//! adaptive control and sliding-mode control, on the UR5 with
//! `graphs/ur5_fpiac.ron`'s wrong model and on the fully actuated arm of
//! Fig. 1 (`graphs/fig01_fpiac_arm.ron`), every controller tuned by the
//! rule written in its graph file (`graphs/comparison/`); and FPIAC with
//! its response measured (`*_fpiac_measured_response.ron`).
//!
//! 1. The table: RMS and maximum tracking error over the last half, the
//!    maximum torque, and the torque's total variation per second over the
//!    last half (chattering), for measurement noise of 0, 1e-4 and 1e-3 rad
//!    and a controller period of 1 ms and 4 ms (`rates` of the controller's
//!    blocks), printed as Markdown.
//! 2. The model-error sweep: the controller model's masses (and the arm's
//!    `Theta`) scaled from 0.5 to 2 of the true ones, RMS error over the
//!    last half without noise at 1 ms: `docs/figures/comparison/model_error`.
//! 3. The tracking-error norm of every controller against time, one figure
//!    per robot: `docs/figures/comparison/{ur5,arm3}_tracking`.
//!
//! `cargo run --release --example comparison` (about a minute).

use fpiac::engine::{Graph, SignalLog};
use plotters::prelude::*;

/// A controller of the comparison on one robot.
struct Controller {
    /// Its name in the table and the legends.
    label: &'static str,
    /// Its graph file.
    graph: &'static str,
    /// The blocks that make the controller (their rate is its period).
    blocks: &'static [&'static str],
    /// The path of its model (`None`: the PID has none).
    model: Option<&'static str>,
    /// Its torque signal.
    force: &'static str,
    /// More `--set` values for a measurement noise `sigma` (rad), given
    /// the graph.
    noisy: fn(&str, f64) -> Vec<(String, String)>,
    /// Whether the model-error sweep and the tracking figure draw it.
    drawn: bool,
}

fn nothing(_: &str, _: f64) -> Vec<(String, String)> {
    Vec::new()
}

/// Slotine-Li control against noise: a dead zone for a noise `sigma`, the
/// 95th percentile of `|s|` that the noise alone causes on the UR5 with
/// the estimates frozen (`adaptive: false`, last half: 1.14 rad/s at 1e-4
/// rad and 5.15 rad/s at 1e-3 rad, rounded up), and the projection onto
/// the box `theta_0 +- (|theta_0| + 0.01)` around the model's parameters
/// `theta_0` (each mass between 0 and twice the model's).
fn robust(graph: &str, sigma: f64) -> Vec<(String, String)> {
    let d = if sigma >= 1e-3 {
        5.2
    } else if sigma > 0.0 {
        1.2
    } else {
        0.0
    };
    let mut g = Graph::load(graph).expect("graph loads");
    g.duration = Some(g.dt.expect("the graph has a dt"));
    let mut sim = g.build().expect("graph builds");
    sim.run().expect("one cycle runs");
    let theta0: Vec<f64> = columns(sim.log(), "controller.theta")
        .iter()
        .map(|c| c[0])
        .collect();
    let list = |sign: f64| {
        let v: Vec<String> = theta0
            .iter()
            .map(|t| format!("{:?}", t + sign * (t.abs() + 0.01)))
            .collect();
        format!("[{}]", v.join(", "))
    };
    vec![
        ("controller.dead_zone".into(), format!("{d:?}")),
        ("controller.lower".into(), list(-1.0)),
        ("controller.upper".into(), list(1.0)),
    ]
}

/// A robot of the comparison.
struct Robot {
    name: &'static str,
    title: &'static str,
    controllers: Vec<Controller>,
    /// The `--set` values that scale the controller model's masses by `s`
    /// from the true robot's, for the model at `path`.
    scaled: fn(&str, f64) -> Vec<(String, String)>,
}

fn controllers(robot: &'static str) -> Vec<Controller> {
    let fpiac_graph = if robot == "ur5" {
        "graphs/ur5_fpiac.ron"
    } else {
        "graphs/fig01_fpiac_arm.ron"
    };
    let file = |law: &str| -> &'static str {
        Box::leak(format!("graphs/comparison/{robot}_{law}.ron").into_boxed_str())
    };
    vec![
        Controller {
            label: "FPIAC",
            graph: fpiac_graph,
            blocks: &["kinematic", "deformation", "delay", "model"],
            model: Some("model.model"),
            force: "model.u",
            noisy: nothing,
            drawn: true,
        },
        Controller {
            label: "FPIAC, measured qdd",
            graph: file("fpiac_measured_response"),
            blocks: &["kinematic", "deformation", "delay", "model"],
            model: Some("model.model"),
            force: "model.u",
            noisy: nothing,
            drawn: true,
        },
        Controller {
            label: "computed torque",
            graph: file("computed_torque"),
            blocks: &["kinematic", "model"],
            model: Some("model.model"),
            force: "model.u",
            noisy: nothing,
            drawn: true,
        },
        Controller {
            label: "PD + gravity",
            graph: file("pd_gravity"),
            blocks: &["controller"],
            model: Some("controller.model"),
            force: "controller.u",
            noisy: nothing,
            drawn: true,
        },
        Controller {
            label: "PID per joint",
            graph: file("pid"),
            blocks: &["controller"],
            model: None,
            force: "controller.u",
            noisy: nothing,
            drawn: true,
        },
        Controller {
            label: "Slotine-Li",
            graph: file("slotine_li"),
            blocks: &["controller"],
            model: Some("controller.model"),
            force: "controller.u",
            noisy: nothing,
            drawn: true,
        },
        Controller {
            label: "Slotine-Li, dead zone, bounds",
            graph: file("slotine_li"),
            blocks: &["controller"],
            model: Some("controller.model"),
            force: "controller.u",
            noisy: robust,
            drawn: false,
        },
        Controller {
            label: "sliding mode",
            graph: file("sliding_mode"),
            blocks: &["controller"],
            model: Some("controller.model"),
            force: "controller.u",
            noisy: nothing,
            drawn: true,
        },
    ]
}

fn ur5_scaled(path: &str, s: f64) -> Vec<(String, String)> {
    vec![
        (format!("{path}.mass_scale"), format!("{s:?}")),
        (format!("{path}.links"), "{}".into()),
    ]
}

fn arm3_scaled(path: &str, s: f64) -> Vec<(String, String)> {
    [("m2", 10.0), ("m3", 20.0), ("theta", 50.0)]
        .iter()
        .map(|(p, v)| (format!("{path}.{p}"), format!("{:?}", v * s)))
        .collect()
}

/// What one run measured, or its fault.
struct Measured {
    rms: f64,
    max: f64,
    max_force: f64,
    variation: f64,
}

/// Runs `graph` with the overrides `set`; the log and, on a fault, when.
fn run(graph: &str, set: &[(String, String)]) -> (SignalLog, Option<String>) {
    let mut g = Graph::load(graph).expect("graph loads");
    for (p, v) in set {
        g.set(p, v).unwrap_or_else(|e| panic!("{p}={v}: {e}"));
    }
    let mut sim = g.build().expect("graph builds");
    let fault = sim
        .run()
        .err()
        .map(|f| format!("fault at t = {} s", fpiac::engine::round_time(f.time)));
    (sim.log().clone(), fault)
}

/// The columns of `log` whose names start with `prefix` followed by `[`.
fn columns(log: &SignalLog, prefix: &str) -> Vec<Vec<f64>> {
    let p = format!("{prefix}[");
    log.columns()
        .iter()
        .filter(|c| c.starts_with(&p))
        .map(|c| log.column(c).expect("listed column"))
        .collect()
}

/// The metrics of a run of `c`: errors and variation over `t >= settle`.
fn measure(log: &SignalLog, c: &Controller, settle: f64) -> Measured {
    let time = log.time();
    let first = time.iter().position(|&t| t >= settle - 1e-9).unwrap_or(0);
    let rows = time.len();
    let errors = columns(log, "tracking_error.y");
    let forces = columns(log, c.force);
    let e: Vec<f64> = errors
        .iter()
        .flat_map(|v| v[first..].iter().copied())
        .collect();
    let rms = (e.iter().map(|x| x * x).sum::<f64>() / e.len().max(1) as f64).sqrt();
    let max = e.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let max_force = forces
        .iter()
        .flat_map(|v| v.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let span = time[rows - 1] - time[first];
    let variation = forces
        .iter()
        .map(|v| {
            v[first..]
                .windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .sum::<f64>()
        })
        .sum::<f64>()
        / span;
    Measured {
        rms,
        max,
        max_force,
        variation,
    }
}

fn with_rate(c: &Controller, rate: usize, sigma: f64) -> Vec<(String, String)> {
    let mut set = vec![("noise.sigma".to_string(), format!("{sigma:?}"))];
    for b in c.blocks {
        set.push((format!("rates.{b}"), rate.to_string()));
    }
    set.extend((c.noisy)(c.graph, sigma));
    set
}

fn table(robot: &Robot) {
    println!("\n### {}\n", robot.title);
    println!(
        "| controller | noise (rad) | period (ms) | RMS error (rad) | max error (rad) | max torque (N m) | torque variation (N m/s) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for c in &robot.controllers {
        for sigma in [0.0, 1e-4, 1e-3] {
            for rate in [1, 4] {
                let (log, fault) = run(c.graph, &with_rate(c, rate, sigma));
                let noise = if sigma == 0.0 {
                    "0".to_string()
                } else {
                    format!("{sigma:.0e}")
                };
                match fault {
                    Some(f) => println!("| {} | {noise} | {rate} | {f} | | | |", c.label),
                    None => {
                        let m = measure(&log, c, 5.0);
                        println!(
                            "| {} | {noise} | {rate} | {:.2e} | {:.2e} | {:.1} | {:.1} |",
                            c.label, m.rms, m.max, m.max_force, m.variation
                        );
                    }
                }
            }
        }
    }
}

/// One line of a figure: its label and points (`None`: a fault).
type Series = (String, Vec<(f64, Option<f64>)>);

fn model_error(robot: &Robot) -> Vec<Series> {
    let scales: Vec<f64> = (0..=12).map(|i| 0.5 + 0.125 * i as f64).collect();
    println!(
        "\n### {}: RMS error over the last half (rad) against the model's mass scale\n",
        robot.title
    );
    print!("| controller |");
    for s in &scales {
        print!(" {s} |");
    }
    println!("\n|---|{}", "---|".repeat(scales.len()));
    let mut series = Vec::new();
    for c in robot.controllers.iter().filter(|c| c.drawn) {
        print!("| {} |", c.label);
        let mut points = Vec::new();
        for &s in &scales {
            let set = match c.model {
                Some(path) => (robot.scaled)(path, s),
                None => Vec::new(),
            };
            let (log, fault) = run(c.graph, &set);
            let v = fault.is_none().then(|| measure(&log, c, 5.0).rms);
            match v {
                Some(v) => print!(" {v:.2e} |"),
                None => print!(" fault |"),
            }
            points.push((s, v));
        }
        println!();
        series.push((c.label.to_string(), points));
    }
    series
}

fn tracking(robot: &Robot) -> Vec<Series> {
    robot
        .controllers
        .iter()
        .filter(|c| c.drawn)
        .map(|c| {
            let (log, _) = run(c.graph, &[]);
            let errors = columns(&log, "tracking_error.y");
            let points = log
                .time()
                .into_iter()
                .enumerate()
                .step_by(10)
                .filter(|(_, t)| *t >= 0.1)
                .map(|(k, t)| {
                    let norm = errors.iter().map(|v| v[k] * v[k]).sum::<f64>().sqrt();
                    (t, Some(norm))
                })
                .collect();
            (c.label.to_string(), points)
        })
        .collect()
}

const COLOURS: [RGBColor; 7] = [
    RGBColor(214, 39, 40),
    RGBColor(247, 129, 191),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
];

/// One panel: `series` on a log-scale vertical axis.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
    markers: bool,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let font = fpiac::plot::FONT;
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let xs: Vec<f64> = series
        .iter()
        .flat_map(|s| s.1.iter().map(|p| p.0))
        .collect();
    let ys: Vec<f64> = series
        .iter()
        .flat_map(|s| s.1.iter().filter_map(|p| p.1))
        .collect();
    let (x0, x1) = (
        xs.iter().cloned().fold(f64::INFINITY, f64::min),
        xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    );
    let lo = ys.iter().cloned().fold(f64::INFINITY, f64::min) / 2.0;
    let hi = ys.iter().cloned().fold(0.0, f64::max) * 8.0;
    let mut chart = ChartBuilder::on(area)
        .caption(title, (font, 18))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x0..x1, (lo..hi).log_scale())
        .map_err(e)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .label_style((font, 14))
        .axis_desc_style((font, 15))
        .draw()
        .map_err(e)?;
    for ((label, points), colour) in series.iter().zip(COLOURS) {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter_map(|p| p.1.map(|v| (p.0, v)))
            .collect();
        chart
            .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
            .map_err(e)?
            .label(label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 22, y)], colour.stroke_width(2))
            });
        if markers {
            chart
                .draw_series(pts.into_iter().map(|p| Circle::new(p, 3, colour.filled())))
                .map_err(e)?;
        }
    }
    chart
        .configure_series_labels()
        .label_font((font, 13))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .position(SeriesLabelPosition::UpperMiddle)
        .draw()
        .map_err(e)?;
    Ok(())
}

/// The panels `(title, series)` side by side, as SVG and PNG under
/// `docs/figures/comparison/NAME`.
fn figure(
    name: &str,
    x_desc: &str,
    y_desc: &str,
    panels: &[(String, Vec<Series>)],
    markers: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    fpiac::plot::ensure_font()?;
    let dir = std::path::Path::new("docs/figures/comparison");
    std::fs::create_dir_all(dir)?;
    let size = (
        if panels.len() == 1 {
            900
        } else {
            600 * panels.len() as u32
        },
        500,
    );
    let svg = dir.join(format!("{name}.svg"));
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        for (area, (title, series)) in root.split_evenly((1, panels.len())).iter().zip(panels) {
            panel(area, title, x_desc, y_desc, series, markers)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    let mut rgb = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = fpiac::plot::Bitmap::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        for (area, (title, series)) in root.split_evenly((1, panels.len())).iter().zip(panels) {
            panel(area, title, x_desc, y_desc, series, markers)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    std::fs::write(
        dir.join(format!("{name}.png")),
        fpiac::plot::encode_png(&rgb, size)?,
    )?;
    println!("\nfigure: docs/figures/comparison/{name}.{{png,svg}}");
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robots = [
        Robot {
            name: "ur5",
            title: "UR5, model 20-50% heavier",
            controllers: controllers("ur5"),
            scaled: ur5_scaled,
        },
        Robot {
            name: "arm3",
            title: "Fig. 1 arm, Table 1's approximate model",
            controllers: controllers("arm3"),
            scaled: arm3_scaled,
        },
    ];
    for r in &robots {
        table(r);
    }
    let mut sweeps = Vec::new();
    for r in &robots {
        sweeps.push((r.title.to_string(), model_error(r)));
    }
    figure(
        "model_error",
        "controller model's masses / true masses",
        "RMS tracking error, last half (rad)",
        &sweeps,
        true,
    )?;
    for r in &robots {
        figure(
            &format!("{}_tracking", r.name),
            "t (s)",
            "|nominal q - realised q| (rad)",
            &[(
                format!("{}: tracking error, no noise, 1 ms", r.title),
                tracking(r),
            )],
            false,
        )?;
    }
    Ok(())
}
