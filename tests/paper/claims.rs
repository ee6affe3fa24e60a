//! The paper's claims (docs/SPECIFICATION.md §6) as assertions on measured signals. The
//! measured numbers are in `docs/REPRODUCTION.md`; the bounds here are the
//! paper's ("about") ranges with the slack stated at each assertion.

use super::{range, run, window};
use fpiac::engine::SignalLog;

const FIG13: &str = "fig13_springs_affine";
const FIG26: &str = "fig26_springs_complex";
const FIG05: &str = "fig05_corrupted_arm";
const OFF: &str = "deformation.adaptive=false";

/// RMS of `nominal - plant.q[1]` (the springs' tracking error) for t >= 3 s.
fn springs_rms_error(log: &SignalLog) -> f64 {
    let n = window(log, "nominal.q[0]", 3.0, f64::INFINITY);
    let q = window(log, "plant.q[1]", 3.0, f64::INFINITY);
    (n.iter().zip(&q).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / n.len() as f64).sqrt()
}

/// Largest steady-state (10 s <= t < 20 s) errors of qd1 and q3 on the
/// corrupted arm.
fn arm_errors(log: &SignalLog) -> (f64, f64) {
    let qd1 = window(log, "plant.qd[0]", 10.0, 20.0);
    let q3 = window(log, "plant.q[2]", 10.0, 20.0);
    (
        qd1.iter().map(|v| (v - 1.0).abs()).fold(0.0, f64::max),
        q3.iter().map(|v| (v + 0.3).abs()).fold(0.0, f64::max),
    )
}

/// Mean absolute change of a signal from cycle to cycle, t >= 3 s: how
/// hectic it is.
fn jitter(log: &SignalLog, name: &str) -> f64 {
    let v = window(log, name, 3.0, f64::INFINITY);
    v.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>() / (v.len() - 1) as f64
}

#[test]
fn fig13_forces_after_the_transient_are_the_papers_ranges() {
    // paper: affine force about [-120, -30] N, applied force about [-120, 5] N
    // after the transient; allowed: 10 N beyond either end
    for a in ["desired.a=7.0", "desired.a=5.0"] {
        let (log, fault) = run(FIG13, &[a]);
        assert!(fault.is_none());
        let (lo, hi) = range(&window(&log, "desired.u[0]", 3.0, 10.0));
        assert!(
            lo >= -130.0 && hi <= -20.0,
            "{a}: affine force [{lo}, {hi}]"
        );
        assert!(
            lo <= -110.0 && hi >= -40.0,
            "{a}: affine force [{lo}, {hi}] too narrow"
        );
        let (lo, hi) = range(&window(&log, "deformation.deformed[0]", 3.0, 10.0));
        assert!(
            lo >= -130.0 && hi <= 15.0,
            "{a}: applied force [{lo}, {hi}]"
        );
        assert!(
            lo <= -110.0 && hi >= -5.0,
            "{a}: applied force [{lo}, {hi}] too narrow"
        );
    }
}

#[test]
fn fig13_adaptivity_narrows_the_first_second_force_range() {
    // paper, A = 7: [-4000, 4500] N without, [-3000, 2500] N with adaptivity
    for a in ["desired.a=7.0", "desired.a=5.0"] {
        let (with, _) = run(FIG13, &[a]);
        let (without, _) = run(FIG13, &[a, OFF]);
        let (l1, h1) = range(&window(&with, "deformation.deformed[0]", 0.0, 1.0));
        let (l0, h0) = range(&window(&without, "deformation.deformed[0]", 0.0, 1.0));
        assert!(
            h1 - l1 < 0.85 * (h0 - l0),
            "{a}: with [{l1}, {h1}], without [{l0}, {h0}]"
        );
        assert!(l1 > l0 && h1 < h0, "{a}: both ends narrower");
    }
}

#[test]
fn fig13_negative_and_too_small_a_diverge_with_a_runtime_error() {
    for a in ["desired.a=-1.0", "desired.a=0.1"] {
        let (log, fault) = run(FIG13, &[a]);
        let fault = fault.unwrap_or_else(|| panic!("{a} did not diverge"));
        assert_eq!(fault.block, "plant", "{a}");
        assert!(
            fault
                .message
                .contains("is not positive: the logarithmic spring (Eq. 11) is undefined"),
            "{a}: {fault}"
        );
        // the plant fails in its update: the outputs of the faulty cycle were
        // computed and recorded, the state was not advanced
        assert_eq!(
            log.rows(),
            fault.cycle + 1,
            "{a}: every computed cycle is kept"
        );
        for r in 0..log.rows() {
            assert!(
                log.row(r).iter().all(|v| v.is_finite()),
                "{a}: no NaN in row {r}"
            );
        }
    }
}

#[test]
fn fig13_small_a_is_hectic_but_tracks_slightly_better_with_adaptivity() {
    let (with, _) = run(FIG13, &["desired.a=0.4"]);
    let (without, _) = run(FIG13, &["desired.a=0.4", OFF]);
    let (e1, e0) = (springs_rms_error(&with), springs_rms_error(&without));
    assert!(e1 < e0, "rms error with {e1}, without {e0}");
    let (j1, j0) = (
        jitter(&with, "deformation.deformed[0]"),
        jitter(&without, "deformation.deformed[0]"),
    );
    assert!(j1 > 1.5 * j0, "force jitter with {j1}, without {j0}");
    // and the MRAC illusion: affine and response forces stay close
    let d = window(&with, "desired.u[0]", 3.0, 10.0);
    let r = window(&with, "response.u[0]", 3.0, 10.0);
    let f = window(&with, "deformation.deformed[0]", 3.0, 10.0);
    let gap = |a: &[f64], b: &[f64]| {
        a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum::<f64>() / a.len() as f64
    };
    assert!(
        gap(&d, &r) < 0.5 * gap(&d, &f),
        "illusion gap {} vs {}",
        gap(&d, &r),
        gap(&d, &f)
    );
}

#[test]
fn fig13_noise_makes_the_force_chaotic_but_keeps_tracking() {
    let (clean, _) = run(FIG13, &[]);
    let (noisy, fault) = run(FIG13, &["noise.sigma=1e-6"]);
    assert!(fault.is_none());
    let (jc, jn) = (
        jitter(&clean, "deformation.deformed[0]"),
        jitter(&noisy, "deformation.deformed[0]"),
    );
    assert!(jn > 100.0 * jc, "force jitter clean {jc}, noisy {jn}");
    let (ec, en) = (springs_rms_error(&clean), springs_rms_error(&noisy));
    assert!(en < 1.1 * ec, "rms tracking error clean {ec}, noisy {en}");
}

#[test]
fn fig26_complex_model_tracks_like_the_affine_one() {
    let (affine, _) = run(FIG13, &[]);
    let (complex, fault) = run(FIG26, &[]);
    assert!(fault.is_none());
    let (ea, ec) = (springs_rms_error(&affine), springs_rms_error(&complex));
    assert!(
        ec < 2.0 * ea && ea < 2.0 * ec,
        "rms affine {ea}, complex {ec}"
    );
}

#[test]
fn fig26_complex_model_with_noise_has_a_noisy_reference_force() {
    // The paper: with noise the complex model gives no clear MRAC illusion,
    // its reference forces being very noisy. Measured here: the desired
    // force of Eq. 19 jumps by hundreds of N per cycle under 1e-6 m noise
    // (against below 1 N without), yet the run stays bounded.
    let (clean, _) = run(FIG26, &[]);
    let (noisy, fault) = run(FIG26, &["noise.sigma=1e-6"]);
    assert!(fault.is_none());
    let (jc, jn) = (
        jitter(&clean, "desired.u[0]"),
        jitter(&noisy, "desired.u[0]"),
    );
    assert!(
        jc < 1.0 && jn > 100.0,
        "desired force jitter clean {jc}, noisy {jn}"
    );
}

#[test]
fn fig05_adaptivity_is_essential_and_larger_lambda_is_better() {
    let (l4, _) = run(FIG05, &[]);
    let (off, _) = run(FIG05, &[OFF]);
    let (l8, _) = run(
        FIG05,
        &[
            "kinematic_q1.poles=[8.0]",
            "kinematic_q3.poles=[8.0,8.0,8.0]",
        ],
    );
    let (a, n, b) = (arm_errors(&l4), arm_errors(&off), arm_errors(&l8));
    assert!(n.0 > 10.0 * a.0, "qd1 error with {} without {}", a.0, n.0);
    assert!(n.1 > 10.0 * a.1, "q3 error with {} without {}", a.1, n.1);
    assert!(b.0 < a.0 && b.1 < a.1, "Lambda 8 {b:?} vs Lambda 4 {a:?}");
}

#[test]
fn fig05_tolerates_noise_of_1e5_rad() {
    let (clean, _) = run(FIG05, &[]);
    let (noisy, fault) = run(FIG05, &["noise.sigma=1e-5"]);
    assert!(fault.is_none());
    let (c, n) = (arm_errors(&clean), arm_errors(&noisy));
    assert!(
        n.0 < 2.0 * c.0 && n.1 < 2.0 * c.1,
        "clean {c:?} noisy {n:?}"
    );
}

// ---- The open claims, settled (docs/REPRODUCTION.md) ----

const FIG05_FAST: &str = "fig05_corrupted_arm_fast";
const FIG05_GENERAL: &str = "fig05_corrupted_arm_general";
const FIG26_MEASURED_JERK: &str = "fig26_springs_complex_measured_jerk";
const FIG26_JERK_DIFFERENCE: &str = "fig26_springs_complex_measured_jerk_difference";
const NOISE: &str = "noise.sigma=1e-6";

/// Largest |nominal - realised| of qd1 and q3 for `t0 <= t < t1`, from the
/// graphs' `tracking_error_*` helpers (valid for any nominal motion).
fn arm_tracking_errors(log: &SignalLog, t0: f64, t1: f64) -> (f64, f64) {
    let max_abs = |name| {
        window(log, name, t0, t1)
            .iter()
            .map(|v| v.abs())
            .fold(0.0, f64::max)
    };
    (
        max_abs("tracking_error_qd1.y[0]"),
        max_abs("tracking_error_q3.y[0]"),
    )
}

/// Duration of the initial swinging: the last time before 3 s at which
/// `name` changes by more than `threshold` from one cycle to the next.
fn swing_end(log: &SignalLog, name: &str, threshold: f64) -> f64 {
    let v = window(log, name, 0.0, 3.0);
    let t = log.time();
    (1..v.len())
        .filter(|&k| (v[k] - v[k - 1]).abs() > threshold)
        .map(|k| t[k])
        .fold(0.0, f64::max)
}

#[test]
fn fig05_general_graph_with_zero_sine_is_fig05_bit_for_bit() {
    let (fig05, _) = run(FIG05, &[]);
    let (general, fault) = run(FIG05_GENERAL, &[]);
    assert!(fault.is_none());
    for c in [
        "plant.q[0]",
        "plant.q[1]",
        "plant.q[2]",
        "plant.qd[0]",
        "deformation.deformed[0]",
        "deformation.deformed[1]",
        "deformation.angle[0]",
    ] {
        assert_eq!(fig05.column(c), general.column(c), "{c}");
    }
}

#[test]
fn fig05_fast_rotation_diverges_without_adaptivity_and_holds_with_it() {
    // qd1_N = 3 rad/s (instead of 1), q3_N = -0.3 rad, Table 2's settings.
    let (with, fault) = run(FIG05_FAST, &[]);
    assert!(fault.is_none(), "{fault:?}");
    let (qd1, q3) = arm_tracking_errors(&with, 10.0, 20.0);
    assert!(qd1 < 1e-2 && q3 < 1e-3, "adaptive: qd1 {qd1}, q3 {q3}");

    let (without, fault) = run(FIG05_FAST, &[OFF]);
    let fault = fault.expect("the non-adaptive controller did not diverge");
    assert_eq!(fault.block, "plant");
    assert!(fault.message.contains("is not finite"), "{fault}");
    // it holds for a while (the errors stay far above the adaptive ones
    // but bounded), then axle 2 whirls up: an escape, not a slow drift
    let t_fault = without.time()[without.rows() - 1];
    assert!(t_fault > 10.0 && t_fault < 20.0, "fault at {t_fault} s");
    let (qd1_n, q3_n) = arm_tracking_errors(&without, 3.0, t_fault - 1.0);
    assert!(
        qd1_n > 10.0 * qd1 && qd1_n < 1.0,
        "non-adaptive qd1 {qd1_n}"
    );
    assert!(q3_n > 10.0 * q3 && q3_n < 0.5, "non-adaptive q3 {q3_n}");
    let (_, q3_end) = arm_tracking_errors(&without, t_fault - 0.05, t_fault);
    assert!(q3_end > 1.0, "q3 error before the fault {q3_end}");
}

#[test]
fn fig05_paper_default_rate_stays_bounded_without_adaptivity() {
    // the boundary of the claim: at qd1_N = 1 rad/s (docs/SPECIFICATION.md §5) the
    // non-adaptive run does not diverge in 20 s (docs/REPRODUCTION.md)
    let (without, fault) = run(FIG05_GENERAL, &[OFF]);
    assert!(fault.is_none(), "{fault:?}");
    let (qd1, q3) = arm_tracking_errors(&without, 10.0, 20.0);
    assert!(qd1 < 0.2 && q3 < 0.1, "qd1 {qd1}, q3 {q3}");
}

#[test]
fn fig26_measured_jerk_only_the_response_force_changes() {
    // noise-free, the filter's third derivative is a delayed version of
    // the exact jerk: the run tracks like Fig. 26's
    let (exact, _) = run(FIG26, &[]);
    let (measured, fault) = run(FIG26_MEASURED_JERK, &[]);
    assert!(fault.is_none());
    let (e0, e1) = (springs_rms_error(&exact), springs_rms_error(&measured));
    assert!((e1 - e0).abs() < 0.05 * e0, "rms exact {e0}, measured {e1}");
    let (lo, hi) = range(&window(&measured, "deformation.deformed[0]", 3.0, 10.0));
    assert!(lo > -130.0 && hi < 15.0, "applied after 3 s [{lo}, {hi}]");
}

#[test]
fn fig15_29_affine_model_shortens_the_swinging_under_table4_lambdas() {
    // Table 4: lambda_a = 0.9 for the affine model, 0.05 for the complex one.
    let (affine, _) = run(FIG13, &[]);
    let (complex, _) = run(FIG26, &[]);
    let (measured, _) = run(FIG26_MEASURED_JERK, &[]);
    let swing = |log: &SignalLog| swing_end(log, "plant.qdd[0]", 1.0);
    let (sa, sc, sm) = (swing(&affine), swing(&complex), swing(&measured));
    assert!(
        sa < 0.6 * sc && sa < 0.6 * sm,
        "swinging of q1 ends at {sa} s (affine), {sc} s (complex), {sm} s (measured jerk)"
    );
    // but not its amplitude: the affine model's first-second force range
    // is the widest
    let span = |log: &SignalLog| {
        let (lo, hi) = range(&window(log, "deformation.deformed[0]", 0.0, 1.0));
        hi - lo
    };
    assert!(span(&affine) > 2.0 * span(&measured) && span(&measured) > span(&complex));
    // with one lambda_a for both (0.2, where both are stable) it reverses
    let (affine, fault) = run(FIG13, &["deformation.lambda_a=0.2"]);
    assert!(fault.is_none());
    let (measured, fault) = run(FIG26_MEASURED_JERK, &["deformation.lambda_a=0.2"]);
    assert!(fault.is_none());
    let (sa, sm) = (swing(&affine), swing(&measured));
    assert!(
        sa > 5.0 * sm,
        "lambda_a = 0.2: affine {sa} s, measured {sm} s"
    );
}

#[test]
fn fig30_measured_jerk_makes_the_complex_model_the_noise_sensitive_one() {
    let (affine, _) = run(FIG13, &[NOISE]);
    let (measured, fault) = run(FIG26_MEASURED_JERK, &[NOISE]);
    assert!(fault.is_none());
    let (clean, _) = run(FIG26_MEASURED_JERK, &[]);
    // tracking survives the noise
    let (ec, en) = (springs_rms_error(&clean), springs_rms_error(&measured));
    assert!(en < 1.1 * ec, "rms clean {ec}, noisy {en}");
    // "the response force has huge noise": no MRAC illusion for the complex
    // model, whose response force jumps far more than its desired force;
    // the affine model's response is as calm as its desired force
    let ratio = |log: &SignalLog| jitter(log, "response.u[0]") / jitter(log, "desired.u[0]");
    assert!(ratio(&measured) > 10.0, "complex {}", ratio(&measured));
    assert!(ratio(&affine) < 2.0, "affine {}", ratio(&affine));
    assert!(jitter(&measured, "response.u[0]") > 5.0 * jitter(&affine, "response.u[0]"));
    // "the exerted forces are not too high" at Table 4's lambda_a = 0.05
    let (lm, hm) = range(&window(&measured, "deformation.deformed[0]", 3.0, 10.0));
    let (la, ha) = range(&window(&affine, "deformation.deformed[0]", 3.0, 10.0));
    assert!(
        hm - lm < 0.5 * (ha - la),
        "measured [{lm}, {hm}], affine [{la}, {ha}]"
    );
    // at one lambda_a for both the complex model's applied force is the
    // noisier one by far; with the exact jerk of docs/SPECIFICATION.md §5 it is the calmer one
    let l02 = "deformation.lambda_a=0.2";
    let (affine, _) = run(FIG13, &[NOISE, l02]);
    let (measured, fault) = run(FIG26_MEASURED_JERK, &[NOISE, l02]);
    assert!(fault.is_none());
    let (exact, _) = run(FIG26, &[NOISE, l02]);
    let applied = |log: &SignalLog| jitter(log, "deformation.deformed[0]");
    assert!(applied(&measured) > 5.0 * applied(&affine));
    assert!(applied(&exact) < applied(&affine));
}

#[test]
fn fig26_measured_jerk_needs_a_small_lambda_a() {
    // stable for lambda_a <= 0.25, a run-time fault from 0.3 on
    let (_, fault) = run(FIG26_MEASURED_JERK, &["deformation.lambda_a=0.25"]);
    assert!(fault.is_none(), "{fault:?}");
    let (_, fault) = run(FIG26_MEASURED_JERK, &["deformation.lambda_a=0.3"]);
    assert!(fault.is_some());
}

#[test]
fn fig30_both_measured_jerk_wirings_agree_at_table4_lambda_a() {
    // the filter's qddd and the backward difference of the filtered qdd2
    // give the same noise picture at lambda_a = 0.05 (within 10 %)
    let (qddd, _) = run(FIG26_MEASURED_JERK, &[NOISE]);
    let (difference, fault) = run(FIG26_JERK_DIFFERENCE, &[NOISE]);
    assert!(fault.is_none());
    for name in ["response.u[0]", "deformation.deformed[0]"] {
        let (a, b) = (jitter(&qddd, name), jitter(&difference, name));
        assert!((a - b).abs() < 0.1 * a, "{name}: qddd {a}, difference {b}");
    }
    // the difference wiring is stable only up to lambda_a = 0.15
    let (_, fault) = run(FIG26_JERK_DIFFERENCE, &["deformation.lambda_a=0.15"]);
    assert!(fault.is_none(), "{fault:?}");
    let (_, fault) = run(FIG26_JERK_DIFFERENCE, &["deformation.lambda_a=0.2"]);
    assert!(fault.is_some());
}
