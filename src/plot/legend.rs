//! A panel's legend, drawn in a band between the title and the plotting
//! area, right-aligned with the plot: outside the data, so that it never
//! covers a curve (inside the plot, plotters' legend box hid the curves of
//! the tracking panels where they end high). Entries that do not fit on
//! one row wrap to the next.

use super::font::FONT;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// A rectangle `(x0, y0, x1, y1)` in pixels.
pub(crate) type Rect = (i32, i32, i32, i32);

/// Length of an entry's line sample (px).
const SAMPLE: i32 = 22;
/// Space between a sample and its label (px).
const TEXT_GAP: i32 = 6;
/// Space between entries (px).
const ENTRY_GAP: i32 = 18;
/// Height of a row of entries (px).
const ROW: i32 = 18;
/// Font size of the labels.
pub(crate) const SIZE: u32 = 14;

/// An entry's width (px) given its label's.
fn entry_width(label: i32) -> i32 {
    SAMPLE + TEXT_GAP + label
}

/// The entries of each row, in order, for label widths `labels` (px) and
/// `available` px: as many per row as fit (at least one).
pub(crate) fn rows(labels: &[i32], available: i32) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = 0;
    for (i, &w) in labels.iter().enumerate() {
        let need = entry_width(w);
        match rows.last_mut() {
            Some(row) if used + ENTRY_GAP + need <= available => {
                row.push(i);
                used += ENTRY_GAP + need;
            }
            _ => {
                rows.push(vec![i]);
                used = need;
            }
        }
    }
    rows
}

/// The height of the band for `rows` rows (0 without entries).
pub(crate) fn band_height(rows: usize) -> u32 {
    if rows == 0 {
        0
    } else {
        (rows as i32 * ROW + 4) as u32
    }
}

/// Draws `entries` (label, colour, label width) in `rows` onto `band`,
/// each row right-aligned at `right` (px, in the band's coordinates).
/// Returns each entry's rectangle `(x0, y0, x1, y1)` in the band.
pub(crate) fn draw<DB: DrawingBackend>(
    band: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor, i32)],
    rows: &[Vec<usize>],
    right: i32,
) -> Result<Vec<Rect>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut boxes = Vec::new();
    let style = TextStyle::from((FONT, SIZE).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (r, row) in rows.iter().enumerate() {
        let total: i32 = row.iter().map(|&i| entry_width(entries[i].2)).sum::<i32>()
            + ENTRY_GAP * (row.len() as i32 - 1);
        let mut x = right - total;
        let y = r as i32 * ROW + ROW / 2 + 2;
        for &i in row {
            let (label, colour, w) = &entries[i];
            band.draw(&PathElement::new(
                vec![(x, y), (x + SAMPLE, y)],
                colour.stroke_width(2),
            ))?;
            band.draw(&Text::new(
                label.clone(),
                (x + SAMPLE + TEXT_GAP, y),
                &style,
            ))?;
            let x1 = x + entry_width(*w);
            boxes.push((x, y - ROW / 2, x1, y + ROW / 2));
            x = x1 + ENTRY_GAP;
        }
    }
    Ok(boxes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_fill_rows_in_order_and_wrap() {
        // 28 + 50 = 78 px per entry, 18 px between entries
        assert_eq!(rows(&[50, 50], 200), vec![vec![0, 1]]);
        assert_eq!(rows(&[50, 50, 50], 200), vec![vec![0, 1], vec![2]]);
        assert_eq!(rows(&[500, 10], 200), vec![vec![0], vec![1]]);
        assert!(rows(&[], 200).is_empty());
        assert_eq!(band_height(0), 0);
        assert_eq!(band_height(2), 40);
    }

    /// A panel of `n` sines (each reaching the top of the range at the end
    /// of the run, where plotters' legend box used to sit) of `size`.
    fn layout(n: usize, size: (u32, u32)) -> super::super::draw::Layout {
        use crate::blocks::Sine;
        use crate::engine::Graph;
        let mut g = Graph::new("legend", 0.01, 1.0);
        g.add(
            "s",
            Sine::new(vec![1.0; n], vec![std::f64::consts::FRAC_PI_2; n]),
        );
        let mut sim = g.build().unwrap();
        sim.run().unwrap();
        let spec = crate::plot::PlotSpec {
            file: "legend".into(),
            title: "Legend".into(),
            signals: (0..n).map(|i| format!("s.q[{i}]")).collect(),
            labels: (0..n).map(|i| format!("a long label number {i}")).collect(),
            window: None,
            x_label: "t (s)".into(),
            y_label: "q".into(),
            y_range: None,
            size: Some(size),
        };
        let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
        let root = crate::plot::Bitmap::with_buffer(&mut buf, size).into_drawing_area();
        super::super::draw::draw_layout(&root, &spec, sim.log(), None).unwrap()
    }

    #[test]
    fn the_legend_is_above_the_plot_inside_the_panel() {
        for (n, size) in [(1, (800, 500)), (3, (800, 500)), (6, (500, 400))] {
            let l = layout(n, size);
            assert_eq!(l.legend.len(), n);
            let (px0, py0, px1, _) = l.plot;
            for &(x0, y0, x1, y1) in &l.legend {
                assert!(
                    y1 <= py0,
                    "{n} entries: {:?} reaches into the plot {:?}",
                    (x0, y0, x1, y1),
                    l.plot
                );
                assert!(y0 > 20 && x0 >= 0 && x1 <= size.0 as i32, "{l:?}");
                assert!(
                    x1 <= px1 && x0 >= px0 - super::super::draw::Y_LABELS as i32,
                    "{l:?}"
                );
            }
        }
        // six long labels do not fit on one row of 500 px: they wrap
        let l = layout(6, (500, 400));
        let tops: std::collections::BTreeSet<i32> = l.legend.iter().map(|b| b.1).collect();
        assert!(tops.len() > 1, "{l:?}");
    }
}
