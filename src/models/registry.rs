//! The registry of model types, listed by `fpiac models`: each model file
//! submits a [`ModelInfo`] with [`crate::register_model!`].

use crate::engine::ParamInfo;

/// The registration of a model type, listed by `fpiac models`.
///
/// Submitted with [`crate::register_model!`].
pub struct ModelInfo {
    /// The type name used in graph files (the typetag name).
    pub name: &'static str,
    /// One line: what the model is, with its paper equation numbers.
    pub summary: &'static str,
    /// The coordinates `q`: what each is, its unit, where it is zero and
    /// which way it counts; and the unit of the forces.
    pub coordinates: &'static str,
    /// Which way gravity acts in those coordinates.
    pub gravity: &'static str,
    /// The domain of `(q, qd)`, or that there is no restriction.
    pub domain: &'static str,
    /// Every parameter, with its unit, valid range and meaning.
    pub params: &'static [ParamInfo],
    /// A typical instance in RON, as the `model:` value of a `Plant` or an
    /// `InverseDynamics` is written (`{"Arm3": (l2: 1.0, ...)}`); a test
    /// loads every one into a running `Plant`. Text rather than a value so
    /// that a model read from a file (`Urdf`) can be listed wherever
    /// `fpiac models` runs.
    pub example: &'static str,
}

inventory::collect!(ModelInfo);

/// Every registered model type, sorted by name.
pub fn registered_models() -> Vec<&'static ModelInfo> {
    let mut all: Vec<&'static ModelInfo> = inventory::iter::<ModelInfo>.into_iter().collect();
    all.sort_by_key(|m| m.name);
    all
}

/// Registers a model type for `fpiac models`:
///
/// ```text
/// register_model!(Arm3,
///     summary: "...", coordinates: "...", gravity: "...", domain: "...",
///     params: [ParamInfo::new("l2", "m", "> 0 (finite)", "length of link 2")],
///     example: r#"{"Arm3": (l2: 1.0, ...)}"#);
/// ```
#[macro_export]
macro_rules! register_model {
    ($ty:ident, summary: $summary:expr, coordinates: $coordinates:expr, gravity: $gravity:expr,
     domain: $domain:expr, params: [$($p:expr),* $(,)?], example: $example:expr $(,)?) => {
        $crate::inventory::submit! {
            $crate::models::ModelInfo {
                name: stringify!($ty),
                summary: $summary,
                coordinates: $coordinates,
                gravity: $gravity,
                domain: $domain,
                params: &[$($p),*],
                example: $example,
            }
        }
    };
}
