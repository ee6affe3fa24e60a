//! [`Workspace`]: the scratch space of a model's evaluations, made once
//! (Pinocchio's `Data`, next to the model's parameters, its `Model`).

use nalgebra::DMatrix;
use std::any::Any;
use std::fmt;

/// Data a model keeps in a [`Workspace`]: any cloneable, thread-safe type.
pub trait WorkspaceData: Any + Send + Sync + fmt::Debug {
    /// A boxed copy.
    fn clone_data(&self) -> Box<dyn WorkspaceData>;
    /// As `Any`, to get the concrete type back.
    fn data_mut(&mut self) -> &mut dyn Any;
}

impl<T: Any + Clone + Send + Sync + fmt::Debug> WorkspaceData for T {
    fn clone_data(&self) -> Box<dyn WorkspaceData> {
        Box::new(self.clone())
    }
    fn data_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// The scratch space of a model's evaluations ([`super::Model::workspace`]),
/// allocated once by the block that holds the model (in `prepare`), so
/// that evaluating does not allocate. Its contents are the model's own
/// business: a rigid-body tree keeps its per-body transforms, velocities,
/// forces and composite inertias here; the default keeps `M` and `h`
/// buffers for [`super::Model::inverse_dynamics`]. An empty workspace
/// ([`Workspace::default`]) is always accepted: the model then makes a
/// temporary one.
#[derive(Debug, Default)]
pub struct Workspace(Option<Box<dyn WorkspaceData>>);

impl Workspace {
    /// A workspace holding `data`.
    pub fn new<T: WorkspaceData>(data: T) -> Self {
        Workspace(Some(Box::new(data)))
    }

    /// The data, if this workspace holds a `T`.
    pub fn get_mut<T: WorkspaceData>(&mut self) -> Option<&mut T> {
        self.0.as_mut()?.data_mut().downcast_mut::<T>()
    }
}

impl Clone for Workspace {
    fn clone(&self) -> Self {
        Workspace(self.0.as_ref().map(|d| (**d).clone_data()))
    }
}

/// The default workspace of a model of `n` coordinates: buffers for `M`
/// and `h`, so that [`super::Model::inverse_dynamics`] computes
/// `M qdd + h` without allocating.
#[derive(Debug, Clone)]
pub struct MassAndBias {
    /// `M(q)`, `n x n`.
    pub m: DMatrix<f64>,
    /// `h(q, qd)`, `n` components.
    pub h: Vec<f64>,
}

impl MassAndBias {
    /// Buffers for `n` coordinates.
    pub fn new(n: usize) -> Self {
        MassAndBias {
            m: DMatrix::zeros(n, n),
            h: vec![0.0; n],
        }
    }
}
