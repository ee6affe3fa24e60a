//! The axis ticks of a stability map: at the grid's values when they fit,
//! at round numbers within an evenly spaced grid otherwise ([`axis_ticks`]).

use super::scale::number;

/// An axis value as a tick label: a long number (`0.212121212121` of a
/// range of 100 values) rounded to 3 significant digits, so labels do not
/// overlap; anything else as it is.
pub(super) fn short(text: &str) -> String {
    match text.parse::<f64>() {
        Ok(v) if text.len() > 6 && v != 0.0 => number(v),
        _ => text.to_string(),
    }
}

/// The step of round ticks (1, 2 or 5 times a power of ten) that puts at
/// most `max` ticks within a span.
fn round_step(span: f64, max: usize) -> f64 {
    let raw = span / (max.max(2) - 1) as f64;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| ((span / s).floor() as usize) < max)
        .unwrap_or(10.0 * p)
}

/// The ticks of an axis of grid `values` (in grid order), as `(position,
/// label)` where position `i` is the `i`-th value's cell: every value when
/// there are at most `max`; otherwise round numbers (1, 2, 5 times a power
/// of ten) placed between the cells of an evenly spaced numeric grid, or
/// every k-th value of any other grid.
pub fn axis_ticks(values: &[String], max: usize) -> Vec<(f64, String)> {
    let n = values.len();
    if n <= max {
        return values
            .iter()
            .enumerate()
            .map(|(i, v)| (i as f64, short(v)))
            .collect();
    }
    let nums: Option<Vec<f64>> = values.iter().map(|v| v.parse().ok()).collect();
    if let Some(v) = nums {
        let (v0, d) = (v[0], (v[n - 1] - v[0]) / (n - 1) as f64);
        let even = d != 0.0
            && v.iter()
                .enumerate()
                .all(|(i, x)| (x - (v0 + i as f64 * d)).abs() <= 1e-6 * d.abs());
        if even {
            let (a, b) = (v0.min(v[n - 1]), v0.max(v[n - 1]));
            let step = round_step(b - a, max);
            let first = (a / step - 1e-9).ceil() as i64;
            let last = (b / step + 1e-9).floor() as i64;
            let ticks: Vec<(f64, String)> = (first..=last)
                .map(|k| {
                    let x = k as f64 * step;
                    ((x - v0) / d, number(x))
                })
                .collect();
            if ticks.len() >= 2 {
                return ticks;
            }
        }
    }
    let every = n.div_ceil(max);
    (0..n)
        .step_by(every)
        .map(|i| (i as f64, short(&values[i])))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(start: f64, stop: f64, count: usize) -> Vec<String> {
        (0..count)
            .map(|i| {
                let v = start + (stop - start) * i as f64 / (count - 1) as f64;
                crate::sweep::format_number(v)
            })
            .collect()
    }

    #[test]
    fn a_small_grid_gets_a_tick_at_every_value() {
        let v: Vec<String> = ["-1.0", "0.1", "7.0"].map(String::from).to_vec();
        assert_eq!(
            axis_ticks(&v, 14),
            [
                (0.0, "-1.0".into()),
                (1.0, "0.1".into()),
                (2.0, "7.0".into())
            ]
        );
    }

    #[test]
    fn a_long_even_grid_gets_round_numbers_at_their_place() {
        // -1..9 in 100 values: ticks every 1 from -1 to 9, 11 of them
        let t = axis_ticks(&grid(-1.0, 9.0, 100), 14);
        let labels: Vec<&str> = t.iter().map(|(_, l)| l.as_str()).collect();
        assert_eq!(
            labels,
            ["-1", "0", "1", "2", "3", "4", "5", "6", "7", "8", "9"]
        );
        // 0 lies a tenth of the way: index 9.9 of 0..99
        assert!((t[1].0 - 9.9).abs() < 1e-9, "{t:?}");
        assert!((t[10].0 - 99.0).abs() < 1e-9);
        // 0.01..1.0 in 100 values: 0.1, 0.2, ... 1 (0.01 is no multiple of 0.1)
        let t = axis_ticks(&grid(0.01, 1.0, 100), 14);
        let labels: Vec<&str> = t.iter().map(|(_, l)| l.as_str()).collect();
        assert_eq!(
            labels,
            [
                "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "1"
            ]
        );
        assert!((t[0].0 - 9.0).abs() < 1e-9, "{t:?}");
    }

    #[test]
    fn an_uneven_long_grid_gets_every_kth_value() {
        let v: Vec<String> = (0..30).map(|i| format!("{}", i * i)).collect();
        let t = axis_ticks(&v, 14);
        assert_eq!(t.len(), 10);
        assert_eq!(t[1], (3.0, "9".into()));
    }
}
