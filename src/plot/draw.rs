//! Drawing a [`PlotSpec`] panel from a [`SignalLog`]: onto any plotters
//! backend, into PNG/SVG files, or into an RGB buffer.

use super::error::PlotError;
use super::font::{FONT, ensure_font};
use super::spec::PlotSpec;
use crate::engine::SignalLog;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// An output file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// A PNG bitmap.
    Png,
    /// An SVG drawing.
    Svg,
}

impl Format {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

/// Line colours, in order (colour-blind friendly, after Okabe and Ito).
pub(crate) const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
];

/// One line ready to draw.
struct Series {
    label: String,
    points: Vec<(f64, f64)>,
}

/// The lines of `spec` from `log`, restricted to the window and reduced to
/// at most about `2 * width` points (minimum and maximum of each pixel
/// column, so that the envelope of fast fluctuations is kept).
fn series(spec: &PlotSpec, log: &SignalLog) -> Result<(Vec<Series>, (f64, f64)), PlotError> {
    let lines = spec.lines(log.columns())?;
    let t = log.time();
    let (t0, t1) = match spec.window {
        Some(w) => w,
        None => match (t.first(), t.last()) {
            (Some(&a), Some(&b)) if b > a => (a, b),
            (Some(&a), _) => (a, a + 1.0),
            _ => (0.0, 1.0),
        },
    };
    let keep: Vec<usize> = (0..t.len())
        .filter(|&r| t[r] >= t0 - 1e-12 && t[r] <= t1 + 1e-12)
        .collect();
    let buckets = 2 * spec.size().0 as usize;
    let out = lines
        .into_iter()
        .map(|l| {
            let points: Vec<(f64, f64)> = keep
                .iter()
                .map(|&r| (t[r], log.row(r)[l.column + 1]))
                .collect();
            Series {
                label: l.label,
                points: decimate(points, buckets),
            }
        })
        .collect();
    Ok((out, (t0, t1)))
}

/// Keeps the first, the minimum and the maximum (in time order) and the
/// last point of each of `buckets` consecutive runs of points.
fn decimate(points: Vec<(f64, f64)>, buckets: usize) -> Vec<(f64, f64)> {
    if buckets == 0 || points.len() <= 2 * buckets {
        return points;
    }
    let per = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(4 * buckets);
    for chunk in points.chunks(per) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let mut idx = vec![0, lo, hi, chunk.len() - 1];
        idx.sort_unstable();
        idx.dedup();
        out.extend(idx.into_iter().map(|i| chunk[i]));
    }
    out
}

/// The vertical range: `y_range`, or the data's range with a margin.
fn y_range(spec: &PlotSpec, series: &[Series]) -> (f64, f64) {
    if let Some(r) = spec.y_range {
        return r;
    }
    let values = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite());
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        0.05 * span
    } else {
        0.05 * lo.abs().max(1e-3)
    };
    (lo - pad, hi + pad)
}

/// Where [`draw`] put the plotting area and the legend entries, in pixels
/// of the drawing area.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    /// The plotting area: `(x0, y0, x1, y1)`.
    pub plot: super::legend::Rect,
    /// Each legend entry's rectangle `(x0, y0, x1, y1)`.
    pub legend: Vec<super::legend::Rect>,
}

/// Space around the chart (px).
const MARGIN: u32 = 12;
/// Width of the y tick labels and description (px).
pub(crate) const Y_LABELS: u32 = 75;

/// Draws the panel onto `root`; `subtitle` (if any) is appended to the
/// title. The legend sits in a band between the title and the plot.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    spec: &PlotSpec,
    log: &SignalLog,
    subtitle: Option<&str>,
) -> Result<(), PlotError> {
    draw_layout(root, spec, log, subtitle).map(|_| ())
}

/// [`draw`], returning where the plot and the legend went.
pub(crate) fn draw_layout<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    spec: &PlotSpec,
    log: &SignalLog,
    subtitle: Option<&str>,
) -> Result<Layout, PlotError> {
    ensure_font()?;
    let (series, (t0, t1)) = series(spec, log)?;
    let (y0, y1) = y_range(spec, &series);
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| PlotError::Draw {
        plot: spec.file.clone(),
        message: e.to_string(),
    };
    root.fill(&WHITE).map_err(err)?;
    let title = match subtitle {
        Some(s) => format!("{} — {s}", spec.title),
        None => spec.title.clone(),
    };
    let (w, _) = root.dim_in_pixel();
    let below_title = root
        .margin(MARGIN, 0, 0, 0)
        .titled(&title, (FONT, 20))
        .map_err(err)?;
    let label_font = TextStyle::from((FONT, super::legend::SIZE).into_font());
    let mut entries = Vec::new();
    for (i, s) in series.iter().enumerate() {
        let (lw, _) = root
            .estimate_text_size(&s.label, &label_font)
            .map_err(err)?;
        entries.push((s.label.clone(), PALETTE[i % PALETTE.len()], lw as i32));
    }
    let right = w as i32 - MARGIN as i32;
    let available = right - (MARGIN + Y_LABELS) as i32;
    let widths: Vec<i32> = entries.iter().map(|e| e.2).collect();
    let rows = super::legend::rows(&widths, available);
    let (band, body) = below_title.split_vertically(super::legend::band_height(rows.len()));
    let legend = super::legend::draw(&band, &entries, &rows, right).map_err(err)?;
    let mut chart = ChartBuilder::on(&body)
        .margin(MARGIN)
        .margin_top(4)
        .x_label_area_size(45)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(t0..t1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(spec.x_label.as_str())
        .y_desc(spec.y_label.as_str())
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    for (i, s) in series.into_iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        // clip to the vertical range so that a fixed y_range zooms in
        let pts = s.points.into_iter().map(|(x, y)| (x, y.clamp(y0, y1)));
        chart
            .draw_series(LineSeries::new(pts, colour.stroke_width(1)))
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    // the band's and the plot's pixels, in the root's coordinates
    let (bx, by) = (band.get_base_pixel().0, band.get_base_pixel().1);
    let (rx, ry) = root.get_base_pixel();
    let (px, py) = chart.plotting_area().get_pixel_range();
    Ok(Layout {
        plot: (px.start - rx, py.start - ry, px.end - rx, py.end - ry),
        legend: legend
            .into_iter()
            .map(|(x0, y0, x1, y1)| (x0 + bx - rx, y0 + by - ry, x1 + bx - rx, y1 + by - ry))
            .collect(),
    })
}

/// Writes panel `spec` as `dir/<file>.<ext>` for each format; returns the
/// paths written.
pub fn write_panel(
    spec: &PlotSpec,
    log: &SignalLog,
    dir: &Path,
    formats: &[Format],
    subtitle: Option<&str>,
) -> Result<Vec<PathBuf>, PlotError> {
    let mut written = Vec::new();
    let size = spec.size();
    for &f in formats {
        let path = dir.join(format!("{}.{}", spec.file, f.extension()));
        match f {
            Format::Png => {
                let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
                {
                    let root = super::Bitmap::with_buffer(&mut buf, size).into_drawing_area();
                    draw(&root, spec, log, subtitle)?;
                }
                let bytes = super::png::encode(&buf, size)?;
                crate::engine::write_atomically(&path, &bytes).map_err(|source| {
                    PlotError::Write {
                        path: path.clone(),
                        source,
                    }
                })?;
            }
            Format::Svg => {
                // drawn into memory, then written through a temporary file
                // and a rename, as the PNG: never a torn file under its name
                let mut text = String::new();
                {
                    let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
                    draw(&root, spec, log, subtitle)?;
                }
                crate::engine::write_atomically(&path, text.as_bytes()).map_err(|source| {
                    PlotError::Write {
                        path: path.clone(),
                        source,
                    }
                })?;
            }
        }
        written.push(path);
    }
    Ok(written)
}

/// Checks every panel's signals first, then writes them all.
pub fn write_panels(
    specs: &[PlotSpec],
    log: &SignalLog,
    dir: &Path,
    formats: &[Format],
    subtitle: Option<&str>,
) -> Result<Vec<PathBuf>, PlotError> {
    for s in specs {
        s.check_signals(log)?;
    }
    let mut written = Vec::new();
    for s in specs {
        written.extend(write_panel(s, log, dir, formats, subtitle)?);
    }
    Ok(written)
}

/// Draws the panel into an RGB buffer (3 bytes per pixel, row by row) of
/// the panel's size.
pub fn draw_rgb(spec: &PlotSpec, log: &SignalLog) -> Result<Vec<u8>, PlotError> {
    let (w, h) = spec.size();
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    {
        let root = super::Bitmap::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw(&root, spec, log, None)?;
    }
    Ok(buf)
}
