//! What a `dyn Model` does through its [`Dynamics`] ([`ModelObject`]),
//! its evaluation with a workspace of its own type ([`Evaluator`]), and
//! how a block holds a model by its type or as a `dyn Model`
//! ([`HeldModel`]).

use super::{DomainError, Dynamics, Model, Terms};
use nalgebra::DMatrix;
use std::any::Any;
use std::fmt;

/// What a `dyn Model` does through the [`Dynamics`] of its type:
/// implemented for every [`Dynamics`] (a supertrait of [`Model`], so that
/// a `Box<dyn Model>` makes its [`Evaluator`], is cloned and is downcast).
pub trait ModelObject {
    /// A copy of the model with a workspace of its own
    /// ([`Dynamics::workspace`]), made once by the block that evaluates it
    /// (when it is prepared); this allocates.
    fn evaluator(&self) -> Box<dyn Evaluator>;

    /// [`ModelObject::evaluator`] with a workspace for the regressor as
    /// well ([`Dynamics::regressor_workspace`]): what a block that asks for
    /// [`Terms::Regressor`] each cycle makes, so that the cycle does not
    /// allocate.
    fn regressor_evaluator(&self) -> Box<dyn Evaluator>;

    /// A boxed copy of this model.
    fn clone_box(&self) -> Box<dyn Model>;

    /// The model as [`Any`], to ask for its type.
    fn as_any(&self) -> &dyn Any;

    /// The boxed model as [`Any`], for [`Box::downcast`] to its concrete
    /// type ([`super::downcast`]).
    fn into_any(self: Box<Self>) -> Box<dyn Any>;
}

impl<T: Dynamics> ModelObject for T {
    fn evaluator(&self) -> Box<dyn Evaluator> {
        Box::new(Bound {
            model: self.clone(),
            workspace: self.workspace(),
        })
    }

    fn regressor_evaluator(&self) -> Box<dyn Evaluator> {
        Box::new(Bound {
            model: self.clone(),
            workspace: self.regressor_workspace(),
        })
    }

    fn clone_box(&self) -> Box<dyn Model> {
        Box::new(self.clone())
    }

    fn as_any(&self) -> &dyn Any {
        self
    }

    fn into_any(self: Box<Self>) -> Box<dyn Any> {
        self
    }
}

impl Clone for Box<dyn Model> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// A model with a workspace of its own type, made once
/// ([`ModelObject::evaluator`]): how the engine's blocks evaluate a model
/// whose type they do not know, so that no call downcasts a workspace and
/// none can have another type. Each method is [`Dynamics::evaluate`] of one
/// of the [`Terms`] (one entry each, so that a call passes its buffers
/// directly); [`dyn Evaluator::evaluate`](#method.evaluate) takes the
/// [`Terms`].
pub trait Evaluator: fmt::Debug + Send + Sync {
    /// [`Terms::Mass`] at `q`.
    fn mass(&mut self, q: &[f64], m: &mut DMatrix<f64>) -> Result<(), DomainError>;

    /// [`Terms::Bias`] at `(q, qd)`.
    fn bias(&mut self, q: &[f64], qd: &[f64], h: &mut [f64]) -> Result<(), DomainError>;

    /// [`Terms::MassAndBias`] at `(q, qd)`.
    fn mass_and_bias(
        &mut self,
        q: &[f64],
        qd: &[f64],
        m: &mut DMatrix<f64>,
        h: &mut [f64],
    ) -> Result<(), DomainError>;

    /// [`Terms::InverseDynamics`] at `(q, qd, qdd)`.
    fn inverse_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), DomainError>;

    /// [`Terms::Coriolis`] at `(q, qd)`.
    fn coriolis(&mut self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) -> Result<(), DomainError>;

    /// [`Terms::Regressor`] at `(q, qd)` with the reference velocity `v`
    /// and its derivative `a`.
    fn regressor(
        &mut self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    ) -> Result<(), DomainError>;

    /// A boxed copy (the model and its workspace).
    fn clone_box(&self) -> Box<dyn Evaluator>;
}

impl dyn Evaluator {
    /// [`Dynamics::evaluate`] of the `terms` asked for.
    #[inline(always)]
    pub fn evaluate(&mut self, q: &[f64], qd: &[f64], terms: Terms<'_>) -> Result<(), DomainError> {
        match terms {
            Terms::Mass(m) => self.mass(q, m),
            Terms::Bias(h) => self.bias(q, qd, h),
            Terms::MassAndBias(m, h) => self.mass_and_bias(q, qd, m, h),
            Terms::InverseDynamics { qdd, tau } => self.inverse_dynamics(q, qd, qdd, tau),
            Terms::Coriolis(c) => self.coriolis(q, qd, c),
            Terms::Regressor { v, a, y } => self.regressor(q, qd, v, a, y),
        }
    }
}

impl Clone for Box<dyn Evaluator> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// A model of type `T` with its workspace: the [`Evaluator`] of a `T`.
#[derive(Debug, Clone)]
struct Bound<T: Dynamics> {
    model: T,
    workspace: T::Workspace,
}

impl<T: Dynamics> Evaluator for Bound<T> {
    #[inline]
    fn mass(&mut self, q: &[f64], m: &mut DMatrix<f64>) -> Result<(), DomainError> {
        self.model
            .evaluate(&mut self.workspace, q, &[], Terms::Mass(m))
    }

    #[inline]
    fn bias(&mut self, q: &[f64], qd: &[f64], h: &mut [f64]) -> Result<(), DomainError> {
        self.model
            .evaluate(&mut self.workspace, q, qd, Terms::Bias(h))
    }

    #[inline]
    fn mass_and_bias(
        &mut self,
        q: &[f64],
        qd: &[f64],
        m: &mut DMatrix<f64>,
        h: &mut [f64],
    ) -> Result<(), DomainError> {
        self.model
            .evaluate(&mut self.workspace, q, qd, Terms::MassAndBias(m, h))
    }

    #[inline]
    fn inverse_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        tau: &mut [f64],
    ) -> Result<(), DomainError> {
        self.model.evaluate(
            &mut self.workspace,
            q,
            qd,
            Terms::InverseDynamics { qdd, tau },
        )
    }

    #[inline]
    fn coriolis(&mut self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) -> Result<(), DomainError> {
        self.model
            .evaluate(&mut self.workspace, q, qd, Terms::Coriolis(c))
    }

    #[inline]
    fn regressor(
        &mut self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    ) -> Result<(), DomainError> {
        self.model
            .evaluate(&mut self.workspace, q, qd, Terms::Regressor { v, a, y })
    }

    fn clone_box(&self) -> Box<dyn Evaluator> {
        Box::new(self.clone())
    }
}

/// A model as a block holds it: `Box<dyn Model>` in the engine and in
/// graph files (evaluated through the [`Evaluator`] it makes once, which is
/// then the block's workspace), or a concrete [`Dynamics`] in a compiled
/// graph (evaluated by [`Dynamics::evaluate`] with its
/// [`Dynamics::Workspace`], statically). Implemented for both; nothing to
/// implement.
pub trait HeldModel: Clone + fmt::Debug + Send + Sync + 'static {
    /// What the block keeps to evaluate the model with.
    type Workspace: Clone + fmt::Debug + Send + Sync + 'static;

    /// The workspace, made once (when the block is made or prepared).
    fn make_workspace(&self) -> Self::Workspace;

    /// [`Dynamics::evaluate`] with `workspace` (made by
    /// [`HeldModel::make_workspace`] of this model).
    fn evaluate_in(
        &self,
        workspace: &mut Self::Workspace,
        q: &[f64],
        qd: &[f64],
        terms: Terms<'_>,
    ) -> Result<(), DomainError>;
}

impl<T: Dynamics> HeldModel for T {
    type Workspace = T::Workspace;

    #[inline]
    fn make_workspace(&self) -> T::Workspace {
        self.workspace()
    }

    #[inline(always)]
    fn evaluate_in(
        &self,
        workspace: &mut T::Workspace,
        q: &[f64],
        qd: &[f64],
        terms: Terms<'_>,
    ) -> Result<(), DomainError> {
        self.evaluate(workspace, q, qd, terms)
    }
}

/// The evaluator holds the copy of the model made with it, so `self` is
/// not read in the cycle.
impl HeldModel for Box<dyn Model> {
    type Workspace = Box<dyn Evaluator>;

    fn make_workspace(&self) -> Box<dyn Evaluator> {
        self.evaluator()
    }

    #[inline(always)]
    fn evaluate_in(
        &self,
        workspace: &mut Box<dyn Evaluator>,
        q: &[f64],
        qd: &[f64],
        terms: Terms<'_>,
    ) -> Result<(), DomainError> {
        workspace.evaluate(q, qd, terms)
    }
}
