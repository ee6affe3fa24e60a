//! Stability maps: a heat map of one metric of a [`SweepTable`] over two of
//! its axes, on a colour scale of [`ScaleKind`] (by default by percentile
//! rank), with runs that stopped (run-time
//! fault) or were invalid marked by a cross; ticks at grid values or round
//! numbers ([`axis_ticks`]), the metric's name and unit in the title
//! ([`map_title`]) and on the colour bar.

use super::metrics::metric_label;
use super::row::Status;
use super::scale::{ColourScale, LogScaleError, ScaleKind};
use super::table::SweepTable;
use super::ticks::axis_ticks;
use crate::plot::{FONT, Format, PlotError, encode_png, ensure_font};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// What to map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    /// The axis along x (a column of the table).
    pub x: String,
    /// The axis along y.
    pub y: String,
    /// The metric coloured (a column, e.g. `rms_error`).
    pub metric: String,
    /// What is mapped (the graph's name, a figure's number); the title adds
    /// the metric's name and unit ([`map_title`]).
    pub title: String,
    /// The metric's unit when the caller knows it (`m`); `None`: the
    /// generic one of [`metric_label`] (`m or rad`).
    pub unit: Option<String>,
    /// The colour scale.
    pub scale: ScaleKind,
    /// Size in pixels.
    pub size: (u32, u32),
}

/// The most ticks on an axis of the map.
const MAX_TICKS: usize = 14;

/// The metric as `name (unit)`: `rms_error (m or rad)`.
fn metric_with_unit(spec: &MapSpec) -> String {
    let generic = metric_label(&spec.metric).map_or("", |(_, u)| u);
    let unit = spec.unit.as_deref().unwrap_or(generic);
    if unit.is_empty() {
        spec.metric.clone()
    } else {
        format!("{} ({unit})", spec.metric)
    }
}

/// The title of a map: `Fig. 13: RMS tracking error, rms_error (m)`.
pub fn map_title(spec: &MapSpec) -> String {
    match metric_label(&spec.metric) {
        Some((what, _)) => format!("{}: {what}, {}", spec.title, metric_with_unit(spec)),
        None => format!("{}: {}", spec.title, metric_with_unit(spec)),
    }
}

/// A cell: ok with a value (or no value), or not ok.
#[derive(Clone, Copy)]
enum Cell {
    Value(Option<f64>),
    Stopped,
    Invalid,
}

/// The map's data: axis labels and cells `[y][x]`.
struct Data {
    xs: Vec<String>,
    ys: Vec<String>,
    cells: Vec<Vec<Cell>>,
}

fn sorted_distinct(values: impl Iterator<Item = String>) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for s in values {
        if !v.contains(&s) {
            v.push(s);
        }
    }
    if v.iter().all(|s| s.parse::<f64>().is_ok()) {
        v.sort_by(|a, b| {
            a.parse::<f64>()
                .unwrap_or(0.0)
                .total_cmp(&b.parse().unwrap_or(0.0))
        });
    }
    v
}

/// Why a sweep's map is not drawn.
#[derive(Debug, thiserror::Error)]
pub enum MapError {
    /// A table without the `status` column.
    #[error("the table has no `status` column")]
    NoStatus,
    /// A name that is no column of the kind wanted.
    #[error("--map/--metric: `{name}` is not {what}; the choices are: {}", choices.join(", "))]
    NoColumn {
        /// The name given.
        name: String,
        /// `a swept axis` or `a metric`.
        what: &'static str,
        /// The columns of that kind.
        choices: Vec<String>,
    },
    /// The same axis twice, or a column that is no axis.
    #[error("--map {x},{y}: give two different swept axes among: {}", axes.join(", "))]
    Axes {
        /// The first axis given.
        x: String,
        /// The second.
        y: String,
        /// The swept axes.
        axes: Vec<String>,
    },
    /// A column that is no metric.
    #[error("--metric {metric}: not a metric; the choices are: {}", metrics.join(", "))]
    NotAMetric {
        /// The name given.
        metric: String,
        /// The metrics.
        metrics: Vec<String>,
    },
    /// A third axis with several values.
    #[error(
        "--map {x},{y}: axis `{axis}` has several values; a map needs every other axis fixed (sweep it with one value)"
    )]
    NotFixed {
        /// The first axis of the map.
        x: String,
        /// The second.
        y: String,
        /// The axis with several values.
        axis: String,
    },
    /// `--scale log` for values that are not all positive.
    #[error("{0}")]
    Scale(#[from] LogScaleError),
    /// The font or the PNG encoder failed.
    #[error("{0}")]
    Plot(#[from] PlotError),
    /// Drawing or writing a file failed.
    #[error("cannot draw `{}`: {message}", path.display())]
    Draw {
        /// The file.
        path: PathBuf,
        /// The backend's or the system's error.
        message: String,
    },
}

fn data(table: &SweepTable, spec: &MapSpec) -> Result<Data, MapError> {
    let status = table.column("status").ok_or(MapError::NoStatus)?;
    let axes: Vec<&str> = table.header[1..status].iter().map(String::as_str).collect();
    let owned = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let col = |name: &str, what: &'static str, options: &[&str]| {
        table.column(name).ok_or_else(|| MapError::NoColumn {
            name: name.to_string(),
            what,
            choices: owned(options),
        })
    };
    let metrics: Vec<&str> = table.header[status + 4..]
        .iter()
        .map(String::as_str)
        .collect();
    let (xc, yc) = (
        col(&spec.x, "a swept axis", &axes)?,
        col(&spec.y, "a swept axis", &axes)?,
    );
    if xc == yc || xc >= status || yc >= status {
        return Err(MapError::Axes {
            x: spec.x.clone(),
            y: spec.y.clone(),
            axes: owned(&axes),
        });
    }
    let mc = col(&spec.metric, "a metric", &metrics)?;
    if mc <= status + 3 {
        return Err(MapError::NotAMetric {
            metric: spec.metric.clone(),
            metrics: owned(&metrics),
        });
    }
    for (k, a) in axes.iter().enumerate() {
        let c = k + 1;
        if c != xc && c != yc && sorted_distinct(table.rows.iter().map(|r| r[c].clone())).len() > 1
        {
            return Err(MapError::NotFixed {
                x: spec.x.clone(),
                y: spec.y.clone(),
                axis: a.to_string(),
            });
        }
    }
    let xs = sorted_distinct(table.rows.iter().map(|r| r[xc].clone()));
    let ys = sorted_distinct(table.rows.iter().map(|r| r[yc].clone()));
    let mut cells = vec![vec![Cell::Value(None); xs.len()]; ys.len()];
    for r in &table.rows {
        let (Some(i), Some(j)) = (
            xs.iter().position(|v| *v == r[xc]),
            ys.iter().position(|v| *v == r[yc]),
        ) else {
            continue;
        };
        cells[j][i] = match Status::parse(&r[status]) {
            Some(Status::Ok) => Cell::Value(r[mc].parse().ok()),
            Some(Status::Stopped) => Cell::Stopped,
            Some(Status::Invalid) | None => Cell::Invalid,
        };
    }
    Ok(Data { xs, ys, cells })
}

/// Colour of `f` in 0..=1 on a viridis-like scale.
fn colour(f: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let f = f.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (f.floor() as usize).min(STOPS.len() - 2);
    let u = f - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * u).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

const STOPPED: RGBColor = RGBColor(215, 215, 215);
const INVALID: RGBColor = RGBColor(120, 120, 120);
const EMPTY: RGBColor = RGBColor(255, 255, 255);

/// The colour of a cell on `scale`; the greys of stopped and invalid runs.
fn fill(c: &Cell, scale: &ColourScale) -> RGBColor {
    match c {
        Cell::Value(Some(v)) if v.is_finite() => colour(scale.frac(*v)),
        Cell::Value(_) => EMPTY,
        Cell::Stopped => STOPPED,
        Cell::Invalid => INVALID,
    }
}

/// The finite values of the map's cells that ran.
fn values(d: &Data) -> Vec<f64> {
    d.cells
        .iter()
        .flatten()
        .filter_map(|c| match c {
            Cell::Value(Some(v)) if v.is_finite() => Some(*v),
            _ => None,
        })
        .collect()
}

/// A linear axis `lo..hi` whose ticks are exactly `keys`.
struct Keyed {
    range: std::ops::Range<f64>,
    keys: Vec<f64>,
}

impl Keyed {
    fn new(range: std::ops::Range<f64>, ticks: &[(f64, String)]) -> Self {
        let keys = ticks.iter().map(|(p, _)| *p).collect();
        Keyed { range, keys }
    }
}

impl Ranged for Keyed {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;
    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let f = (v - self.range.start) / (self.range.end - self.range.start);
        limit.0 + (f * (limit.1 - limit.0) as f64).round() as i32
    }
    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.keys.clone()
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.range.clone()
    }
}

/// The label of the tick at `v`, if any.
fn tick_label(ticks: &[(f64, String)], v: f64) -> String {
    ticks
        .iter()
        .find(|(p, _)| (p - v).abs() < 1e-9)
        .map(|(_, l)| l.clone())
        .unwrap_or_default()
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &Data,
    spec: &MapSpec,
    scale: &ColourScale,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let width = spec.size.0;
    let (main, bar) = root.split_horizontally(width.saturating_sub(170));
    let (nx, ny) = (d.xs.len() as f64, d.ys.len() as f64);
    let (xt, yt) = (axis_ticks(&d.xs, MAX_TICKS), axis_ticks(&d.ys, MAX_TICKS));
    let mut chart = ChartBuilder::on(&main)
        .caption(map_title(spec), (FONT, 17))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(
            Keyed::new(-0.5..nx - 0.5, &xt),
            Keyed::new(-0.5..ny - 0.5, &yt),
        )?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(xt.len())
        .y_labels(yt.len())
        .x_label_formatter(&|v| tick_label(&xt, *v))
        .y_label_formatter(&|v| tick_label(&yt, *v))
        .x_desc(spec.x.as_str())
        .y_desc(spec.y.as_str())
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .draw()?;
    for (j, row) in d.cells.iter().enumerate() {
        for (i, c) in row.iter().enumerate() {
            let (x, y) = (i as f64, j as f64);
            let fill = fill(c, scale);
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                fill.filled(),
            )))?;
            if matches!(c, Cell::Stopped | Cell::Invalid) {
                let s = 0.3;
                let style = BLACK.stroke_width(2);
                chart.draw_series([
                    PathElement::new(vec![(x - s, y - s), (x + s, y + s)], style),
                    PathElement::new(vec![(x - s, y + s), (x + s, y - s)], style),
                ])?;
            }
        }
    }
    // colour bar with the metric's scale, and the legend of the crosses
    let (bar, legend) = bar.split_vertically(spec.size.1.saturating_sub(110));
    let ticks = scale.ticks();
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(45)
        .margin_bottom(10)
        .margin_right(10)
        .y_label_area_size(90)
        .build_cartesian_2d(0.0..1.0, Keyed::new(0.0..1.0, &ticks))?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(ticks.len())
        .y_label_formatter(&|f: &f64| tick_label(&ticks, *f))
        .y_desc(format!("{}, {} scale", metric_with_unit(spec), spec.scale))
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .draw()?;
    let steps = 100;
    cb.draw_series((0..steps).map(|k| {
        let (a, b) = (k as f64 / steps as f64, (k + 1) as f64 / steps as f64);
        Rectangle::new([(0.0, a), (1.0, b)], colour((a + b) / 2.0).filled())
    }))?;
    let text = TextStyle::from((FONT, 13).into_font());
    let items = [
        (STOPPED, "stopped (fault)"),
        (INVALID, "invalid"),
        (EMPTY, "no value"),
    ];
    for (k, (c, name)) in items.iter().enumerate() {
        let y = 10 + 28 * k as i32;
        legend.draw(&Rectangle::new([(8, y), (26, y + 18)], c.filled()))?;
        legend.draw(&Rectangle::new(
            [(8, y), (26, y + 18)],
            BLACK.stroke_width(1),
        ))?;
        if k < 2 {
            legend.draw(&PathElement::new(vec![(11, y + 3), (23, y + 15)], BLACK))?;
            legend.draw(&PathElement::new(vec![(11, y + 15), (23, y + 3)], BLACK))?;
        }
        legend.draw(&Text::new(name.to_string(), (32, y + 2), text.clone()))?;
    }
    root.present()
}

/// Renders the map of `table` as `dir/<file>.<ext>` in each format.
pub fn render_map(
    table: &SweepTable,
    spec: &MapSpec,
    dir: &Path,
    file: &str,
    formats: &[Format],
) -> Result<Vec<PathBuf>, MapError> {
    ensure_font()?;
    let d = data(table, spec)?;
    let scale = ColourScale::new(spec.scale, &values(&d), &spec.metric)?;
    let mut written = Vec::new();
    for &f in formats {
        let path = dir.join(format!("{file}.{}", f.extension()));
        let err = |message: String| MapError::Draw {
            path: path.clone(),
            message,
        };
        match f {
            Format::Png => {
                let (w, h) = spec.size;
                let mut buf = vec![0u8; w as usize * h as usize * 3];
                {
                    let root =
                        crate::plot::Bitmap::with_buffer(&mut buf, spec.size).into_drawing_area();
                    draw(&root, &d, spec, &scale).map_err(|e| err(e.to_string()))?;
                }
                let bytes = encode_png(&buf, spec.size).map_err(PlotError::from)?;
                crate::engine::write_atomically(&path, &bytes).map_err(|e| err(e.to_string()))?;
            }
            Format::Svg => {
                // in memory first, then a temporary file and a rename
                let mut text = String::new();
                {
                    let root = SVGBackend::with_string(&mut text, spec.size).into_drawing_area();
                    draw(&root, &d, spec, &scale).map_err(|e| err(e.to_string()))?;
                }
                crate::engine::write_atomically(&path, text.as_bytes())
                    .map_err(|e| err(e.to_string()))?;
            }
        }
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(metric: &str, unit: Option<&str>) -> MapSpec {
        MapSpec {
            x: "desired.a".into(),
            y: "deformation.lambda_a".into(),
            metric: metric.into(),
            title: "Fig. 13".into(),
            unit: unit.map(String::from),
            scale: ScaleKind::Percentile,
            size: (800, 560),
        }
    }

    #[test]
    fn a_cell_is_coloured_on_the_chosen_scale() {
        // an unstable run (1.0) over stable ones (1e-3..2e-3)
        let mut v: Vec<f64> = (0..=20).map(|k| 1e-3 + k as f64 * 5e-5).collect();
        v.push(1.0);
        let (top, bottom) = (colour(1.0), colour(0.0));
        let p = ColourScale::new(ScaleKind::Percentile, &v, "rms_error").unwrap();
        let l = ColourScale::new(ScaleKind::Linear, &v, "rms_error").unwrap();
        let g = ColourScale::new(ScaleKind::Log, &v, "rms_error").unwrap();
        let mid = Cell::Value(Some(1.5e-3));
        assert_eq!(fill(&Cell::Value(Some(1.0)), &p), top);
        // linear: the stable runs all get (nearly) the first colour
        assert_eq!(fill(&mid, &l), bottom);
        // percentile and log: a stable run in the middle is visibly apart
        assert_ne!(fill(&mid, &p), bottom);
        assert_ne!(fill(&mid, &g), bottom);
        assert_eq!(fill(&mid, &p), colour(p.frac(1.5e-3)));
        assert_eq!(fill(&Cell::Stopped, &p), STOPPED);
        assert_eq!(fill(&Cell::Invalid, &p), INVALID);
        assert_eq!(fill(&Cell::Value(None), &p), EMPTY);
    }

    #[test]
    fn the_title_names_the_metric_and_its_unit() {
        assert_eq!(
            map_title(&spec("rms_error", Some("m"))),
            "Fig. 13: RMS tracking error, rms_error (m)"
        );
        assert_eq!(
            map_title(&spec("max_force", None)),
            "Fig. 13: max |force|, max_force (N or N m)"
        );
        assert_eq!(
            metric_with_unit(&spec("final_angle", None)),
            "final_angle (rad)"
        );
    }
}
