//! Small dense linear algebra on preallocated buffers.
//!
//! The blocks solve a few small systems per cycle (the plant's `M qdd = B u -
//! h`, the inverse dynamics' mixed system of docs/SPECIFICATION.md §4.6). The routines here
//! work in place on buffers allocated once in `prepare`, so that a cycle does
//! not allocate.

use crate::dims::{self, KernelSize};
use nalgebra::{Const, DMatrix, Dim, Dyn};
use std::fmt;
use std::marker::PhantomData;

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
/// triangular factor). Does not allocate. This is [`eliminate`] with a
/// run-time size.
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
    eliminate::<Dyn>(n, a.as_mut_slice(), b)
}

/// The singular error of a matrix with a non-finite entry.
const NOT_FINITE: Singular = Singular {
    pivot: 0,
    value: f64::NAN,
    threshold: f64::NAN,
};

/// The prologue of every solve: the pivot threshold [`PIVOT_TOLERANCE`]
/// times the largest absolute value of `entries` (the matrix's entries, or
/// those an elimination can meet), or the non-finite error if one of them
/// is `NaN` or infinite.
#[inline]
pub fn pivot_threshold(entries: impl IntoIterator<Item = f64>) -> Result<f64, Singular> {
    let mut scale = 0.0_f64;
    let mut finite = true;
    for x in entries {
        finite &= x.is_finite();
        scale = scale.max(x.abs());
    }
    if !finite {
        return Err(NOT_FINITE);
    }
    Ok(PIVOT_TOLERANCE * scale)
}

/// Whether dividing by `divisors` passes the pivot tests of an elimination
/// whose matrix has the entries `entries` (the threshold of
/// [`pivot_threshold`], every divisor at or above it and not zero): then
/// the elimination of that matrix is the division, with no error. A block
/// with a constant diagonal system checks so once, when it is prepared,
/// and then only divides.
pub fn pivots_pass(entries: impl IntoIterator<Item = f64>, divisors: &[f64]) -> bool {
    pivot_threshold(entries)
        .is_ok_and(|t| divisors.iter().all(|d| check_pivot(0, d.abs(), t).is_ok()))
}

/// Solves `a x = b` for an `N x N` matrix on stack copies, leaving `a`
/// unchanged: `b` holds `x` on success. [`eliminate`] for `Const<N>`, so the
/// same `x` and the same errors as [`solve_in_place`], bit for bit.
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
    // column-major, as the DMatrix
    let mut m = [[0.0; N]; N];
    for (col, v) in m.iter_mut().zip(a.as_slice().chunks_exact(N)) {
        col.copy_from_slice(v);
    }
    eliminate::<Const<N>>(N, m.as_flattened_mut(), b)
}

/// The pivot test shared by the eliminations (and the inverse dynamics'
/// decoupled rows): the largest candidate of column `col` must reach
/// `threshold` (and not be zero).
#[inline]
pub(crate) fn check_pivot(col: usize, best_abs: f64, threshold: f64) -> Result<(), Singular> {
    if best_abs < threshold || best_abs == 0.0 {
        return Err(Singular {
            pivot: col,
            value: best_abs,
            threshold,
        });
    }
    Ok(())
}

/// Gaussian elimination with partial pivoting, the one implementation:
/// solves `a x = b` in place for the column-major `n x n` matrix `a` (`n`
/// is [`dims::size`]`::<D>(n)`: the constant of a fixed `D`, whose loops
/// then have a known length, or the run-time `n` for `Dyn`). On success `b`
/// holds `x` and `a` the row-permuted upper triangular factor (zeros below
/// the diagonal). The pivot tests and errors are those documented at
/// [`solve_in_place`]. Does not allocate.
///
/// The elimination is the row-by-row formulation (a row whose multiplier
/// is zero is left as it is) on column-major storage. Below
/// [`BY_COLUMNS_FROM`] the row operations run row by row over the columns
/// to the right of the pivot (whose entries of a row are `n` apart); from
/// there on column by column, each column's entries contiguous: the same
/// operation on each entry, in the same order, so the same bits.
///
/// # Panics
///
/// If `a.len() != n * n` or `b.len() != n`.
#[inline]
pub fn eliminate<D: Dim>(n: usize, a: &mut [f64], b: &mut [f64]) -> Result<(), Singular> {
    let n = dims::size::<D>(n);
    assert!(
        a.len() == n * n && b.len() == n,
        "eliminate: wrong dimensions"
    );
    let (a, b) = (&mut a[..n * n], &mut b[..n]);
    let threshold = pivot_threshold(a.iter().copied())?;
    for col in 0..n {
        let mut best = col;
        let mut best_abs = a[col * n + col].abs();
        for r in col + 1..n {
            let v = a[col * n + r].abs();
            if v > best_abs {
                best = r;
                best_abs = v;
            }
        }
        check_pivot(col, best_abs, threshold)?;
        if best != col {
            for c in col..n {
                a.swap(c * n + best, c * n + col);
            }
            b.swap(best, col);
        }
        let p = a[col * n + col];
        let (left, right) = a.split_at_mut((col + 1) * n);
        // the pivot column below the diagonal: the entries to eliminate
        let below = &mut left[col * n + col + 1..];
        if n < BY_COLUMNS_FROM {
            // by rows: each row's multiplier, then its operation
            for (i, m) in below.iter_mut().enumerate() {
                let r = col + 1 + i;
                let f = *m / p;
                *m = 0.0;
                if f != 0.0 {
                    for c in right.chunks_exact_mut(n) {
                        c[r] -= f * c[col];
                    }
                    b[r] -= f * b[col];
                }
            }
        } else {
            // by columns: the multipliers, kept in the pivot column while
            // the columns to the right (contiguous) take the operations
            for m in below.iter_mut() {
                *m /= p;
            }
            let mult = &*below;
            let dense = mult.iter().fold(true, |ok, &f| ok & (f != 0.0));
            for c in right.chunks_exact_mut(n) {
                let (upper, lower) = c.split_at_mut(col + 1);
                subtract_multiples(lower, mult, upper[col], dense);
            }
            let (upper, lower) = b.split_at_mut(col + 1);
            subtract_multiples(lower, mult, upper[col], dense);
            below.fill(0.0);
        }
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

/// Size from which [`eliminate`] runs its row operations column by column
/// (contiguous in the column-major matrix, so the loops vectorise) rather
/// than row by row (strided, but cheaper for small systems: measured
/// crossover at about 13 on this machine, see `docs/PERFORMANCE.md`). Both
/// orders make the same operations on every entry, so the same bits.
pub const BY_COLUMNS_FROM: usize = 14;

/// One row operation of the elimination on a column's entries below the
/// pivot row: `v -= f * top` for each entry `v` and its row's multiplier
/// `f`, an entry whose multiplier is zero left as it is (as the row-by-row
/// form leaves its row). `dense`: no multiplier is zero, so the loop needs
/// no test and vectorises.
#[inline(always)]
fn subtract_multiples(v: &mut [f64], mult: &[f64], top: f64, dense: bool) {
    if dense {
        for (v, &f) in v.iter_mut().zip(mult) {
            *v -= f * top;
        }
    } else {
        for (v, &f) in v.iter_mut().zip(mult) {
            if f != 0.0 {
                *v -= f * top;
            }
        }
    }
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
    divide::<Dyn>(n, a.as_slice(), b)
}

/// [`solve_diagonal`] on the column-major `n x n` slice `a`, `n` as in
/// [`eliminate`].
#[inline]
fn divide<D: Dim>(n: usize, a: &[f64], b: &mut [f64]) -> Result<(), Singular> {
    let n = dims::size::<D>(n);
    assert!(a.len() == n * n && b.len() == n, "divide: wrong dimensions");
    let threshold = pivot_threshold((0..n).map(|i| a[i * n + i]))?;
    for (i, b) in b.iter_mut().enumerate() {
        let d = a[i * n + i];
        check_pivot(i, d.abs(), threshold)?;
        *b /= d;
    }
    Ok(())
}

/// Size from which [`LinearSolver`] uses faer's blocked LU factorisation
/// (measured on a 2-core AMD EPYC: see `docs/PERFORMANCE.md`); below it, the
/// elimination of [`solve_in_place`] (fixed-size up to 4) is faster.
pub const FAER_MIN_DIM: usize = 64;

/// A solver of dense `n x n` systems `a x = b`, with its method chosen once
/// by size ([`LinearSolver::new`]) and its workspace allocated then, so that
/// solving does not allocate. Below [`FAER_MIN_DIM`] it is [`eliminate`]
/// (with the size fixed: `D`'s, or for `Dyn` the sizes 1 to 4, so that the
/// loops have a known length; the run-time size above); from there on faer's LU with partial pivoting (sequential), whose
/// pivots are checked against the same relative tolerance
/// ([`PIVOT_TOLERANCE`] times the largest entry), so a singular system
/// gives the same kind of [`Singular`] error. A solver made with
/// [`LinearSolver::diagonal`] divides ([`solve_diagonal`]). All the
/// elimination forms give what [`solve_in_place`] gives, bit for bit.
pub struct LinearSolver<D: Dim = Dyn> {
    n: usize,
    method: Method,
    size: KernelSize,
    dim: PhantomData<D>,
}

/// How a [`LinearSolver`] solves, chosen when it is made.
enum Method {
    /// [`divide`].
    Diagonal,
    /// [`eliminate`].
    Eliminate,
    /// faer's LU.
    Faer(FaerLu),
}

/// `method` with the kernels of dimension `D`.
#[inline(always)]
fn run<D: Dim>(
    method: &mut Method,
    n: usize,
    a: &mut [f64],
    b: &mut [f64],
) -> Result<(), Singular> {
    match method {
        Method::Diagonal => divide::<D>(n, a, b),
        Method::Eliminate => eliminate::<D>(n, a, b),
        Method::Faer(w) => w.solve(n, a, b),
    }
}

/// faer's workspace for one size.
struct FaerLu {
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    stack: Vec<std::mem::MaybeUninit<u8>>,
}

impl FaerLu {
    fn new(n: usize) -> Self {
        use faer::linalg::lu::partial_pivoting::{factor, solve};
        let req =
            factor::lu_in_place_scratch::<usize, f64>(n, n, faer::Par::Seq, Default::default()).or(
                solve::solve_in_place_scratch::<usize, f64>(n, 1, faer::Par::Seq),
            );
        FaerLu {
            perm: vec![0; n],
            perm_inv: vec![0; n],
            stack: vec![std::mem::MaybeUninit::uninit(); req.unaligned_bytes_required()],
        }
    }

    /// Solves by faer's LU, with the pivot tests of the elimination.
    fn solve(&mut self, n: usize, a: &mut [f64], b: &mut [f64]) -> Result<(), Singular> {
        use faer::linalg::lu::partial_pivoting::{factor, solve};
        let threshold = pivot_threshold(a.iter().copied())?;
        let mut lu = faer::MatMut::from_column_major_slice_mut(a, n, n);
        let stack = faer::dyn_stack::MemStack::new(&mut self.stack);
        let (_, perm) = factor::lu_in_place(
            lu.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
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
        let stack = faer::dyn_stack::MemStack::new(&mut self.stack);
        solve::solve_in_place(lu, lu, perm, rhs, faer::Par::Seq, stack);
        Ok(())
    }
}

impl LinearSolver {
    /// A solver for systems of dimension `n`.
    pub fn new(n: usize) -> Self {
        Self::of_size(n)
    }

    /// A solver for systems of dimension `n` that uses faer from dimension
    /// `faer_min` on (for measurements of the crossover).
    pub fn with_threshold(n: usize, faer_min: usize) -> Self {
        Self::of_size_with_threshold(n, faer_min)
    }

    /// A solver for diagonal matrices of dimension `n` (only the diagonal
    /// is read; [`solve_diagonal`]).
    pub fn diagonal(n: usize) -> Self {
        Self::diagonal_of_size(n)
    }
}

impl<D: Dim> LinearSolver<D> {
    /// A solver for systems of dimension `n` (of `D`'s size if it is
    /// fixed): [`LinearSolver::new`] for any `D`.
    pub fn of_size(n: usize) -> Self {
        Self::of_size_with_threshold(n, FAER_MIN_DIM)
    }

    /// [`LinearSolver::with_threshold`] for any `D`.
    pub fn of_size_with_threshold(n: usize, faer_min: usize) -> Self {
        let method = if n >= faer_min {
            Method::Faer(FaerLu::new(n))
        } else {
            Method::Eliminate
        };
        LinearSolver {
            n,
            method,
            size: KernelSize::of::<D>(n),
            dim: PhantomData,
        }
    }

    /// [`LinearSolver::diagonal`] for any `D`.
    pub fn diagonal_of_size(n: usize) -> Self {
        LinearSolver {
            n,
            method: Method::Diagonal,
            size: KernelSize::of::<D>(n),
            dim: PhantomData,
        }
    }

    /// The dimension the solver was made for.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Whether this solver uses faer.
    pub fn uses_faer(&self) -> bool {
        matches!(self.method, Method::Faer(_))
    }

    /// Solves `a x = b` in place (`b` becomes `x`; afterwards `a` holds a
    /// factorisation, or is unchanged for diagonal solvers). Does not
    /// allocate.
    ///
    /// # Panics
    ///
    /// If `a` is not `n x n` or `b` has not `n` components.
    #[inline(always)]
    pub fn solve(&mut self, a: &mut DMatrix<f64>, b: &mut [f64]) -> Result<(), Singular> {
        let n = dims::size::<D>(self.n);
        assert!(
            a.nrows() == n && a.ncols() == n && b.len() == n,
            "LinearSolver::solve: wrong dimensions"
        );
        let a = a.as_mut_slice();
        let m = &mut self.method;
        if D::try_to_usize().is_some() {
            // a fixed size is its own (known at compile time)
            return run::<D>(m, n, a, b);
        }
        crate::by_size!(self.size, |N| run::<N>(m, n, a, b))
    }
}

impl<D: Dim> Clone for LinearSolver<D> {
    fn clone(&self) -> Self {
        let method = match &self.method {
            Method::Diagonal => Method::Diagonal,
            Method::Eliminate => Method::Eliminate,
            Method::Faer(_) => Method::Faer(FaerLu::new(self.n)),
        };
        LinearSolver {
            n: self.n,
            method,
            size: self.size,
            dim: PhantomData,
        }
    }
}

impl<D: Dim> fmt::Debug for LinearSolver<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LinearSolver")
            .field("n", &self.n)
            .field("faer", &self.uses_faer())
            .field("diagonal", &matches!(self.method, Method::Diagonal))
            .finish()
    }
}

impl<D: Dim> Default for LinearSolver<D> {
    fn default() -> Self {
        LinearSolver::of_size(0)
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

    /// Values uniform in `[-0.5, 0.5)` from a linear congruential
    /// generator seeded with `seed`.
    fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    #[test]
    fn larger_random_system_has_small_residual() {
        let n = 7;
        let mut next = uniform(12345);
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
    fn every_size_and_form_of_the_elimination_gives_the_same_bits() {
        // dense, with a zero multiplier, needing a row exchange
        let rows: [[f64; 3]; 3] = [[1e-3, 2.0, -1.0], [0.0, 0.7, 3.0], [4.0, -0.3, 0.25]];
        let a = DMatrix::from_fn(3, 3, |r, c| rows[r][c]);
        let b0 = [0.3, -1.7, 2.2];
        let mut want = b0;
        solve_in_place(&mut a.clone(), &mut want).unwrap();
        // on a column-major stack array of fixed size, as the hand-fused
        // baselines call it
        let mut x = b0;
        let mut m = [[0.0; 3]; 3];
        for (c, col) in m.iter_mut().enumerate() {
            for (r, v) in col.iter_mut().enumerate() {
                *v = rows[r][c];
            }
        }
        eliminate::<Const<3>>(3, m.as_flattened_mut(), &mut x).unwrap();
        assert_eq!(x, want);
        let mut x = b0;
        solve_stack::<3>(&a, &mut x).unwrap();
        assert_eq!(x, want);
        for mut solver in [
            LinearSolver::<Const<3>>::of_size(3),
            LinearSolver::<Const<3>>::of_size_with_threshold(3, usize::MAX),
        ] {
            let mut x = b0;
            solver.solve(&mut a.clone(), &mut x).unwrap();
            assert_eq!(x, want);
        }
        let mut x = b0;
        LinearSolver::new(3).solve(&mut a.clone(), &mut x).unwrap();
        assert_eq!(x, want);
        let mut x = b0;
        eliminate::<Dyn>(3, a.clone().as_mut_slice(), &mut x).unwrap();
        assert_eq!(x, want);
    }

    /// The row-by-row elimination written plainly on rows (`a[r][c]`),
    /// the reference of the order-independence test below.
    fn by_rows_reference(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> (Vec<Vec<f64>>, Vec<f64>) {
        let n = b.len();
        for col in 0..n {
            let best = (col..n).fold(col, |best, r| {
                if a[r][col].abs() > a[best][col].abs() {
                    r
                } else {
                    best
                }
            });
            a.swap(best, col);
            b.swap(best, col);
            let (upper, lower) = a.split_at_mut(col + 1);
            let pivot_row = &upper[col];
            for (i, row) in lower.iter_mut().enumerate() {
                let f = row[col] / pivot_row[col];
                row[col] = 0.0;
                if f != 0.0 {
                    for (v, p) in row[col + 1..].iter_mut().zip(&pivot_row[col + 1..]) {
                        *v -= f * p;
                    }
                    b[col + 1 + i] -= f * b[col];
                }
            }
        }
        for r in (0..n).rev() {
            let mut s = b[r];
            for c in r + 1..n {
                s -= a[r][c] * b[c];
            }
            b[r] = s / a[r][r];
        }
        (a, b)
    }

    #[test]
    fn both_orders_of_the_row_operations_give_the_same_bits() {
        let mut next = uniform(99);
        for n in [3, BY_COLUMNS_FROM - 1, BY_COLUMNS_FROM, 20, 41] {
            for banded in [false, true] {
                // banded: below the diagonal only a band of 2, so that most
                // multipliers are zero; above it mostly negative entries
                // and some negative zeros (which `v - 0 * top` would turn
                // into +0: a zero multiplier must leave its row as it is)
                let rows: Vec<Vec<f64>> = (0..n)
                    .map(|r| {
                        (0..n)
                            .map(|c| match (banded, r > c + 2, (r + c) % 4) {
                                (true, true, _) => 0.0,
                                (true, false, 0) if c > r => -0.0,
                                _ => next() - if c > r { 0.7 } else { 0.0 },
                            })
                            .collect()
                    })
                    .collect();
                let b0: Vec<f64> = (0..n).map(|_| next()).collect();
                let (factor, want) = by_rows_reference(rows.clone(), b0.clone());
                let a = DMatrix::from_fn(n, n, |r, c| rows[r][c]);
                let mut m = a.clone();
                let mut x = b0.clone();
                eliminate::<Dyn>(n, m.as_mut_slice(), &mut x).unwrap();
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&x), bits(&want), "n = {n}, banded {banded}");
                for (r, row) in factor.iter().enumerate() {
                    let got: Vec<f64> = (0..n).map(|c| m[(r, c)]).collect();
                    assert_eq!(bits(&got), bits(row), "n = {n}, row {r} of the factor");
                }
                let mut y = b0.clone();
                LinearSolver::new(n).solve(&mut a.clone(), &mut y).unwrap();
                assert_eq!(bits(&y), bits(&want), "n = {n}: LinearSolver");
            }
        }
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
