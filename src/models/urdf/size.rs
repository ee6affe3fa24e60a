//! What evaluating a robot of many bodies costs, said before the work
//! starts ([`Urdf::size_warning`]).

use super::Urdf;

/// A robot of this many bodies (movable joints) or more is announced before
/// it is evaluated. At 1,000 bodies one `n x n` matrix (`M`, `C`) is 8 MB,
/// the regressor with its workspace 128 MB, and the dense factorisation of
/// `M` that a plant makes each cycle `n^3 / 3 = 3.3e8` flops, a tenth of a
/// second: a run of 10,000 cycles takes a quarter of an hour. At 100 bodies
/// (a humanoid has 30 to 50) that factorisation is 0.3 ms and a run is
/// interactive; every robot shipped in `robots/` has fewer than 10.
pub const BIG_ROBOT_BODIES: usize = 1000;

/// Bytes and counts in a short form: `200 MB`, `3.2 GB`.
fn bytes(b: f64) -> String {
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.0} MB", b / 1e6)
    }
}

impl Urdf {
    /// The warning printed before a robot of [`BIG_ROBOT_BODIES`] bodies
    /// or more is evaluated (after `warning: ` or the block it is in): the
    /// number of bodies and the depth of the tree, the memory of its
    /// matrices and the cost of one evaluation, and a help line; `None`
    /// for a smaller robot.
    pub fn size_warning(&self) -> Option<String> {
        let n = self.tree.len();
        if n < BIG_ROBOT_BODIES {
            return None;
        }
        // every parent comes before its children
        let mut depth = vec![0usize; n];
        for (i, b) in self.tree.bodies.iter().enumerate() {
            depth[i] = b.parent.map_or(1, |p| depth[p] + 1);
        }
        let deepest = depth.iter().copied().max().unwrap_or(0);
        let nf = n as f64;
        let steps = depth.iter().sum::<usize>() as f64;
        let flops = nf.powi(3) / 3.0;
        Some(format!(
            "`{}` has {n} bodies ({deepest} deep): M(q) and C(q, qd) are {} each (8 n^2 bytes), the regressor Y with its workspace {} (128 n^2 bytes); one evaluation of M walks {steps:.1e} body-ancestor pairs, and a Plant or InverseDynamics that solves with M factorises it every cycle, n^3/3 = {flops:.1e} flops (about {:.1} s a cycle at 1 Gflop/s)\n  help: merge the links that need not move with `type=\"fixed\"` joints, which removes their bodies",
            self.spec.file,
            bytes(8.0 * nf * nf),
            bytes(128.0 * nf * nf),
            flops / 1e9,
        ))
    }
}
