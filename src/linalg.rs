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
    match n {
        1 => via_fixed::<1>(a, b),
        2 => via_fixed::<2>(a, b),
        3 => via_fixed::<3>(a, b),
        4 => via_fixed::<4>(a, b),
        _ => solve_columns(n, a.as_mut_slice(), b),
    }
}

/// The singular error of a matrix with a non-finite entry.
const NOT_FINITE: Singular = Singular {
    pivot: 0,
    value: f64::NAN,
    threshold: f64::NAN,
};

/// [`solve_fixed`] on a row-major stack copy of `a` (`N x N`): `b` holds `x`
/// on success; returns the eliminated copy with the result.
#[inline]
fn solve_copy<const N: usize>(
    a: &DMatrix<f64>,
    b: &mut [f64],
) -> ([[f64; N]; N], Result<(), Singular>) {
    let mut m = [[0.0; N]; N];
    for (c, col) in a.as_slice().chunks_exact(N).enumerate() {
        for (r, v) in col.iter().enumerate() {
            m[r][c] = *v;
        }
    }
    let mut x = [0.0; N];
    x.copy_from_slice(b);
    let res = solve_fixed(&mut m, &mut x);
    b.copy_from_slice(&x);
    (m, res)
}

/// Solves `a x = b` for an `N x N` matrix on stack copies, leaving `a`
/// unchanged: `b` holds `x` on success. The same operations as
/// [`solve_in_place`] (which does this for `N <= 4` and writes the factor
/// back), so the same `x` and the same errors, bit for bit.
///
/// # Panics
///
/// If `a` is not `N x N` or `b.len() != N`.
#[inline]
pub fn solve_stack<const N: usize>(a: &DMatrix<f64>, b: &mut [f64]) -> Result<(), Singular> {
    assert!(
        a.nrows() == N && a.ncols() == N && b.len() == N,
        "solve_stack: wrong dimensions"
    );
    solve_copy::<N>(a, b).1
}

/// [`solve_copy`] with the eliminated copy written back into `a`, so that
/// the result and the overwritten `a` are those of the general
/// elimination, bit for bit.
#[inline]
fn via_fixed<const N: usize>(a: &mut DMatrix<f64>, b: &mut [f64]) -> Result<(), Singular> {
    let (m, res) = solve_copy::<N>(a, b);
    for (c, col) in a.as_mut_slice().chunks_exact_mut(N).enumerate() {
        for (r, v) in col.iter_mut().enumerate() {
            *v = m[r][c];
        }
    }
    res
}

/// The pivot test shared by the eliminations: the largest candidate of
/// column `col` must reach `threshold` (and not be zero).
#[inline]
fn check_pivot(col: usize, best_abs: f64, threshold: f64) -> Result<(), Singular> {
    if best_abs < threshold || best_abs == 0.0 {
        return Err(Singular {
            pivot: col,
            value: best_abs,
            threshold,
        });
    }
    Ok(())
}

/// [`solve_in_place`] for a fixed size `N`, on a row-major matrix
/// (`a[row][column]`) held on the stack: the same elimination, operation
/// for operation, so the same result bit for bit, without bounds checks or
/// loops of unknown length. Does not allocate.
#[inline]
pub fn solve_fixed<const N: usize>(
    a: &mut [[f64; N]; N],
    b: &mut [f64; N],
) -> Result<(), Singular> {
    if a.iter().flatten().any(|x| !x.is_finite()) {
        return Err(NOT_FINITE);
    }
    let scale = a.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
    let threshold = PIVOT_TOLERANCE * scale;
    for col in 0..N {
        let mut best = col;
        let mut best_abs = a[col][col].abs();
        for (r, row) in a.iter().enumerate().skip(col + 1) {
            let v = row[col].abs();
            if v > best_abs {
                best = r;
                best_abs = v;
            }
        }
        check_pivot(col, best_abs, threshold)?;
        if best != col {
            a.swap(best, col);
            b.swap(best, col);
        }
        let pivot_row = a[col];
        let p = pivot_row[col];
        for r in col + 1..N {
            let f = a[r][col] / p;
            if f != 0.0 {
                a[r][col] = 0.0;
                for c in col + 1..N {
                    a[r][c] -= f * pivot_row[c];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for r in (0..N).rev() {
        let mut s = b[r];
        for c in r + 1..N {
            s -= a[r][c] * b[c];
        }
        b[r] = s / a[r][r];
    }
    Ok(())
}

/// The elimination of [`solve_in_place`] on a column-major `n x n` slice,
/// organised by columns so that the inner loops run over contiguous memory.
/// Every entry receives the same operations in the same order as in the
/// row-by-row formulation, so the results are identical.
fn solve_columns(n: usize, a: &mut [f64], b: &mut [f64]) -> Result<(), Singular> {
    if a.iter().any(|x| !x.is_finite()) {
        return Err(NOT_FINITE);
    }
    let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let threshold = PIVOT_TOLERANCE * scale;
    for col in 0..n {
        let (left, right) = a.split_at_mut((col + 1) * n);
        let pivot_col = &mut left[col * n..];
        let mut best = col;
        let mut best_abs = pivot_col[col].abs();
        for (r, v) in pivot_col.iter().enumerate().skip(col + 1) {
            let v = v.abs();
            if v > best_abs {
                best = r;
                best_abs = v;
            }
        }
        check_pivot(col, best_abs, threshold)?;
        if best != col {
            pivot_col.swap(best, col);
            for c in right.chunks_exact_mut(n) {
                c.swap(best, col);
            }
            b.swap(best, col);
        }
        // the multipliers, kept in the pivot column until the columns to
        // the right are updated
        let p = pivot_col[col];
        for v in &mut pivot_col[col + 1..] {
            *v /= p;
        }
        let mult = &pivot_col[col + 1..];
        for c in right.chunks_exact_mut(n) {
            let top = c[col];
            if top.is_finite() {
                // `v - 0 * top` is `v` for a finite `top`: no branch needed,
                // and the loop vectorises
                for (v, f) in c[col + 1..].iter_mut().zip(mult) {
                    *v -= f * top;
                }
            } else {
                for (v, f) in c[col + 1..].iter_mut().zip(mult) {
                    if *f != 0.0 {
                        *v -= f * top;
                    }
                }
            }
        }
        let top = b[col];
        for (v, f) in b[col + 1..].iter_mut().zip(mult) {
            if *f != 0.0 {
                *v -= f * top;
            }
        }
        // the eliminated part of the column (only this discarded lower part
        // may differ from the row-by-row form, where an entry whose
        // quotient underflows to zero is left as it was)
        pivot_col[col + 1..].fill(0.0);
    }
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= a[c * n + r] * b[c];
        }
        b[r] = s / a[r * n + r];
    }
    Ok(())
}

/// Solves `A x = b` in place for a diagonal `A` (only the diagonal is
/// read): `x_i = b_i / a_ii`. The pivot test and its error are those of
/// [`solve_in_place`], which gives the same `x` bit for bit (elimination
/// with partial pivoting of a diagonal matrix subtracts only zeros).
pub fn solve_diagonal(a: &DMatrix<f64>, b: &mut [f64]) -> Result<(), Singular> {
    let n = b.len();
    assert!(
        a.nrows() == n && a.ncols() == n,
        "solve_diagonal: wrong dimensions"
    );
    let mut scale = 0.0_f64;
    let mut finite = true;
    for i in 0..n {
        let d = a[(i, i)];
        finite &= d.is_finite();
        scale = scale.max(d.abs());
    }
    if !finite {
        return Err(NOT_FINITE);
    }
    let threshold = PIVOT_TOLERANCE * scale;
    for (i, b) in b.iter_mut().enumerate() {
        let d = a[(i, i)];
        check_pivot(i, d.abs(), threshold)?;
        *b /= d;
    }
    Ok(())
}

/// Size from which [`LinearSolver`] uses faer's blocked LU factorisation
/// (measured on a 2-core AMD EPYC: see `docs/PERFORMANCE.md`); below it, the
/// elimination of [`solve_in_place`] (fixed-size up to 4) is faster.
pub const FAER_MIN_DIM: usize = 64;

/// A solver of dense `n x n` systems `a x = b` chosen by size, with its
/// workspace allocated once ([`LinearSolver::new`]), so that solving does not
/// allocate. Below [`FAER_MIN_DIM`] it is [`solve_in_place`]; from there on
/// faer's LU with partial pivoting (sequential), whose pivots are checked
/// against the same relative tolerance ([`PIVOT_TOLERANCE`] times the
/// largest entry), so a singular system gives the same kind of [`Singular`]
/// error. Up to `n = 4` it solves on stack copies ([`solve_stack`]), and a
/// solver made with [`LinearSolver::diagonal`] divides ([`solve_diagonal`]);
/// both give what [`solve_in_place`] gives, bit for bit.
pub struct LinearSolver {
    n: usize,
    faer: Option<FaerLu>,
    diagonal: bool,
}

/// faer's workspace for one size.
struct FaerLu {
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    stack: Vec<std::mem::MaybeUninit<u8>>,
}

impl LinearSolver {
    /// A solver for systems of dimension `n`.
    pub fn new(n: usize) -> Self {
        Self::with_threshold(n, FAER_MIN_DIM)
    }

    /// A solver for systems of dimension `n` that uses faer from dimension
    /// `faer_min` on (for measurements of the crossover).
    pub fn with_threshold(n: usize, faer_min: usize) -> Self {
        use faer::linalg::lu::partial_pivoting::{factor, solve};
        let faer = (n >= faer_min).then(|| {
            let req =
                factor::lu_in_place_scratch::<usize, f64>(n, n, faer::Par::Seq, Default::default())
                    .or(solve::solve_in_place_scratch::<usize, f64>(
                        n,
                        1,
                        faer::Par::Seq,
                    ));
            FaerLu {
                perm: vec![0; n],
                perm_inv: vec![0; n],
                stack: vec![std::mem::MaybeUninit::uninit(); req.unaligned_bytes_required()],
            }
        });
        LinearSolver {
            n,
            faer,
            diagonal: false,
        }
    }

    /// A solver for diagonal matrices of dimension `n` (only the diagonal
    /// is read; [`solve_diagonal`]).
    pub fn diagonal(n: usize) -> Self {
        LinearSolver {
            n,
            faer: None,
            diagonal: true,
        }
    }

    /// The dimension the solver was made for.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Whether this solver uses faer.
    pub fn uses_faer(&self) -> bool {
        self.faer.is_some()
    }

    /// Solves `a x = b` in place (`b` becomes `x`; afterwards `a` holds a
    /// factorisation, or is unchanged for `n <= 4` and diagonal solvers).
    /// Does not allocate.
    ///
    /// # Panics
    ///
    /// If `a` is not `n x n` or `b` has not `n` components.
    pub fn solve(&mut self, a: &mut DMatrix<f64>, b: &mut [f64]) -> Result<(), Singular> {
        use faer::linalg::lu::partial_pivoting::{factor, solve};
        if self.diagonal {
            return solve_diagonal(a, b);
        }
        let Some(w) = &mut self.faer else {
            return match self.n {
                1 => solve_stack::<1>(a, b),
                2 => solve_stack::<2>(a, b),
                3 => solve_stack::<3>(a, b),
                4 => solve_stack::<4>(a, b),
                _ => solve_in_place(a, b),
            };
        };
        let n = self.n;
        assert!(
            a.nrows() == n && a.ncols() == n && b.len() == n,
            "LinearSolver::solve: wrong dimensions"
        );
        if a.iter().any(|x| !x.is_finite()) {
            return Err(NOT_FINITE);
        }
        let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let threshold = PIVOT_TOLERANCE * scale;
        let mut lu = faer::MatMut::from_column_major_slice_mut(a.as_mut_slice(), n, n);
        let stack = faer::dyn_stack::MemStack::new(&mut w.stack);
        let (_, perm) = factor::lu_in_place(
            lu.as_mut(),
            &mut w.perm,
            &mut w.perm_inv,
            faer::Par::Seq,
            stack,
            Default::default(),
        );
        for i in 0..n {
            let v = lu[(i, i)].abs();
            if v < threshold || v == 0.0 || !v.is_finite() {
                return Err(Singular {
                    pivot: i,
                    value: v,
                    threshold,
                });
            }
        }
        let rhs = faer::MatMut::from_column_major_slice_mut(b, n, 1);
        let lu = lu.as_ref();
        let stack = faer::dyn_stack::MemStack::new(&mut w.stack);
        solve::solve_in_place(lu, lu, perm, rhs, faer::Par::Seq, stack);
        Ok(())
    }
}

impl Clone for LinearSolver {
    fn clone(&self) -> Self {
        match (&self.faer, self.diagonal) {
            (_, true) => LinearSolver::diagonal(self.n),
            (None, false) => LinearSolver::with_threshold(self.n, usize::MAX),
            (Some(_), false) => LinearSolver::with_threshold(self.n, 0),
        }
    }
}

impl fmt::Debug for LinearSolver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LinearSolver")
            .field("n", &self.n)
            .field("faer", &self.faer.is_some())
            .field("diagonal", &self.diagonal)
            .finish()
    }
}

impl Default for LinearSolver {
    fn default() -> Self {
        LinearSolver::new(0)
    }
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
