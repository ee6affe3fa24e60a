//! [`Squares`]: the sum of squares behind an RMS that never overflows. The
//! recorded signals are finite (the cycle loop stops a run at its first
//! non-finite output, before it is recorded), but a finite value above
//! about 1.3e154 has a square that is not: a diverging run's RMS would be
//! `inf` in `sweep.csv` and in the summary line.

/// A running sum of squares. While the plain sum `x0^2 + x1^2 + ...` is
/// finite, the RMS is computed from it, exactly as a plain sum would give;
/// past that, from the same sum scaled by the largest magnitude (LAPACK's
/// `dlassq`), which is finite for finite values and at most that magnitude.
/// Adds no allocation: it is three numbers and a count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Squares {
    plain: f64,
    scale: f64,
    scaled: f64,
    count: usize,
}

impl Default for Squares {
    fn default() -> Self {
        Squares {
            plain: 0.0,
            scale: 0.0,
            scaled: 1.0,
            count: 0,
        }
    }
}

impl Squares {
    /// Adds `x` (a finite value: the recorded signals are).
    #[inline]
    pub fn add(&mut self, x: f64) {
        self.plain += x * x;
        self.count += 1;
        let a = x.abs();
        if a > self.scale {
            let r = self.scale / a;
            self.scaled = 1.0 + self.scaled * r * r;
            self.scale = a;
        } else if a > 0.0 {
            let r = a / self.scale;
            self.scaled += r * r;
        }
    }

    /// How many values were added.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The RMS of the values added, if any: finite whenever they are.
    pub fn rms(&self) -> Option<f64> {
        if self.count == 0 {
            return None;
        }
        let n = self.count as f64;
        if self.plain.is_finite() {
            return Some((self.plain / n).sqrt());
        }
        if self.scale == 0.0 {
            return Some(0.0);
        }
        Some(self.scale * (self.scaled / n).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rms(values: &[f64]) -> Option<f64> {
        let mut s = Squares::default();
        values.iter().for_each(|&x| s.add(x));
        s.rms()
    }

    #[test]
    fn ordinary_values_give_the_plain_sum_bit_for_bit() {
        let v = [0.1, -0.2, 0.30000000000000004, 1e-9, 7.5];
        let plain = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        assert_eq!(rms(&v), Some(plain));
        assert_eq!(rms(&[]), None);
        assert_eq!(rms(&[0.0, 0.0]), Some(0.0));
    }

    #[test]
    fn values_whose_squares_overflow_give_a_finite_rms() {
        // the plain sum of squares is inf from the second value on
        let v = [1e100, 1e200, 1e300];
        assert!(v.iter().map(|x| x * x).sum::<f64>().is_infinite());
        let r = rms(&v).unwrap();
        assert!(r.is_finite());
        let expected = 1e300 / 3f64.sqrt();
        assert!(
            (r - expected).abs() <= 1e-15 * expected,
            "{r} vs {expected}"
        );
        // the largest finite value, many times: exactly itself
        assert_eq!(rms(&[f64::MAX; 1000]), Some(f64::MAX));
        assert_eq!(rms(&[-f64::MAX, f64::MAX]), Some(f64::MAX));
    }
}
