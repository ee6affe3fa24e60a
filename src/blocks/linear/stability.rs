//! The stability of a continuous linear block's discretisation at its
//! period: forward Euler maps each pole `s` of `A` to `z = 1 + T s`, which
//! leaves the unit circle for a stable `s` once `T >= -2 Re(s) / |s|^2`.
//! Zoh (`z = exp(T s)`), Foh, Tustin and backward Euler keep every stable
//! pole inside the unit circle at every period (A-stable), so only
//! `ForwardEuler` has a limit.

use crate::blocks::rounded;
use crate::engine::ParamProblem;
use crate::linear::{Lti, Method};

/// The poles of `sys` (continuous) that forward Euler makes unstable at
/// `period`, as one problem of `method` naming the worst pole and the
/// largest stable period; empty for the other methods, for a system
/// without states, and when every stable pole stays inside the unit circle
/// (a pole unstable in continuous time is unstable for every method).
pub(super) fn forward_euler_stability(sys: &Lti, period: f64, method: Method) -> Vec<ParamProblem> {
    if method != Method::ForwardEuler || sys.states() == 0 {
        return Vec::new();
    }
    let poles = sys.a.complex_eigenvalues();
    // the stable poles whose image z = 1 + T s lies on or outside the circle
    let worst = poles
        .iter()
        // of a conjugate pair, the pole with `im >= 0`
        .filter(|s| s.re < 0.0 && s.im >= 0.0)
        .map(|s| (s, (1.0 + period * s).norm()))
        .filter(|&(_, z)| z >= 1.0)
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let Some((s, z)) = worst else {
        return Vec::new();
    };
    let limit = poles
        .iter()
        .filter(|s| s.re < 0.0)
        .map(|s| -2.0 * s.re / s.norm_sqr())
        .fold(f64::INFINITY, f64::min);
    let pole = if s.im == 0.0 {
        format!("{}", rounded(s.re))
    } else {
        let sign = if s.im < 0.0 { '-' } else { '+' };
        format!("{} {sign} {}i", rounded(s.re), rounded(s.im.abs()))
    };
    vec![ParamProblem::new(
        "method",
        format!(
            "ForwardEuler at the period T = {period} s puts the stable pole s = {pole} at z = 1 + T s, |z| = {} >= 1: the discretisation is unstable\n  help: forward Euler needs T < {} s for this system; Zoh, Foh, Tustin and BackwardEuler are stable at every period for a stable system",
            rounded(z),
            rounded(limit)
        ),
    )]
}
