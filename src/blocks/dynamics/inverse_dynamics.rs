//! `InverseDynamics`: the model's equations solved for forces and free
//! accelerations, given some prescribed accelerations.

use crate::blocks::{all_finite, copy_values};
use crate::dims::{self, KernelSize, Vectors, size};
use crate::engine::{
    Block, Cycle, Fault, FromPrepared, InputPort, Inputs, Kind, OutputPort, Outputs, ParamProblem,
    PortProblem, RunTime, Setup, Signal, Structure, StructureSource,
};
use crate::linalg::{
    LinearSolver, Singular, check_pivot, pivot_threshold, pivots_pass, solve_in_place,
};
use crate::models::{Model, Workspace, check_indices, check_model, constant_mass_into};
use nalgebra::{DMatrix, Dim, Dyn};
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

use super::structure::{InverseDynamicsStructure, structure};

/// Inverse dynamics with prescribed and actuated sets (docs/SPECIFICATION.md §4.6; the
/// paper's "Approximate Model" and "Approximate Reference Model" boxes).
///
/// With a model `M(q) qdd + h(q, qd) = B u` of `n` coordinates (usually with
/// the *approximate* parameters), the accelerations of the coordinates `P`
/// (`prescribed`) are given and the forces act on the coordinates `A`
/// (`actuated`; `B` puts `u[j]` on coordinate `A[j]`). The unknowns are the
/// `n - |P|` free accelerations `qdd_F` (coordinates `F`, not in `P`, in
/// increasing order) and the `|A|` forces `u`, so the `n` equations are
/// square exactly when `|A| = |P|` (checked at load time). The block solves
///
/// ```text
/// [ M[:, F]   -B ] [ qdd_F ]  =  -h - M[:, P] qdd_P
///                  [   u   ]
/// ```
///
/// by Gaussian elimination with partial pivoting
/// ([`crate::linalg::LinearSolver`]: [`crate::linalg::solve_in_place`] for
/// small systems, faer's LU for large ones; when every coordinate is
/// prescribed the matrix is `-B` and `u_j = -rhs[A_j]` directly, which is
/// what elimination gives; when the model's mass matrix is diagonal
/// ([`Model::diagonal_mass`]) and `P = A` as sets, the equations decouple:
/// `u_j = -rhs[A_j]` and `qdd_f = rhs[f] / M[f, f]`, again what elimination
/// gives, bit for bit; when every coordinate is prescribed and the model
/// has a recursive inverse dynamics ([`Model::recursive_inverse_dynamics`]:
/// a URDF model), `u_j = tau[A_j]` with `tau = M qdd + h` from one
/// Newton-Euler pass, `O(n)`, without building `M`). A singular system (the actuated
/// forces cannot produce the prescribed accelerations), a domain error of
/// the model or a non-finite input is a [`Fault`], never a `NaN`.
///
/// The paper's instances:
///
/// - Fig. 5 (corrupted arm, `Q3 = 0`): arm model, `P = [0, 2]`,
///   `A = [0, 1]`. This is exactly the paper's four steps: `Q3 = 0` and
///   `qdd3` give `qdd2` (Eq. 8c, `M32 qdd2 + M33 qdd3 + h3 = 0`), then Eq. 8b
///   gives `Q2`, Eq. 8a gives `Q1`.
/// - Fig. 3 (fully actuated arm): `P = A = [0, 1, 2]` gives `Q = M qdd + h`.
/// - Fig. 13 "Approximate Reference Model": springs model, `P = [0]`,
///   `A = [0]` gives Eq. 14a solved for `Q1`:
///   `Q1 = m1 (qdd1 - g) - F1 + F2`, and `qdd_free = qdd2 = g + F2/m2`.
///
/// - Parameters: `model` (a [`Model`]), `prescribed` (`P`, 0-based, distinct,
///   at least one), `actuated` (`A`, 0-based, distinct, `|A| = |P|`).
/// - Inputs: `q` (position, `n`), `qd` (velocity, `n`), `qdd` (acceleration,
///   `|P|`: the prescribed accelerations in the order of `P`).
/// - Outputs: `u` (force, `|A|`, in the order of `A`) and, when `n > |P|`,
///   `qdd_free` (acceleration, `n - |P|`, in increasing coordinate order);
///   both feedthrough.
/// - State: none (scratch space only).
///
/// `InverseDynamics` alone is the engine's form, `InverseDynamics<dyn
/// Model, Dyn, RunTime>`: any model, sizes and index sets known at run
/// time. A compiled graph holds `InverseDynamics<M, Const<n>, S>`
/// ([`Block::type_args`], [`FromPrepared`]): the model's type and dimension
/// fixed, so that the model's methods and the solve are called statically,
/// with loops of a known length, and its structure `S` fixed (an
/// [`InverseDynamicsStructure`]: `P`, `A`, `F` and the form of the solve),
/// so that those loops have known indices; the same code, so the same
/// values bit for bit.
#[derive(Debug, Serialize, Deserialize)]
#[serde(
    deny_unknown_fields,
    bound(
        serialize = "Box<M>: Serialize",
        deserialize = "Box<M>: Deserialize<'de>"
    )
)]
pub struct InverseDynamics<
    M: Model + ?Sized = dyn Model,
    D: Vectors = Dyn,
    S: Structure<InverseDynamicsStructure<'static>> = RunTime,
> {
    /// The model, usually with approximate parameters.
    pub model: Box<M>,
    /// Indices `P` (0-based) of the prescribed accelerations.
    pub prescribed: Vec<usize>,
    /// Indices `A` (0-based) of the actuated coordinates.
    pub actuated: Vec<usize>,
    #[serde(skip)]
    free: Vec<usize>,
    #[serde(skip)]
    m: DMatrix<f64>,
    #[serde(skip)]
    a: DMatrix<f64>,
    #[serde(skip, default = "dims::empty::<D>")]
    h: D::Vector,
    #[serde(skip, default = "dims::empty::<D>")]
    x: D::Vector,
    #[serde(skip)]
    solver: LinearSolver<D>,
    /// Diagonal mass matrix and `P = A` as sets: the rows decouple.
    #[serde(skip)]
    decoupled: bool,
    /// The model's scratch space ([`Model::workspace`]).
    #[serde(skip)]
    workspace: Workspace,
    /// Every coordinate prescribed and the model has a recursive inverse
    /// dynamics: `u` by [`Model::inverse_dynamics`], without `M`.
    #[serde(skip)]
    recursive: bool,
    /// The size the cycle's loops run with (chosen in `prepare`).
    #[serde(skip)]
    size: KernelSize,
    /// The model's mass matrix is constant ([`Model::constant_mass`]): `m`
    /// holds it, evaluated in `prepare`, and the cycle evaluates only `h`.
    #[serde(skip)]
    constant_mass: bool,
    /// Decoupled with a constant mass matrix whose pivot tests pass: the
    /// cycle divides without them (they cannot fail).
    #[serde(skip)]
    checked_pivots: bool,
    #[serde(skip)]
    fixed: PhantomData<S>,
}

impl<M: Model + ?Sized, D: Vectors, S: Structure<InverseDynamicsStructure<'static>>> Clone
    for InverseDynamics<M, D, S>
where
    Box<M>: Clone,
{
    fn clone(&self) -> Self {
        InverseDynamics {
            model: self.model.clone(),
            prescribed: self.prescribed.clone(),
            actuated: self.actuated.clone(),
            free: self.free.clone(),
            m: self.m.clone(),
            a: self.a.clone(),
            h: self.h.clone(),
            x: self.x.clone(),
            solver: self.solver.clone(),
            decoupled: self.decoupled,
            workspace: self.workspace.clone(),
            recursive: self.recursive,
            size: self.size,
            constant_mass: self.constant_mass,
            checked_pivots: self.checked_pivots,
            fixed: PhantomData,
        }
    }
}

impl InverseDynamics {
    /// Inverse dynamics of `model` with prescribed accelerations on the
    /// coordinates `prescribed` and forces on the coordinates `actuated`.
    pub fn new(model: Box<dyn Model>, prescribed: Vec<usize>, actuated: Vec<usize>) -> Self {
        InverseDynamics {
            model,
            prescribed,
            actuated,
            free: Vec::new(),
            m: DMatrix::zeros(0, 0),
            a: DMatrix::zeros(0, 0),
            h: Vec::new(),
            x: Vec::new(),
            solver: LinearSolver::default(),
            decoupled: false,
            workspace: Workspace::default(),
            recursive: false,
            size: KernelSize::Own,
            constant_mass: false,
            checked_pivots: false,
            fixed: PhantomData,
        }
    }
}

impl<M: Model + ?Sized, D: Vectors, S: Structure<InverseDynamicsStructure<'static>>>
    InverseDynamics<M, D, S>
{
    /// The block's structure: `S`'s when fixed, else read from its
    /// parameters and what `prepare` derived from them.
    #[inline(always)]
    pub fn structure(&self) -> InverseDynamicsStructure<'_> {
        structure!(self)
    }

    /// The free coordinates `F` (not prescribed), in increasing order.
    pub fn free_coordinates(&self) -> Vec<usize> {
        (0..self.model.dof())
            .filter(|i| !self.prescribed.contains(i))
            .collect()
    }

    /// Every coordinate prescribed (`P` a permutation of the coordinates,
    /// `|A| = n`), by the model's recursive inverse dynamics:
    /// `tau = M qdd + h` with `qdd[P_j] = qdd_P[j]`, then `u_j = tau[A_j]`
    /// (what solving `-B u = -tau` gives).
    fn recursive_output(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd_p: &[f64],
        y: &mut Outputs<'_>,
    ) -> Result<(), Fault> {
        let st = structure!(self);
        let x = self.x.as_mut();
        for (&c, &v) in st.prescribed.iter().zip(qdd_p) {
            x[c] = v;
        }
        let h = self.h.as_mut();
        self.model
            .inverse_dynamics(&mut self.workspace, q, qd, x, h)
            .map_err(|e| Fault::new(e.message))?;
        for (u, &a) in y.get_mut(0).iter_mut().zip(st.actuated) {
            *u = h[a];
        }
        Ok(())
    }

    /// The decoupled rows (diagonal `M`, `P = A`): `u_j = -x[A_j]` and
    /// `qdd_f = x[f] / M[f, f]`, with the pivot test of the elimination
    /// (the system matrix's entries are the `M[f, f]` and the `-1` of `B`).
    #[inline(always)]
    fn decoupled_output(
        &self,
        st: InverseDynamicsStructure<'_>,
        q: &[f64],
        y: &mut Outputs<'_>,
    ) -> Result<(), Fault> {
        let x = self.x.as_ref();
        for (y, &a) in y.get_mut(0).iter_mut().zip(st.actuated) {
            *y = -x[a];
        }
        if st.free.is_empty() {
            return Ok(());
        }
        let m = &self.m;
        let out = y.get_mut(1);
        if self.checked_pivots {
            for (y, &f) in out.iter_mut().zip(st.free) {
                *y = x[f] / m[(f, f)];
            }
            return Ok(());
        }
        let diagonal = st.free.iter().map(|&f| m[(f, f)]);
        let threshold = match pivot_threshold(std::iter::once(-1.0).chain(diagonal)) {
            Ok(t) => t,
            Err(e) => return Err(self.unsolvable(q, e)),
        };
        for (j, (y, &f)) in out.iter_mut().zip(st.free).enumerate() {
            let d = m[(f, f)];
            if let Err(e) = check_pivot(j, d.abs(), threshold) {
                return Err(self.unsolvable(q, e));
            }
            *y = x[f] / d;
        }
        Ok(())
    }

    /// Nothing to restore ([`Block::reset`]): no state.
    #[inline]
    pub fn reset(&mut self) {}

    /// The forces `u` and the free accelerations ([`Block::output`]).
    #[inline(always)]
    pub fn output(&mut self, _: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        let (q, qd, qdd_p) = (u.get(0), u.get(1), u.get(2));
        if !(all_finite(q) & all_finite(qd) & all_finite(qdd_p)) {
            check_inputs("q", q)?;
            check_inputs("qd", qd)?;
            check_inputs("qdd", qdd_p)?;
        }
        if structure!(self).recursive {
            return self.recursive_output(q, qd, qdd_p, y);
        }
        if D::try_to_usize().is_some() {
            // a fixed size is its own (known at compile time)
            return self.solved_output::<D>(q, qd, qdd_p, y);
        }
        crate::by_size!(self.size, |N| self.solved_output::<N>(q, qd, qdd_p, y))
    }

    /// The output from `M` and `h` (not recursive), with the loops of
    /// size `E` (`D`, or a fixed size for the engine's small systems).
    #[inline(always)]
    fn solved_output<E: Dim>(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd_p: &[f64],
        y: &mut Outputs<'_>,
    ) -> Result<(), Fault> {
        if structure!(self).constant_mass {
            self.model.bias(q, qd, self.h.as_mut())
        } else {
            self.model
                .mass_and_bias_in(&mut self.workspace, q, qd, &mut self.m, self.h.as_mut())
        }
        .map_err(|e| Fault::new(e.message))?;
        let n = size::<E>(self.h.as_ref().len());
        let nf = structure!(self).free.len();
        // right-hand side: -h - M[:, P] qdd_P
        let m = &self.m.as_slice()[..n * n];
        let (h, x) = (&self.h.as_ref()[..n], &mut self.x.as_mut()[..n]);
        for (x, h) in x.iter_mut().zip(h) {
            *x = -h;
        }
        // column by column: each row gets its terms in the order of P
        for (&c, &v) in structure!(self).prescribed.iter().zip(qdd_p) {
            for (x, m) in x.iter_mut().zip(&m[c * n..(c + 1) * n]) {
                *x -= m * v;
            }
        }
        if nf == 0 {
            // fully actuated (|A| = |P| = n): the matrix is -B, a signed
            // permutation, and elimination gives u_j = -x[A_j] exactly
            for (y, &a) in y.get_mut(0).iter_mut().zip(structure!(self).actuated) {
                *y = -x[a];
            }
            return Ok(());
        }
        if structure!(self).decoupled {
            return self.decoupled_output(structure!(self), q, y);
        }
        system_matrix::<E>(
            n,
            &self.m,
            structure!(self).free,
            structure!(self).actuated,
            &mut self.a,
        );
        if let Err(e) = self.solver.solve(&mut self.a, self.x.as_mut()) {
            return Err(self.unsolvable(q, e));
        }
        let x = self.x.as_ref();
        copy_values(y.get_mut(0), &x[nf..]);
        if nf > 0 {
            copy_values(y.get_mut(1), &x[..nf]);
        }
        Ok(())
    }

    #[cold]
    fn unsolvable(&self, q: &[f64], e: Singular) -> Fault {
        Fault::new(format!(
            "M qdd + h = B u cannot be solved for the free accelerations of coordinates \
             {:?} and the forces on coordinates {:?} at q = {q:?}: {e}",
            self.free, self.actuated
        ))
    }
}

/// The unknowns' matrix of dimension `n` ([`dims::size`]`::<D>(n)`): the
/// columns `M[:, F]`, then `-e_a` for every actuated coordinate `a`.
#[inline(always)]
fn system_matrix<D: Dim>(
    n: usize,
    m: &DMatrix<f64>,
    free: &[usize],
    actuated: &[usize],
    a: &mut DMatrix<f64>,
) {
    let n = size::<D>(n);
    let m = &m.as_slice()[..n * n];
    let a = &mut a.as_mut_slice()[..n * n];
    for (j, col) in a.chunks_exact_mut(n).enumerate() {
        match free.get(j) {
            Some(&c) => col.copy_from_slice(&m[c * n..(c + 1) * n]),
            None => {
                col.fill(0.0);
                col[actuated[j - free.len()]] = -1.0;
            }
        }
    }
}

fn plural(n: usize, word: &str) -> String {
    if n == 1 {
        format!("{n} {word}")
    } else {
        format!("{n} {word}s")
    }
}

#[cold]
fn check_inputs(name: &str, v: &[f64]) -> Result<(), Fault> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Fault::new(format!(
            "input {name}[{i}] = {} is not finite",
            v[i]
        ))),
    }
}

#[typetag::serde]
impl Block for InverseDynamics {
    fn inputs(&self) -> Vec<InputPort> {
        let n = self.model.dof();
        vec![
            InputPort::typed("q", Signal::new(n, Kind::Position)),
            InputPort::typed("qd", Signal::new(n, Kind::Velocity)),
            InputPort::typed(
                "qdd",
                Signal::new(self.prescribed.len(), Kind::Acceleration),
            ),
        ]
    }

    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        let n = self.model.dof();
        let mut out = vec![OutputPort::feedthrough(
            "u",
            Some(Signal::new(self.actuated.len(), Kind::Force)),
        )];
        if n > self.prescribed.len() {
            out.push(OutputPort::feedthrough(
                "qdd_free",
                Some(Signal::new(n - self.prescribed.len(), Kind::Acceleration)),
            ));
        }
        Ok(out)
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        let n = self.model.dof();
        check_model(self.model.as_ref(), &mut p);
        if self.prescribed.is_empty() {
            p.push(ParamProblem::new(
                "prescribed",
                "must name at least one coordinate (with none prescribed there is no force to compute)",
            ));
        }
        check_indices("prescribed", &self.prescribed, n, &mut p);
        check_indices("actuated", &self.actuated, n, &mut p);
        let (na, np) = (self.actuated.len(), self.prescribed.len());
        if na != np {
            p.push(ParamProblem::new(
                "actuated",
                format!(
                    "{} but {}: the {n} equations need |A| = |P| unknown forces \
                     ({n} - {np} free accelerations + {na} forces = {} unknowns)",
                    plural(na, "actuated force"),
                    plural(np, "prescribed acceleration"),
                    (n + na).saturating_sub(np),
                ),
            ));
        }
        if p.is_empty() {
            // solvable at all? evaluate the system at the model's reference state
            let q = self.model.reference_state();
            let mut m = DMatrix::zeros(n, n);
            let mut a = DMatrix::zeros(n, n);
            let mut b = vec![1.0; n];
            let free = self.free_coordinates();
            if self.model.mass_matrix(&q, &mut m).is_ok() {
                system_matrix::<Dyn>(n, &m, &free, &self.actuated, &mut a);
                if solve_in_place(&mut a, &mut b).is_err() {
                    p.push(ParamProblem::new(
                        "actuated",
                        format!(
                            "forces on coordinates {:?} cannot produce the prescribed accelerations of {:?}: \
                             M qdd + h = B u is singular for the unknowns (free accelerations {free:?}, forces {:?}) \
                             at the reference state q = {q:?}",
                            self.actuated, self.prescribed, self.actuated
                        ),
                    ));
                }
            }
        }
        p
    }

    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), String> {
        let n = self.model.dof();
        self.free = self.free_coordinates();
        self.m = DMatrix::zeros(n, n);
        self.a = DMatrix::zeros(n, n);
        self.h = vec![0.0; n];
        self.x = vec![0.0; n];
        self.solver = LinearSolver::of_size(n);
        let (mut p, mut a) = (self.prescribed.clone(), self.actuated.clone());
        p.sort_unstable();
        a.sort_unstable();
        self.decoupled = self.model.diagonal_mass() && p == a;
        self.workspace = self.model.workspace();
        self.recursive = self.free.is_empty() && self.model.recursive_inverse_dynamics();
        self.size = KernelSize::of::<Dyn>(n);
        self.constant_mass = constant_mass_into(self.model.as_ref(), &mut self.m);
        let divisors: Vec<f64> = self.free.iter().map(|&f| self.m[(f, f)]).collect();
        self.checked_pivots = self.constant_mass
            && self.decoupled
            && pivots_pass(
                std::iter::once(-1.0).chain(divisors.iter().copied()),
                &divisors,
            );
        Ok(())
    }

    fn reset(&mut self) {}

    fn has_state(&self) -> bool {
        false
    }

    fn output(&mut self, c: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        Self::output(self, c, u, y)
    }

    /// `<M, Const<n>>` for fpiac's own models ([`crate::models::type_path`]).
    fn type_args(&self) -> Option<String> {
        let model = crate::models::type_path(self.model.as_ref())?;
        Some(format!("<{model}, {}>", dims::fixed(self.model.dof())))
    }

    /// [`InverseDynamicsStructure`]: `P`, `A`, `F` and the form of the
    /// solve (with [`Block::type_args`]: a model of fpiac's own).
    fn structure_source(&self) -> Option<StructureSource> {
        self.type_args()?;
        let st = self.structure();
        Some(StructureSource {
            type_path: "fpiac::blocks::InverseDynamicsStructure<'static>".into(),
            value: format!(
                "fpiac::blocks::InverseDynamicsStructure {{ prescribed: &{:?}, actuated: &{:?}, free: &{:?}, decoupled: {}, recursive: {}, constant_mass: {} }}",
                st.prescribed, st.actuated, st.free, st.decoupled, st.recursive, st.constant_mass
            ),
        })
    }
}

impl<M: Model + 'static, D: Vectors, S: Structure<InverseDynamicsStructure<'static>>>
    FromPrepared<InverseDynamics> for InverseDynamics<M, D, S>
{
    fn from_prepared(b: InverseDynamics) -> Result<Self, String> {
        let n = b.model.dof();
        dims::check::<D>("the inverse dynamics' dimension (its model's dof)", n)?;
        if let Some(fixed) = S::FIXED
            && fixed != b.structure()
        {
            return Err(format!(
                "the inverse dynamics' structure is {:?}, compiled for {fixed:?}: regenerate with `fpiac compile`",
                b.structure()
            ));
        }
        let model = crate::models::downcast::<M>(b.model)?;
        Ok(InverseDynamics {
            model,
            prescribed: b.prescribed,
            actuated: b.actuated,
            free: b.free,
            m: b.m,
            a: b.a,
            h: D::from_slice("the inverse dynamics' h", &b.h)?,
            x: D::from_slice("the inverse dynamics' x", &b.x)?,
            solver: LinearSolver::of_size(n),
            decoupled: b.decoupled,
            workspace: b.workspace,
            recursive: b.recursive,
            size: KernelSize::of::<D>(n),
            constant_mass: b.constant_mass,
            checked_pivots: b.checked_pivots,
            fixed: PhantomData,
        })
    }
}

crate::register_block!(
    InverseDynamics,
    "M qdd + h = B u solved for u and the free accelerations, given qdd of P (docs/SPECIFICATION.md §4.6; Figs. 3, 5, 13)",
    || Box::new(InverseDynamics::new(
        Box::new(crate::models::Arm3::approximate()),
        vec![0, 2],
        vec![0, 1],
    )),
    params: [
        crate::engine::ParamInfo::new("model", "", "a valid model (see `fpiac models`)", "the model `M(q) qdd + h = B u`, tagged: `{\"Arm3\": (...)}`, usually with approximate parameters"),
        crate::engine::ParamInfo::new("prescribed", "", "at least one, distinct, each below the model's dof (0-based)", "`P`, the coordinates whose accelerations are given"),
        crate::engine::ParamInfo::new("actuated", "", "distinct, each below the model's dof (0-based), as many as `prescribed`, and able to produce the prescribed accelerations", "`A`, the coordinates the forces act on"),
    ],
    ports: "`q` and `qd` have the model's dof `n`; `qdd` has `prescribed.len()` components; `u` has `actuated.len()`; `qdd_free` (`n - prescribed.len()`) exists only when some coordinate is not prescribed"
);
