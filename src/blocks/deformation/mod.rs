//! Adaptive deformation laws (docs/SPECIFICATION.md §4.7): one step of a fixed point
//! iteration per digital cycle.
//!
//! Every law has the same ports and switches:
//!
//! - Inputs `desired` (the value wanted in this cycle), `previous` (the
//!   deformed value applied in the previous cycle, fed back through a
//!   `Delay`) and `response` (what that previous input produced: the
//!   plant's realised acceleration, or a model's force computed from it).
//!   They are generic (accelerations in Fig. 1, forces elsewhere): the kind
//!   and dimension come from `desired`, and `previous` and `response` must
//!   match it (a mismatch is a load-time error naming the port).
//! - Outputs `deformed` (type of `desired`) and `angle` (kind `angle`,
//!   dimension 1; non-zero only for the abstract rotation), both
//!   feedthrough: the delay on `previous` breaks the loop.
//! - `adaptive` (default `true`): `false` makes the law a pass-through,
//!   `deformed = desired`, `angle = 0` (the paper's non-adaptive runs are
//!   the same graph with the deformation switched off).
//! - `warmup` (default 1): for cycles `k < warmup` there is no meaningful
//!   response yet, and `deformed = desired`, `angle = 0`. Fig. 26 uses 2.
//!
//! The laws keep no state: the iteration's memory is the `Delay` in the
//! graph. At the fixed point (`response == desired`) every law returns
//! `previous` unchanged.
//!
//! | block | law |
//! |---|---|
//! | [`AbstractRotation`] | the paper's rotation of augmented vectors (Figure 2) |
//! | [`LinearIteration`] | `previous + alpha (desired - response)` (Eq. 5) |
//! | [`Rfpt`] | the robust fixed point transformation of 2009 (ref. \[16\]) |

mod abstract_rotation;
mod common;
mod linear_iteration;
mod rfpt;

pub use abstract_rotation::AbstractRotation;
pub use linear_iteration::LinearIteration;
pub use rfpt::Rfpt;
