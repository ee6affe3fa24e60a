//! Controllers: the discrete `Pid` (Simulink's Discrete PID Controller,
//! parallel form) with its anti-windup methods ([`AntiWindup`]), and the
//! joint-space robot controllers `PdGravity` (PD with gravity
//! compensation), `SlidingMode` (with a boundary layer) and `SlotineLi`
//! (adaptive, on the model's regressor). Computed torque control is a
//! graph: the `Kinematic` block's acceleration through `InverseDynamics`
//! (`graphs/comparison/`).

mod joint_space;
mod pd_gravity;
mod pid;
mod sliding_mode;
mod slotine_li;

pub use pd_gravity::PdGravity;
pub use pid::{AntiWindup, Pid, PreparedPid};
pub use sliding_mode::SlidingMode;
pub use slotine_li::SlotineLi;
