//! Small dense linear algebra on preallocated buffers.
//!
//! The blocks solve a few small systems per cycle (the plant's `M qdd = B u -
//! h`, the inverse dynamics' mixed system of SPEC §4.6). The routines here
//! work in place on buffers allocated once in `prepare`, so that a cycle does
//! not allocate.

use nalgebra::DMatrix;
use std::fmt;

/// Relative pivot tolerance of [`solve_in_place`]: a pivot whose absolute
/// value is below `PIVOT_TOLERANCE` times the largest absolute entry of the
/// matrix (as given) makes the system singular.
pub const PIVOT_TOLERANCE: f64 = 1e-12;

/// A linear system found singular (or not finite) by [`solve_in_place`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singular {
    /// Index (0-based column of the elimination) of the pivot that failed.
    pub pivot: usize,
    /// The absolute value of the best pivot found in that column (after the
    /// earlier elimination steps); `NaN` (and `pivot` 0) if the matrix has
    /// non-finite entries.
    pub value: f64,
    /// The threshold it fell below: `PIVOT_TOLERANCE` times the largest
    /// absolute entry of the matrix (`NaN` for a non-finite matrix).
    pub threshold: f64,
}

impl fmt::Display for Singular {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.value.is_nan() {
            return f.write_str("matrix has a non-finite entry");
        }
        write!(
            f,
            "singular matrix: pivot {} is {:e}, below {:e} (1e-12 times the largest entry)",
            self.pivot, self.value, self.threshold
        )
    }
}

impl std::error::Error for Singular {}

/// Solves `a x = b` by Gaussian elimination with partial pivoting, in place:
/// on success `b` holds `x` and `a` is overwritten (by its row-permuted upper
/// triangular factor). Does not allocate.
///
/// The system is singular when, in some column, the largest remaining pivot
/// has an absolute value below [`PIVOT_TOLERANCE`]` * max_ij |a_ij|` (the
/// largest entry of `a` as given); a zero matrix is singular at pivot 0, and
/// so is a matrix with a `NaN` or infinite entry (checked first). On an error
/// `a` and `b` are left partly eliminated.
///
/// # Panics
///
/// If `a` is not square or `b.len()` is not its dimension.
pub fn solve_in_place(a: &mut DMatrix<f64>, b: &mut [f64]) -> Result<(), Singular> {
    let n = a.nrows();
    assert_eq!(a.ncols(), n, "solve_in_place: the matrix must be square");
    assert_eq!(
        b.len(),
        n,
        "solve_in_place: right-hand side of wrong length"
    );
    if a.iter().any(|x| !x.is_finite()) {
        return Err(Singular {
            pivot: 0,
            value: f64::NAN,
            threshold: f64::NAN,
        });
    }
    let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let threshold = PIVOT_TOLERANCE * scale;
    for col in 0..n {
        // partial pivoting: the largest entry on or below the diagonal
        let mut best = col;
        let mut best_abs = a[(col, col)].abs();
        for r in col + 1..n {
            let v = a[(r, col)].abs();
            if v > best_abs {
                best = r;
                best_abs = v;
            }
        }
        // `== 0` catches the zero matrix (threshold 0)
        if best_abs < threshold || best_abs == 0.0 {
            return Err(Singular {
                pivot: col,
                value: best_abs,
                threshold,
            });
        }
        if best != col {
            a.swap_rows(best, col);
            b.swap(best, col);
        }
        let p = a[(col, col)];
        for r in col + 1..n {
            let f = a[(r, col)] / p;
            if f != 0.0 {
                a[(r, col)] = 0.0;
                for c in col + 1..n {
                    a[(r, c)] -= f * a[(col, c)];
                }
                b[r] -= f * b[col];
            }
        }
    }
    // back substitution
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= a[(r, c)] * b[c];
        }
        b[r] = s / a[(r, r)];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn residual(a: &DMatrix<f64>, x: &[f64], b: &[f64]) -> f64 {
        (0..a.nrows())
            .map(|r| {
                let ax: f64 = (0..a.ncols()).map(|c| a[(r, c)] * x[c]).sum();
                (ax - b[r]).abs()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn solves_a_3x3_system_exactly() {
        // x = [1, -2, 3]
        let a = DMatrix::from_row_slice(3, 3, &[2.0, 1.0, -1.0, -3.0, -1.0, 2.0, -2.0, 1.0, 2.0]);
        let x = [1.0, -2.0, 3.0];
        let mut b: Vec<f64> = (0..3)
            .map(|r| (0..3).map(|c| a[(r, c)] * x[c]).sum())
            .collect();
        let mut work = a.clone();
        solve_in_place(&mut work, &mut b).unwrap();
        for (got, want) in b.iter().zip(x) {
            assert!((got - want).abs() < 1e-14, "{got} vs {want}");
        }
    }

    #[test]
    fn needs_pivoting_for_a_zero_diagonal() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]);
        let mut b = [3.0, 4.0];
        solve_in_place(&mut a.clone(), &mut b).unwrap();
        assert_eq!(b, [4.0, 3.0]);
    }

    #[test]
    fn pivoting_keeps_a_tiny_pivot_accurate() {
        // without row exchange the 1e-20 pivot destroys the solution
        let a = DMatrix::from_row_slice(2, 2, &[1e-20, 1.0, 1.0, 1.0]);
        let b0 = [1.0, 2.0];
        let mut b = b0;
        solve_in_place(&mut a.clone(), &mut b).unwrap();
        assert!(residual(&a, &b, &b0) < 1e-14);
        assert!((b[0] - 1.0).abs() < 1e-14 && (b[1] - 1.0).abs() < 1e-14);
    }

    #[test]
    fn larger_random_system_has_small_residual() {
        let n = 7;
        let mut s = 12345_u64;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let a = DMatrix::from_fn(n, n, |_, _| next());
        let b0: Vec<f64> = (0..n).map(|_| next()).collect();
        let mut b = b0.clone();
        solve_in_place(&mut a.clone(), &mut b).unwrap();
        assert!(residual(&a, &b, &b0) < 1e-12);
    }

    #[test]
    fn singular_matrix_is_reported_with_its_pivot() {
        // second row is twice the first
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        let mut b = [1.0, 1.0];
        let e = solve_in_place(&mut a, &mut b).unwrap_err();
        assert_eq!(e.pivot, 1);
        assert!(e.value < e.threshold);
        assert!(e.to_string().starts_with("singular matrix: pivot 1 is"));
    }

    #[test]
    fn relative_tolerance_scales_with_the_matrix() {
        // a well-conditioned but tiny matrix is not singular
        let mut a = DMatrix::from_row_slice(2, 2, &[1e-20, 0.0, 0.0, 2e-20]);
        let mut b = [1e-20, 1e-20];
        solve_in_place(&mut a, &mut b).unwrap();
        assert!((b[0] - 1.0).abs() < 1e-14 && (b[1] - 0.5).abs() < 1e-14);
        // a pivot 1e-13 times the largest entry is singular
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1e-13]);
        assert_eq!(
            solve_in_place(&mut a, &mut [1.0, 1.0]).unwrap_err().pivot,
            1
        );
    }

    #[test]
    fn zero_and_nan_matrices_are_singular() {
        let mut z = DMatrix::zeros(2, 2);
        assert_eq!(
            solve_in_place(&mut z, &mut [1.0, 1.0]).unwrap_err().pivot,
            0
        );
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, f64::NAN, 1.0]);
        let e = solve_in_place(&mut a, &mut [1.0, 1.0]).unwrap_err();
        assert!(e.value.is_nan());
    }
}
