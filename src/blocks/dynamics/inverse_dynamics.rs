//! `InverseDynamics`: the model's equations solved for forces and free
//! accelerations, given some prescribed accelerations.

use crate::blocks::{all_finite, copy_values};
use crate::dims::{self, KernelSize, Vectors, size};
use crate::engine::FormError;
use crate::engine::{
    Block, CompiledForm, Cycle, Fault, FromPrepared, GenericArg, InputPort, Inputs, Kind,
    OutputPort, Outputs, ParamProblem, PortProblem, RunTime, RustType, Setup, Signal, Structure,
    StructureSource,
};
use crate::linalg::{
    LinearSolver, Singular, check_pivot, pivot_threshold, pivots_pass, solve_in_place,
};
use crate::models::{
    DomainError, Dynamics, HeldModel, Model, Terms, check_indices, check_model, constant_mass_into,
    model_size_warnings,
};
use nalgebra::{DMatrix, Dim, Dyn};
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

use super::structure::{InverseDynamicsStructure, structure_of};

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
/// ([`MassStructure::is_diagonal`](crate::models::MassStructure::is_diagonal))
/// and `P = A` as sets, the equations decouple:
/// `u_j = -rhs[A_j]` and `qdd_f = rhs[f] / M[f, f]`, again what elimination
/// gives, bit for bit; when the mass matrix is constant it is evaluated
/// once, in `prepare`; when every coordinate is prescribed and the model
/// has a recursive inverse dynamics
/// ([`MassStructure::Recursive`](crate::models::MassStructure::Recursive):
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
/// - State: none.
///
/// The block is three parts: its parameters ([`InverseDynamicsParams`],
/// what graph files hold), the plan its `prepare` derives from them (the
/// free coordinates, the form of the solve, a constant mass matrix) and
/// its scratch space (the model's workspace, `M`, `h`, the system and its
/// solver), so that it derives `Clone` and a compiled graph takes it over
/// part by part.
///
/// `InverseDynamics` alone is the engine's form,
/// `InverseDynamics<Box<dyn Model>, Dyn, RunTime>`: any model (evaluated
/// through the [`Evaluator`](crate::models::Evaluator) it makes when the
/// block is prepared), sizes and index sets known at run time. A compiled
/// graph holds `InverseDynamics<M, Const<n>, S>` ([`CompiledForm::type_args`],
/// [`FromPrepared`]): the model's type (its Rust path declared where it is
/// registered) and dimension fixed, so that the model's evaluation and the
/// solve are called statically, with loops of a known length, and its
/// structure `S` fixed (an [`InverseDynamicsStructure`]: `P`, `A`, `F` and
/// the form of the solve), so that those loops have known indices; the
/// same code, so the same values bit for bit.
#[derive(Debug, Clone)]
pub struct InverseDynamics<
    M: HeldModel = Box<dyn Model>,
    D: Vectors = Dyn,
    S: Structure<InverseDynamicsStructure<'static>> = RunTime,
> {
    /// The parameters, as graph files write them.
    pub params: InverseDynamicsParams<M>,
    plan: Plan,
    scratch: Scratch<M::Workspace, D>,
    fixed: PhantomData<S>,
}

/// The parameters of an [`InverseDynamics`]: its serialised form
/// (`{"InverseDynamics": (model: {"Arm3": (...)}, prescribed: [0, 2],
/// actuated: [0, 1])}`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(rename = "InverseDynamics", deny_unknown_fields)]
pub struct InverseDynamicsParams<M = Box<dyn Model>> {
    /// The model, usually with approximate parameters.
    pub model: M,
    /// Indices `P` (0-based) of the prescribed accelerations.
    pub prescribed: Vec<usize>,
    /// Indices `A` (0-based) of the actuated coordinates.
    pub actuated: Vec<usize>,
}

impl InverseDynamicsParams {
    /// The same parameters with the model as its concrete type `M` (an
    /// error if it is another).
    pub fn downcast<M: Dynamics>(self) -> Result<InverseDynamicsParams<M>, FormError> {
        Ok(InverseDynamicsParams {
            model: crate::models::downcast::<M>(self.model)?,
            prescribed: self.prescribed,
            actuated: self.actuated,
        })
    }
}

/// What `prepare` derives from the parameters and the model.
#[derive(Debug, Clone)]
struct Plan {
    /// `F`, the free coordinates (not prescribed), in increasing order.
    free: Vec<usize>,
    /// Diagonal mass matrix and `P = A` as sets: the rows decouple.
    decoupled: bool,
    /// Every coordinate prescribed and the model has a recursive inverse
    /// dynamics: `u` by [`Terms::InverseDynamics`], without `M`.
    recursive: bool,
    /// The model's mass matrix is constant: `mass` holds it, and the cycle
    /// evaluates only `h`.
    constant_mass: bool,
    /// Decoupled with a constant mass matrix whose pivot tests pass: the
    /// cycle divides without them (they cannot fail).
    checked_pivots: bool,
    /// The size the cycle's loops run with.
    size: KernelSize,
    /// `M`, evaluated once, when `constant_mass`.
    mass: DMatrix<f64>,
}

impl Default for Plan {
    fn default() -> Self {
        Plan {
            free: Vec::new(),
            decoupled: false,
            recursive: false,
            constant_mass: false,
            checked_pivots: false,
            size: KernelSize::Own,
            mass: DMatrix::zeros(0, 0),
        }
    }
}

/// The scratch space of the cycle, for `n` coordinates: every value is
/// written before it is read.
#[derive(Debug, Clone)]
struct Scratch<W, D: Vectors> {
    /// The model's workspace ([`HeldModel::make_workspace`]).
    workspace: W,
    /// `M(q)`, unless it is constant.
    m: DMatrix<f64>,
    /// The system's matrix.
    a: DMatrix<f64>,
    h: D::Vector,
    x: D::Vector,
    solver: LinearSolver<D>,
}

impl<W, D: Vectors> Scratch<W, D> {
    fn new(workspace: W, n: usize) -> Self {
        Scratch {
            workspace,
            m: DMatrix::zeros(n, n),
            a: DMatrix::zeros(n, n),
            h: D::zeros(n),
            x: D::zeros(n),
            solver: LinearSolver::of_size(n),
        }
    }
}

/// The structure of a block of parameters `params` and plan `plan`: `S`'s
/// when it fixes one.
#[inline(always)]
fn structure<'a, S: Structure<InverseDynamicsStructure<'static>>, M>(
    params: &'a InverseDynamicsParams<M>,
    plan: &'a Plan,
) -> InverseDynamicsStructure<'a> {
    structure_of::<S>(
        &params.prescribed,
        &params.actuated,
        &plan.free,
        [plan.decoupled, plan.recursive, plan.constant_mass],
    )
}

impl InverseDynamics {
    /// Inverse dynamics of `model` with prescribed accelerations on the
    /// coordinates `prescribed` and forces on the coordinates `actuated`.
    pub fn new(model: Box<dyn Model>, prescribed: Vec<usize>, actuated: Vec<usize>) -> Self {
        InverseDynamics::from_params(InverseDynamicsParams {
            model,
            prescribed,
            actuated,
        })
    }

    /// The block of these parameters, not prepared.
    pub fn from_params(params: InverseDynamicsParams) -> Self {
        let scratch = Scratch::new(params.model.make_workspace(), 0);
        InverseDynamics {
            params,
            plan: Plan::default(),
            scratch,
            fixed: PhantomData,
        }
    }

    /// The free coordinates `F` (not prescribed), in increasing order.
    pub fn free_coordinates(&self) -> Vec<usize> {
        (0..self.params.model.dof())
            .filter(|i| !self.params.prescribed.contains(i))
            .collect()
    }
}

/// The engine's form is serialised as its parameters.
impl Serialize for InverseDynamics {
    fn serialize<Z: serde::Serializer>(&self, s: Z) -> Result<Z::Ok, Z::Error> {
        self.params.serialize(s)
    }
}

/// The engine's form is read from its parameters, not prepared.
impl<'de> Deserialize<'de> for InverseDynamics {
    fn deserialize<Z: serde::Deserializer<'de>>(d: Z) -> Result<Self, Z::Error> {
        InverseDynamicsParams::deserialize(d).map(InverseDynamics::from_params)
    }
}

impl<M: HeldModel, D: Vectors, S: Structure<InverseDynamicsStructure<'static>>>
    InverseDynamics<M, D, S>
{
    /// The block's structure: `S`'s when fixed, else read from its
    /// parameters and what `prepare` derived from them.
    #[inline(always)]
    pub fn structure(&self) -> InverseDynamicsStructure<'_> {
        structure::<S, M>(&self.params, &self.plan)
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
        let InverseDynamics {
            params,
            plan,
            scratch,
            ..
        } = self;
        if structure::<S, M>(params, plan).recursive {
            return recursive_output::<M, D, S>(params, plan, scratch, q, qd, qdd_p, y);
        }
        if D::try_to_usize().is_some() {
            // a fixed size is its own (known at compile time)
            return solved_output::<D, M, D, S>(params, plan, scratch, q, qd, qdd_p, y);
        }
        crate::by_size!(plan.size, |N| solved_output::<N, M, D, S>(
            params, plan, scratch, q, qd, qdd_p, y
        ))
    }
}

/// A model's domain error as the block's fault.
#[cold]
fn fault(e: DomainError) -> Fault {
    Fault::new(e.message)
}

/// Every coordinate prescribed (`P` a permutation of the coordinates,
/// `|A| = n`), by the model's recursive inverse dynamics:
/// `tau = M qdd + h` with `qdd[P_j] = qdd_P[j]`, then `u_j = tau[A_j]`
/// (what solving `-B u = -tau` gives). The structure is read where it is
/// used, from the parameters and the plan (or `S`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn recursive_output<M: HeldModel, D: Vectors, S: Structure<InverseDynamicsStructure<'static>>>(
    params: &InverseDynamicsParams<M>,
    plan: &Plan,
    s: &mut Scratch<M::Workspace, D>,
    q: &[f64],
    qd: &[f64],
    qdd_p: &[f64],
    y: &mut Outputs<'_>,
) -> Result<(), Fault> {
    let st = || structure::<S, M>(params, plan);
    let x = s.x.as_mut();
    for (&c, &v) in st().prescribed.iter().zip(qdd_p) {
        x[c] = v;
    }
    let tau = s.h.as_mut();
    let terms = Terms::InverseDynamics { qdd: x, tau };
    params
        .model
        .evaluate_in(&mut s.workspace, q, qd, terms)
        .map_err(fault)?;
    for (u, &a) in y.get_mut(0).iter_mut().zip(st().actuated) {
        *u = s.h.as_ref()[a];
    }
    Ok(())
}

/// The output from `M` and `h` (not recursive), with the loops of size
/// `E` (`D`, or a fixed size for the engine's small systems). The
/// structure is read where it is used, from the parameters and the plan
/// (or `S`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn solved_output<
    E: Dim,
    M: HeldModel,
    D: Vectors,
    S: Structure<InverseDynamicsStructure<'static>>,
>(
    params: &InverseDynamicsParams<M>,
    plan: &Plan,
    s: &mut Scratch<M::Workspace, D>,
    q: &[f64],
    qd: &[f64],
    qdd_p: &[f64],
    y: &mut Outputs<'_>,
) -> Result<(), Fault> {
    let st = || structure::<S, M>(params, plan);
    let ws = &mut s.workspace;
    let m = if st().constant_mass {
        let terms = Terms::Bias(s.h.as_mut());
        params.model.evaluate_in(ws, q, qd, terms).map_err(fault)?;
        &plan.mass
    } else {
        let terms = Terms::MassAndBias(&mut s.m, s.h.as_mut());
        params.model.evaluate_in(ws, q, qd, terms).map_err(fault)?;
        &s.m
    };
    let n = size::<E>(s.h.as_ref().len());
    let nf = st().free.len();
    // right-hand side: -h - M[:, P] qdd_P
    let mn = &m.as_slice()[..n * n];
    let (h, x) = (&s.h.as_ref()[..n], &mut s.x.as_mut()[..n]);
    for (x, h) in x.iter_mut().zip(h) {
        *x = -h;
    }
    // column by column: each row gets its terms in the order of P
    for (&c, &v) in st().prescribed.iter().zip(qdd_p) {
        for (x, m) in x.iter_mut().zip(&mn[c * n..(c + 1) * n]) {
            *x -= m * v;
        }
    }
    if nf == 0 {
        // fully actuated (|A| = |P| = n): the matrix is -B, a signed
        // permutation, and elimination gives u_j = -x[A_j] exactly
        for (y, &a) in y.get_mut(0).iter_mut().zip(st().actuated) {
            *y = -x[a];
        }
        return Ok(());
    }
    if st().decoupled {
        return decoupled_output::<M, S>(params, plan, m, s.x.as_ref(), q, y);
    }
    system_matrix::<E>(n, m, st().free, st().actuated, &mut s.a);
    if let Err(e) = s.solver.solve(&mut s.a, s.x.as_mut()) {
        return Err(unsolvable(st(), q, e));
    }
    let x = s.x.as_ref();
    copy_values(y.get_mut(0), &x[nf..]);
    if nf > 0 {
        copy_values(y.get_mut(1), &x[..nf]);
    }
    Ok(())
}

/// The decoupled rows (diagonal `M`, `P = A`): `u_j = -x[A_j]` and
/// `qdd_f = x[f] / M[f, f]`, with the pivot test of the elimination
/// (the system matrix's entries are the `M[f, f]` and the `-1` of `B`)
/// unless it passed when the block was prepared (`checked_pivots`).
#[inline(always)]
fn decoupled_output<M, S: Structure<InverseDynamicsStructure<'static>>>(
    params: &InverseDynamicsParams<M>,
    plan: &Plan,
    m: &DMatrix<f64>,
    x: &[f64],
    q: &[f64],
    y: &mut Outputs<'_>,
) -> Result<(), Fault> {
    let st = || structure::<S, M>(params, plan);
    for (y, &a) in y.get_mut(0).iter_mut().zip(st().actuated) {
        *y = -x[a];
    }
    if st().free.is_empty() {
        return Ok(());
    }
    let out = y.get_mut(1);
    if plan.checked_pivots {
        for (y, &f) in out.iter_mut().zip(st().free) {
            *y = x[f] / m[(f, f)];
        }
        return Ok(());
    }
    let diagonal = st().free.iter().map(|&f| m[(f, f)]);
    let threshold = match pivot_threshold(std::iter::once(-1.0).chain(diagonal)) {
        Ok(t) => t,
        Err(e) => return Err(unsolvable(st(), q, e)),
    };
    for (j, (y, &f)) in out.iter_mut().zip(st().free).enumerate() {
        let d = m[(f, f)];
        if let Err(e) = check_pivot(j, d.abs(), threshold) {
            return Err(unsolvable(st(), q, e));
        }
        *y = x[f] / d;
    }
    Ok(())
}

#[cold]
fn unsolvable(st: InverseDynamicsStructure<'_>, q: &[f64], e: Singular) -> Fault {
    Fault::new(format!(
        "M qdd + h = B u cannot be solved for the free accelerations of coordinates \
         {:?} and the forces on coordinates {:?} at q = {q:?}: {e}",
        st.free, st.actuated
    ))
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
        let n = self.params.model.dof();
        vec![
            InputPort::typed("q", Signal::new(n, Kind::Position)),
            InputPort::typed("qd", Signal::new(n, Kind::Velocity)),
            InputPort::typed(
                "qdd",
                Signal::new(self.params.prescribed.len(), Kind::Acceleration),
            ),
        ]
    }

    fn outputs(&self, _: &[Option<Signal>]) -> Result<Vec<OutputPort>, PortProblem> {
        let p = &self.params;
        let n = p.model.dof();
        let mut out = vec![OutputPort::feedthrough(
            "u",
            Some(Signal::new(p.actuated.len(), Kind::Force)),
        )];
        if n > p.prescribed.len() {
            out.push(OutputPort::feedthrough(
                "qdd_free",
                Some(Signal::new(n - p.prescribed.len(), Kind::Acceleration)),
            ));
        }
        Ok(out)
    }

    fn size_warnings(&self) -> Vec<ParamProblem> {
        model_size_warnings(self.params.model.as_ref())
    }

    fn check_parameters(&self) -> Vec<ParamProblem> {
        let mut p = Vec::new();
        let params = &self.params;
        let n = params.model.dof();
        check_model(params.model.as_ref(), &mut p);
        if params.prescribed.is_empty() {
            p.push(ParamProblem::new(
                "prescribed",
                "must name at least one coordinate (with none prescribed there is no force to compute)",
            ));
        }
        check_indices("prescribed", &params.prescribed, n, &mut p);
        check_indices("actuated", &params.actuated, n, &mut p);
        let (na, np) = (params.actuated.len(), params.prescribed.len());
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
            let q = params.model.reference_state();
            let mut m = DMatrix::zeros(n, n);
            let mut a = DMatrix::zeros(n, n);
            let mut b = vec![1.0; n];
            let free = self.free_coordinates();
            if params.model.evaluator().mass(&q, &mut m).is_ok() {
                system_matrix::<Dyn>(n, &m, &free, &params.actuated, &mut a);
                if solve_in_place(&mut a, &mut b).is_err() {
                    p.push(ParamProblem::new(
                        "actuated",
                        format!(
                            "forces on coordinates {:?} cannot produce the prescribed accelerations of {:?}: \
                             M qdd + h = B u is singular for the unknowns (free accelerations {free:?}, forces {:?}) \
                             at the reference state q = {q:?}",
                            params.actuated, params.prescribed, params.actuated
                        ),
                    ));
                }
            }
        }
        p
    }

    fn prepare(&mut self, _: &Setup<'_>) -> Result<(), ParamProblem> {
        let model = &self.params.model;
        let n = model.dof();
        let structure = model.mass_structure();
        let mut workspace = model.make_workspace();
        let mut mass = DMatrix::zeros(n, n);
        let constant_mass = constant_mass_into(model.as_ref(), workspace.as_mut(), &mut mass);
        let free = self.free_coordinates();
        let (mut p, mut a) = (self.params.prescribed.clone(), self.params.actuated.clone());
        p.sort_unstable();
        a.sort_unstable();
        let decoupled = structure.is_diagonal() && p == a;
        let divisors: Vec<f64> = free.iter().map(|&f| mass[(f, f)]).collect();
        let checked_pivots = constant_mass
            && decoupled
            && pivots_pass(
                std::iter::once(-1.0).chain(divisors.iter().copied()),
                &divisors,
            );
        self.plan = Plan {
            recursive: free.is_empty() && structure.is_recursive(),
            free,
            decoupled,
            constant_mass,
            checked_pivots,
            size: KernelSize::of::<Dyn>(n),
            mass,
        };
        self.scratch = Scratch::new(workspace, n);
        Ok(())
    }

    fn reset(&mut self) {}

    fn has_state(&self) -> bool {
        false
    }

    fn output(&mut self, c: &Cycle, u: &Inputs<'_>, y: &mut Outputs<'_>) -> Result<(), Fault> {
        Self::output(self, c, u, y)
    }

    /// Held as `InverseDynamics<M, Const<n>, S>` when its model's type is registered
    /// with its Rust path ([`crate::models::rust_path`]), else as it is
    /// (the model a `dyn Model`).
    fn compiled_form(&self) -> Option<&dyn CompiledForm> {
        crate::models::rust_path(self.params.model.as_ref()).map(|_| self as _)
    }
}

impl CompiledForm for InverseDynamics {
    /// `[M, Const<n>]` ([`crate::blocks::model_type_args`]).
    fn type_args(&self) -> Vec<GenericArg> {
        crate::blocks::model_type_args(self.params.model.as_ref())
    }

    /// [`InverseDynamicsStructure`]: `P`, `A`, `F` and the form of the
    /// solve.
    fn structure_source(&self) -> Option<StructureSource> {
        let st = self.structure();
        Some(StructureSource {
            ty: RustType::new(
                "fpiac::blocks::InverseDynamicsStructure",
                vec![GenericArg::Lifetime("static")],
            ),
            value: format!(
                "fpiac::blocks::InverseDynamicsStructure {{ prescribed: &{:?}, actuated: &{:?}, free: &{:?}, decoupled: {}, recursive: {}, constant_mass: {} }}",
                st.prescribed, st.actuated, st.free, st.decoupled, st.recursive, st.constant_mass
            ),
        })
    }
}

impl<M: Dynamics, D: Vectors, S: Structure<InverseDynamicsStructure<'static>>>
    FromPrepared<InverseDynamics> for InverseDynamics<M, D, S>
{
    /// The parameters with the model downcast to `M`, the plan for `D`, and
    /// scratch space for `M` and `D`.
    fn from_prepared(b: InverseDynamics) -> Result<Self, FormError> {
        let n = b.params.model.dof();
        dims::check::<D>("the inverse dynamics' dimension (its model's dof)", n)?;
        if let Some(fixed) = S::FIXED
            && fixed != b.structure()
        {
            return Err(FormError::Structure {
                what: "the inverse dynamics'",
                runtime: format!("{:?}", b.structure()),
                compiled: format!("{fixed:?}"),
            });
        }
        let params = b.params.downcast::<M>()?;
        let scratch = Scratch::new(params.model.workspace(), n);
        Ok(InverseDynamics {
            params,
            plan: Plan {
                size: KernelSize::of::<D>(n),
                ..b.plan
            },
            scratch,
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
