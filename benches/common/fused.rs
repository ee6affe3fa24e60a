//! Hand-fused baselines: the closed loops of `graphs/fig13_springs_affine.ron`
//! and `graphs/fig05_corrupted_arm.ron` written as one straight loop over
//! stack arrays, with the same equations and the same floating-point
//! operations as the blocks (noise source, chain filter, kinematic block,
//! affine / inverse-dynamics models, abstract rotation, delay, Euler plant),
//! but no graph, no dynamic dispatch, no heap and no dead outputs.
//!
//! Shared by `benches/ratio.rs` (speed) and `tests/hand_fused.rs` (same
//! signals as the graph), included in both with `#[path]`.

#![allow(dead_code, clippy::needless_range_loop)]

use fpiac::dims::Const;
use fpiac::linalg::eliminate;
use fpiac::models::{Arm3, spring_force};
use fpiac::rng::GaussianRng;

/// The signals of one cycle that a sink receives: `(name, value)` columns
/// named as in the graph's log.
pub type Row<const W: usize> = [f64; W];

/// Euclidean norm scaled by the largest magnitude (as the deformation laws
/// compute it).
#[inline]
fn norm(v: &[f64]) -> f64 {
    let m = v.iter().fold(0.0_f64, |m, &x| {
        if x.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(x.abs())
        }
    });
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    m * v.iter().map(|&x| (x / m) * (x / m)).sum::<f64>().sqrt()
}

/// `C(n, k)` as the chain filter computes it.
fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The chain filter's `lambda^n` and `C(n, j) lambda^(n-j)`.
pub(crate) fn filter_coefficients<const N: usize>(lambda: f64) -> (f64, [f64; N]) {
    let mut c = [0.0; N];
    for (j, c) in c.iter_mut().enumerate() {
        *c = binomial(N, j) * lambda.powi((N - j) as i32);
    }
    (lambda.powi(N as i32), c)
}

/// `prod_i (s + lambda_i)` without the leading 1, ascending.
pub(crate) fn kinematic_coefficients<const M: usize>(poles: [f64; M]) -> [f64; M] {
    let mut c = vec![1.0];
    for &l in &poles {
        let mut next = vec![0.0; c.len() + 1];
        for (k, ck) in c.iter().enumerate() {
            next[k] += l * ck;
            next[k + 1] += ck;
        }
        c = next;
    }
    let mut out = [0.0; M];
    out.copy_from_slice(&c[..M]);
    out
}

/// The chain filter's `z+` (order `O`) on `D` coordinates, `f[j][i]` the
/// `j`-th derivative of coordinate `i`, from its state `z[i]`, its
/// coefficients and the measured `qo`.
#[inline]
pub(crate) fn filter_step<const D: usize, const O: usize>(
    z: &[[f64; O]; D],
    gain: f64,
    fc: &[f64; O],
    qo: &[f64; D],
    dt: f64,
) -> [[f64; D]; O] {
    let mut f = [[0.0; D]; O];
    for i in 0..D {
        let z = &z[i];
        let acc = z
            .iter()
            .zip(fc)
            .fold(gain * qo[i], |acc, (z, c)| acc - c * z);
        for j in 0..O - 1 {
            f[j][i] = z[j] + dt * z[j + 1];
        }
        f[O - 1][i] = z[O - 1] + dt * acc;
    }
    f
}

/// One step of the abstract rotation (`N1 = n + 1`): returns `deformed`
/// (first `n` components of `out`) in `out` and the angle `phi`.
#[inline(always)]
pub(crate) fn rotate<const N: usize, const N1: usize>(
    r_a: f64,
    lambda_a: f64,
    x: &[f64; N],
    p: &[f64; N],
    r: &[f64; N],
) -> Result<([f64; N1], f64), String> {
    let checked = |name: &str, v: &[f64]| {
        let nv = norm(v);
        if nv < r_a {
            Ok(nv)
        } else {
            Err(format!("norm of `{name}` is {nv:e}, not below R_a"))
        }
    };
    let last = |nv: f64| ((r_a - nv) * (r_a + nv)).sqrt();
    let (nx, np, nr) = (
        checked("desired", x)?,
        checked("previous", p)?,
        checked("response", r)?,
    );
    let (sx, sp, sr) = (last(nx), last(np), last(nr));
    let mut a = [0.0; N1];
    let mut w = [0.0; N1];
    for i in 0..N {
        a[i] = r[i] / r_a;
        w[i] = (x[i] - r[i]) / r_a;
    }
    a[N] = sr / r_a;
    let diff_sq: f64 = (0..N).map(|i| (r[i] - x[i]) * (r[i] + x[i])).sum();
    w[N] = diff_sq / (r_a * (sx + sr));
    let nd = norm(&w);
    let half_dd = 0.5 * nd * nd;
    for (w, a) in w.iter_mut().zip(a.iter()) {
        *w += half_dd * a;
    }
    let ab = 1.0 - half_dd;
    let nw = norm(&w);
    let mut out = [0.0; N1];
    out[..N].copy_from_slice(p);
    out[N] = sp;
    if nw == 0.0 {
        return Ok((out, 0.0));
    }
    let phi = nw.atan2(ab);
    let theta = lambda_a * phi;
    let half = (0.5 * theta).sin();
    let cos_m1 = -2.0 * half * half;
    let sin_t = theta.sin();
    let (mut e1c, mut wc) = (0.0, 0.0);
    for i in 0..N1 {
        e1c += a[i] * out[i];
        wc += w[i] * out[i];
    }
    let e2c = wc / nw;
    for i in 0..N1 {
        let e1 = a[i];
        let e2 = w[i] / nw;
        out[i] += cos_m1 * (e1c * e1 + e2c * e2) + sin_t * (e1c * e2 - e2c * e1);
    }
    Ok((out, phi))
}

/// Eq. 18's nominal motion and its first three derivatives.
#[inline]
pub(crate) fn tanh_sine(t: f64) -> [f64; 4] {
    let (t_rise, a_o, a_i, omega, shift) = (3.0, 0.5, 2.0, 2.0, 2.5);
    let tanh_jet = |u: [f64; 4]| {
        let th = u[0].tanh();
        let s = 1.0 - th * th;
        let (u1, u2, u3) = (u[1], u[2], u[3]);
        [
            th,
            s * u1,
            s * u2 - 2.0 * th * s * u1 * u1,
            s * u3 - 6.0 * th * s * u1 * u2 + (4.0 * th * th * s - 2.0 * s * s) * u1 * u1 * u1,
        ]
    };
    let inv = 1.0 / t_rise;
    let f = tanh_jet([t * inv, inv, 0.0, 0.0]);
    let w = omega;
    let (s, c) = (w * t).sin_cos();
    let a = a_i;
    let inner = tanh_jet([a * s, a * w * c, -a * w * w * s, -a * w * w * w * c]);
    let g = inner.map(|v| a_o * v);
    let mut q = [
        f[0] * g[0],
        f[1] * g[0] + f[0] * g[1],
        f[2] * g[0] + 2.0 * f[1] * g[1] + f[0] * g[2],
        f[3] * g[0] + 3.0 * f[2] * g[1] + 3.0 * f[1] * g[2] + f[0] * g[3],
    ];
    q[0] += shift;
    q
}

/// Coupled springs parameters `(l1, l2, m1, m2, k1, k2, b1, b2, g)`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Springs {
    pub(crate) l1: f64,
    pub(crate) l2: f64,
    pub(crate) m1: f64,
    pub(crate) m2: f64,
    pub(crate) k1: f64,
    pub(crate) k2: f64,
    pub(crate) b1: f64,
    pub(crate) b2: f64,
    pub(crate) g: f64,
}

/// Fig. 13's plant (Table 3, exact).
pub(crate) const EXACT_SPRINGS: Springs = Springs {
    l1: 1.0,
    l2: 1.5,
    m1: 1.5,
    m2: 2.0,
    k1: 100.0,
    k2: 200.0,
    b1: 2.5,
    b2: 3.0,
    g: 9.81,
};

/// Fig. 13's approximate reference model (Table 3, approximate).
pub(crate) const APPROX_SPRINGS: Springs = Springs {
    l1: 0.8,
    l2: 1.3,
    m1: 2.0,
    m2: 2.5,
    k1: 90.0,
    k2: 190.0,
    b1: 2.0,
    b2: 2.5,
    g: 9.81,
};

impl Springs {
    /// `h(q, qd)` of Eqs. 14a-b.
    #[inline]
    pub(crate) fn bias(&self, q: &[f64; 2], qd: &[f64; 2]) -> Result<[f64; 2], String> {
        let x2 = q[1] - q[0];
        if !(q[0] > 0.0 && x2 > 0.0) {
            return Err(format!("spring length not positive: q = {q:?}"));
        }
        let f1 = spring_force(self.k1, self.b1, self.l1, q[0], qd[0]);
        let f2 = spring_force(self.k2, self.b2, self.l2, x2, qd[1] - qd[0]);
        Ok([-self.m1 * self.g - f1 + f2, -self.m2 * self.g - f2])
    }
}

/// All entries finite.
#[inline]
pub(crate) fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The Fig. 13 loop (springs, affine model, abstract rotation), adaptive.
pub struct Fig13 {
    /// Number of cycles of a run.
    pub cycles: usize,
    dt: f64,
    sigma: f64,
    seed: u64,
    rng: GaussianRng,
    noise: [f64; 2],
    gain: f64,
    fc: [f64; 4],
    z: [[f64; 4]; 2],
    kc: [f64; 4],
    e_int: f64,
    delay: f64,
    q: [f64; 2],
    qd: [f64; 2],
    qdd: [f64; 2],
    exact: Springs,
    approx: Springs,
}

/// Columns of a Fig. 13 row.
pub const FIG13_COLUMNS: [&str; 19] = [
    "plant.q[0]",
    "plant.q[1]",
    "plant.qd[0]",
    "plant.qd[1]",
    "plant.qdd[0]",
    "plant.qdd[1]",
    "filter.q[0]",
    "filter.q[1]",
    "filter.qd[0]",
    "filter.qd[1]",
    "filter.qdd[0]",
    "filter.qdd[1]",
    "filter.qddd[0]",
    "filter.qddd[1]",
    "kinematic.desired[0]",
    "desired.u[0]",
    "response.u[0]",
    "deformation.deformed[0]",
    "deformation.angle[0]",
];

/// Length of Fig. 13's signal buffer in the graph.
pub const FIG13_SIGNALS: usize = 28;

impl Default for Fig13 {
    fn default() -> Self {
        Self::new()
    }
}

impl Fig13 {
    /// The loop with the parameters of `graphs/fig13_springs_affine.ron`.
    pub fn new() -> Self {
        let (gain, fc) = filter_coefficients::<4>(1000.0);
        let mut s = Fig13 {
            cycles: 10_000,
            dt: 0.001,
            sigma: 0.0,
            seed: 1,
            rng: GaussianRng::new(1),
            noise: [0.0; 2],
            gain,
            fc,
            z: [[0.0; 4]; 2],
            kc: kinematic_coefficients([12.0, 12.0, 12.0, 4.0]),
            e_int: 0.0,
            delay: 0.0,
            q: [0.0; 2],
            qd: [0.0; 2],
            qdd: [0.0; 2],
            exact: EXACT_SPRINGS,
            approx: APPROX_SPRINGS,
        };
        s.reset();
        s
    }

    /// Back to cycle 0.
    pub fn reset(&mut self) {
        self.rng = GaussianRng::new(self.seed);
        for z in &mut self.noise {
            *z = self.rng.normal();
        }
        self.z = [[1.0, 0.0, 0.0, 0.0], [2.5, 0.0, 0.0, 0.0]];
        self.e_int = 0.0;
        self.delay = 0.0;
        self.q = [1.0, 2.5];
        self.qd = [0.0, 0.0];
        self.qdd = [0.0, 0.0];
    }

    /// Runs every cycle, handing each cycle's signals to `sink`.
    #[inline]
    pub fn run(&mut self, sink: impl FnMut(&Row<19>)) -> Result<(), String> {
        self.cycles::<false>(f64::INFINITY, sink, |_| {})
    }

    /// The loop with what the graph does besides, and no more: every
    /// signal of the graph's buffer (the layout of
    /// `examples/compiled/fig13.rs`, the tracking error and the unused
    /// `qdd_free` included) is computed and handed to `signals`, and all
    /// are checked below `limit` (as `fpiac::engine::all_below`) before
    /// the updates. The floor of a compiled graph's cost with the engine's
    /// semantics (benches/compiled.rs).
    #[inline]
    pub fn run_as_graph(
        &mut self,
        limit: f64,
        signals: impl FnMut(&Row<FIG13_SIGNALS>),
    ) -> Result<(), String> {
        self.cycles::<true>(limit, |_| {}, signals)
    }

    #[inline]
    fn cycles<const GRAPH: bool>(
        &mut self,
        limit: f64,
        mut sink: impl FnMut(&Row<19>),
        mut signals: impl FnMut(&Row<FIG13_SIGNALS>),
    ) -> Result<(), String> {
        let dt = self.dt;
        for k in 0..self.cycles {
            let t = k as f64 * dt;
            // measurement: noise, then the order-4 chain filter
            let mut qo = [0.0; 2];
            for i in 0..2 {
                qo[i] = if self.sigma == 0.0 {
                    self.q[i]
                } else {
                    self.q[i] + self.sigma * self.noise[i]
                };
            }
            let f = filter_step(&self.z, self.gain, &self.fc, &qo, dt);
            // kinematic block (Eq. 16) on mass 2
            let qn = tanh_sine(t);
            let c = &self.kc;
            let mut desired = qn[3];
            desired += c[0] * self.e_int;
            desired += c[1] * (qn[0] - f[0][1]);
            desired += c[2] * (qn[1] - f[1][1]);
            desired += c[3] * (qn[2] - f[2][1]);
            // affine model (Eq. 15)
            let u_des = 7.0 * desired + -15.0;
            // approximate reference model: Eq. 14a solved for Q1
            let qdd_p = self.qdd[0];
            if !(finite(&f[0]) && finite(&f[1]) && qdd_p.is_finite()) {
                return Err(format!("cycle {k}: response input not finite"));
            }
            let h = self.approx.bias(&f[0], &f[1])?;
            let mut x0 = -h[0];
            x0 -= self.approx.m1 * qdd_p;
            let u_resp = -x0;
            // abstract rotation (warm-up: one cycle of pass-through)
            let (deformed, angle) = if k < 1 {
                (u_des, 0.0)
            } else {
                let (c, phi) = rotate::<1, 2>(1e6, 0.9, &[u_des], &[self.delay], &[u_resp])?;
                (c[0], phi)
            };
            sink(&[
                self.q[0],
                self.q[1],
                self.qd[0],
                self.qd[1],
                self.qdd[0],
                self.qdd[1],
                f[0][0],
                f[0][1],
                f[1][0],
                f[1][1],
                f[2][0],
                f[2][1],
                f[3][0],
                f[3][1],
                desired,
                u_des,
                u_resp,
                deformed,
                angle,
            ]);
            if GRAPH {
                let qdd_free = -h[1] / self.approx.m2;
                let tracking = qn[0] - self.q[1];
                let s = [
                    qn[0],
                    qn[1],
                    qn[2],
                    qn[3],
                    self.q[0],
                    self.q[1],
                    self.qd[0],
                    self.qd[1],
                    self.qdd[0],
                    self.qdd[1],
                    qo[0],
                    qo[1],
                    f[0][0],
                    f[0][1],
                    f[1][0],
                    f[1][1],
                    f[2][0],
                    f[2][1],
                    f[3][0],
                    f[3][1],
                    desired,
                    u_des,
                    u_resp,
                    qdd_free,
                    deformed,
                    angle,
                    self.delay,
                    tracking,
                ];
                if !fpiac::engine::all_below(&s, limit) {
                    return Err(format!("cycle {k}: a signal not below the limit"));
                }
                signals(&s);
            }
            // updates
            for z in &mut self.noise {
                *z = self.rng.normal();
            }
            for i in 0..2 {
                for j in 0..4 {
                    self.z[i][j] = f[j][i];
                }
            }
            self.e_int += dt * (qn[0] - f[0][1]);
            self.delay = deformed;
            // plant: M = diag(m1, m2), explicit Euler
            if !deformed.is_finite() {
                return Err(format!("cycle {k}: plant input not finite"));
            }
            let h = self.exact.bias(&self.q, &self.qd)?;
            let acc = [(-h[0] + deformed) / self.exact.m1, -h[1] / self.exact.m2];
            if !finite(&acc) {
                return Err(format!("cycle {k}: acceleration not finite"));
            }
            for i in 0..2 {
                self.q[i] += dt * self.qd[i];
                self.qd[i] += dt * acc[i];
            }
            if !(finite(&self.q) && finite(&self.qd)) {
                return Err(format!("cycle {k}: state not finite"));
            }
            self.qdd = acc;
        }
        Ok(())
    }
}

/// `M(q)` of Eq. 8, row-major.
#[inline]
pub(crate) fn arm_mass(p: &Arm3, q: &[f64; 3]) -> [[f64; 3]; 3] {
    let Arm3 {
        l2,
        l3,
        m2,
        m3,
        theta,
        ..
    } = *p;
    let c2 = q[1].cos();
    let c3 = q[2].cos();
    let c23 = (q[1] + q[2]).cos();
    let m11 = theta
        + m2 * l2 * l2 * c2 * c2 / 4.0
        + m3 * l3 * l3 * c23 * c23 / 4.0
        + m3 * l2 * l2 * c2 * c2
        + m3 * l2 * l3 * c23 * c2 / 2.0;
    let m22 = m2 * l2 * l2 / 4.0 + m3 * l3 * l3 / 4.0 + m3 * l2 * l2 + m3 * l3 * l2 * c3 / 2.0;
    let m23 = m3 * l3 * l3 / 4.0 + m3 * l3 * l2 * c3 / 4.0;
    let m33 = m3 * l3 * l3 / 4.0;
    [[m11, 0.0, 0.0], [0.0, m22, m23], [0.0, m23, m33]]
}

/// `h(q, qd)` of Eq. 8.
#[inline]
pub(crate) fn arm_bias(p: &Arm3, q: &[f64; 3], qd: &[f64; 3]) -> [f64; 3] {
    let Arm3 {
        l2, l3, m2, m3, g, ..
    } = *p;
    let (s2, c2) = q[1].sin_cos();
    let s3 = q[2].sin();
    let (s23, c23) = (q[1] + q[2]).sin_cos();
    let (qd1, qd2, qd3) = (qd[0], qd[1], qd[2]);
    [
        (-m2 * l2 * l2 * c2 * s2 * qd2 / 2.0
            - m3 * l3 * l3 * c23 * s23 * (qd2 + qd3) / 2.0
            - 2.0 * m3 * l2 * l2 * c2 * s2 * qd2
            - m3 * l2 * l3 * s23 * c2 * (qd2 + qd3) / 2.0
            - m3 * l2 * l3 * c23 * s2 * qd2 / 2.0)
            * qd1,
        -m3 * l3 * l2 * s3 * qd3 * qd2 / 2.0 - m3 * l3 * l2 * s3 * qd3 * qd3 / 4.0
            + (m2 * l2 * l2 * c2 * s2 / 4.0
                + m3 * l3 * l3 * c23 * s23 / 4.0
                + m3 * l2 * l2 * c2 * s2
                + m3 * l2 * l3 * s23 * c2 / 4.0
                + m3 * l2 * l3 * c23 * s2 / 4.0)
                * qd1
                * qd1
            + m2 * l2 * g * c2 / 2.0
            + m3 * g * l2 * c2
            + m3 * l3 * g * c23 / 2.0,
        (m3 * l3 * l3 * c23 * s23 / 4.0 + m3 * l3 * l2 * s23 * c2 / 4.0) * qd1 * qd1
            + m3 * l3 * l2 * s3 * qd2 * qd2 / 4.0
            + m3 * g * l3 * c23 / 2.0,
    ]
}

/// Fig. 5's inverse dynamics: prescribed `[0, 2]`, actuated `[0, 1]`, free
/// `[1]`; returns the solution `[qdd_free, Q1, Q2]` (`u = [Q1, Q2]`).
#[inline]
pub(crate) fn arm_inverse(
    p: &Arm3,
    q: &[f64; 3],
    qd: &[f64; 3],
    qdd_p: &[f64; 2],
) -> Result<[f64; 3], String> {
    if !(finite(q) && finite(qd) && finite(qdd_p)) {
        return Err("inverse dynamics input not finite".into());
    }
    let m = arm_mass(p, q);
    let h = arm_bias(p, q, qd);
    let mut x = [0.0; 3];
    for r in 0..3 {
        let mut s = -h[r];
        s -= m[r][0] * qdd_p[0];
        s -= m[r][2] * qdd_p[1];
        x[r] = s;
    }
    // the mixed system by columns (fpiac's elimination is column-major)
    let mut a = [
        [m[0][1], m[1][1], m[2][1]],
        [-1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
    ];
    eliminate::<Const<3>>(3, a.as_flattened_mut(), &mut x).map_err(|e| e.to_string())?;
    Ok(x)
}

/// Fig. 5's approximate model (Table 2).
pub(crate) const APPROX_ARM: Arm3 = Arm3 {
    l2: 1.0,
    l3: 2.0,
    m2: 15.0,
    m3: 25.0,
    g: 9.81,
    theta: 60.0,
};

/// The Fig. 5 loop (corrupted arm, FPI-based MRAC), adaptive.
pub struct Fig05 {
    /// Number of cycles of a run.
    pub cycles: usize,
    dt: f64,
    sigma: f64,
    seed: u64,
    rng: GaussianRng,
    noise: [f64; 3],
    gain: f64,
    fc: [f64; 3],
    z: [[f64; 3]; 3],
    kc1: [f64; 1],
    kc3: [f64; 3],
    e_int3: f64,
    delay: [f64; 2],
    q: [f64; 3],
    qd: [f64; 3],
    qdd: [f64; 3],
    exact: Arm3,
    approx: Arm3,
}

/// Columns of a Fig. 5 row.
pub const FIG05_COLUMNS: [&str; 23] = [
    "plant.q[0]",
    "plant.q[1]",
    "plant.q[2]",
    "plant.qd[0]",
    "plant.qd[1]",
    "plant.qd[2]",
    "plant.qdd[0]",
    "plant.qdd[1]",
    "plant.qdd[2]",
    "filter.q[0]",
    "filter.q[1]",
    "filter.q[2]",
    "filter.qd[0]",
    "filter.qd[1]",
    "filter.qd[2]",
    "kinematic_q1.desired[0]",
    "kinematic_q3.desired[0]",
    "desired.u[0]",
    "desired.u[1]",
    "response.u[0]",
    "response.u[1]",
    "deformation.deformed[0]",
    "deformation.deformed[1]",
];

/// Length of Fig. 5's signal buffer in the graph.
pub const FIG05_SIGNALS: usize = 48;

impl Default for Fig05 {
    fn default() -> Self {
        Self::new()
    }
}

impl Fig05 {
    /// The loop with the parameters of `graphs/fig05_corrupted_arm.ron`.
    pub fn new() -> Self {
        let (gain, fc) = filter_coefficients::<3>(1000.0);
        let mut s = Fig05 {
            cycles: 20_000,
            dt: 0.001,
            sigma: 0.0,
            seed: 1,
            rng: GaussianRng::new(1),
            noise: [0.0; 3],
            gain,
            fc,
            z: [[0.0; 3]; 3],
            kc1: kinematic_coefficients([4.0]),
            kc3: kinematic_coefficients([4.0, 4.0, 4.0]),
            e_int3: 0.0,
            delay: [0.0; 2],
            q: [0.0; 3],
            qd: [0.0; 3],
            qdd: [0.0; 3],
            exact: Arm3::exact(),
            approx: APPROX_ARM,
        };
        s.reset();
        s
    }

    /// Back to cycle 0.
    pub fn reset(&mut self) {
        self.rng = GaussianRng::new(self.seed);
        for z in &mut self.noise {
            *z = self.rng.normal();
        }
        self.z = [[0.0; 3]; 3];
        self.e_int3 = 0.0;
        self.delay = [0.0; 2];
        self.q = [0.0; 3];
        self.qd = [0.0; 3];
        self.qdd = [0.0; 3];
    }

    /// Runs every cycle, handing each cycle's signals to `sink`.
    #[inline]
    pub fn run(&mut self, sink: impl FnMut(&Row<23>)) -> Result<(), String> {
        self.cycles::<false>(f64::INFINITY, sink, |_| {})
    }

    /// The loop with what the graph does besides, as
    /// [`Fig13::run_as_graph`] (the layout of `examples/compiled/fig05.rs`:
    /// the ramp's four outputs, the multiplexed and selected accelerations,
    /// both models' `qdd_free`, the angle, the delay and both tracking
    /// errors included).
    #[inline]
    pub fn run_as_graph(
        &mut self,
        limit: f64,
        signals: impl FnMut(&Row<FIG05_SIGNALS>),
    ) -> Result<(), String> {
        self.cycles::<true>(limit, |_| {}, signals)
    }

    #[inline]
    fn cycles<const GRAPH: bool>(
        &mut self,
        limit: f64,
        mut sink: impl FnMut(&Row<23>),
        mut signals: impl FnMut(&Row<FIG05_SIGNALS>),
    ) -> Result<(), String> {
        let dt = self.dt;
        for k in 0..self.cycles {
            let t = k as f64 * dt;
            // nominal: q1_N = t, q3_N = -0.3 (a ramp)
            let nq = [0.0 + 1.0 * t, -0.3 + 0.0 * t];
            let nqd = [1.0, 0.0];
            let nqdd = [0.0, 0.0];
            // noise, order-3 chain filter
            let mut qo = [0.0; 3];
            for i in 0..3 {
                qo[i] = if self.sigma == 0.0 {
                    self.q[i]
                } else {
                    self.q[i] + self.sigma * self.noise[i]
                };
            }
            let f = filter_step(&self.z, self.gain, &self.fc, &qo, dt);
            // kinematic blocks: Eq. 9a on q1, Eq. 9b on q3
            let mut d1 = nqdd[0];
            d1 += self.kc1[0] * (nqd[0] - f[1][0]);
            let mut d3 = nqdd[1];
            d3 += self.kc3[0] * self.e_int3;
            d3 += self.kc3[1] * (nq[1] - f[0][2]);
            d3 += self.kc3[2] * (nqd[1] - f[1][2]);
            // the two approximate models
            let x_des = arm_inverse(&self.approx, &f[0], &f[1], &[d1, d3])?;
            let x_resp = arm_inverse(&self.approx, &f[0], &f[1], &[self.qdd[0], self.qdd[2]])?;
            let (u_des, u_resp) = ([x_des[1], x_des[2]], [x_resp[1], x_resp[2]]);
            // abstract rotation (warm-up: one cycle of pass-through)
            let (deformed, angle) = if k < 1 {
                (u_des, 0.0)
            } else {
                let (c, phi) = rotate::<2, 3>(1e4, 0.9, &u_des, &self.delay, &u_resp)?;
                ([c[0], c[1]], phi)
            };
            sink(&[
                self.q[0],
                self.q[1],
                self.q[2],
                self.qd[0],
                self.qd[1],
                self.qd[2],
                self.qdd[0],
                self.qdd[1],
                self.qdd[2],
                f[0][0],
                f[0][1],
                f[0][2],
                f[1][0],
                f[1][1],
                f[1][2],
                d1,
                d3,
                u_des[0],
                u_des[1],
                u_resp[0],
                u_resp[1],
                deformed[0],
                deformed[1],
            ]);
            if GRAPH {
                let s = [
                    nq[0],
                    nq[1],
                    nqd[0],
                    nqd[1],
                    nqdd[0],
                    nqdd[1],
                    0.0,
                    0.0,
                    self.q[0],
                    self.q[1],
                    self.q[2],
                    self.qd[0],
                    self.qd[1],
                    self.qd[2],
                    self.qdd[0],
                    self.qdd[1],
                    self.qdd[2],
                    qo[0],
                    qo[1],
                    qo[2],
                    f[0][0],
                    f[0][1],
                    f[0][2],
                    f[1][0],
                    f[1][1],
                    f[1][2],
                    f[2][0],
                    f[2][1],
                    f[2][2],
                    d1,
                    d3,
                    d1,
                    d3,
                    u_des[0],
                    u_des[1],
                    x_des[0],
                    self.qdd[0],
                    self.qdd[2],
                    u_resp[0],
                    u_resp[1],
                    x_resp[0],
                    deformed[0],
                    deformed[1],
                    angle,
                    self.delay[0],
                    self.delay[1],
                    nqd[0] - self.qd[0],
                    nq[1] - self.q[2],
                ];
                if !fpiac::engine::all_below(&s, limit) {
                    return Err(format!("cycle {k}: a signal not below the limit"));
                }
                signals(&s);
            }
            // updates
            for z in &mut self.noise {
                *z = self.rng.normal();
            }
            for i in 0..3 {
                for j in 0..3 {
                    self.z[i][j] = f[j][i];
                }
            }
            self.e_int3 += dt * (nq[1] - f[0][2]);
            self.delay = deformed;
            // plant: M qdd = B u - h, explicit Euler
            if !finite(&deformed) {
                return Err(format!("cycle {k}: plant input not finite"));
            }
            let mut m = arm_mass(&self.exact, &self.q);
            let h = arm_bias(&self.exact, &self.q, &self.qd);
            let mut acc = [-h[0], -h[1], -h[2]];
            acc[0] += deformed[0];
            acc[1] += deformed[1];
            // M is symmetric: its rows are its columns
            eliminate::<Const<3>>(3, m.as_flattened_mut(), &mut acc).map_err(|e| e.to_string())?;
            if !finite(&acc) {
                return Err(format!("cycle {k}: acceleration not finite"));
            }
            for i in 0..3 {
                self.q[i] += dt * self.qd[i];
                self.qd[i] += dt * acc[i];
            }
            if !(finite(&self.q) && finite(&self.qd)) {
                return Err(format!("cycle {k}: state not finite"));
            }
            self.qdd = acc;
        }
        Ok(())
    }
}
