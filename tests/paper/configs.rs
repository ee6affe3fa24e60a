//! Every figure configuration of the golden files: a graph and its
//! overrides (also run compiled by `tests/compiled.rs`).

/// A figure configuration: a graph file plus `--set` overrides.
pub struct Config {
    /// Name of the golden file (`tests/golden/<name>.csv`).
    pub name: &'static str,
    /// The graph under `graphs/`.
    pub graph: &'static str,
    /// `BLOCK.PARAM=VALUE` overrides, as on the command line.
    pub set: &'static [&'static str],
}

const FIG13: &str = "fig13_springs_affine";
const FIG26: &str = "fig26_springs_complex";
const FIG05: &str = "fig05_corrupted_arm";
const OFF: &str = "deformation.adaptive=false";
const FIG05_FAST: &str = "fig05_corrupted_arm_fast";
const FIG05_GENERAL: &str = "fig05_corrupted_arm_general";
const FIG26_MEASURED_JERK: &str = "fig26_springs_complex_measured_jerk";
const FIG26_JERK_DIFFERENCE: &str = "fig26_springs_complex_measured_jerk_difference";
const LAMBDA8: [&str; 2] = [
    "kinematic_q1.poles=[8.0]",
    "kinematic_q3.poles=[8.0,8.0,8.0]",
];

/// Every simulation of the paper (and Figs. 1 and 3, which it only draws).
pub const CONFIGS: &[Config] = &[
    Config {
        name: "fig01",
        graph: "fig01_fpiac_arm",
        set: &[],
    },
    Config {
        name: "fig03",
        graph: "fig03_fpi_mrac_arm",
        set: &[],
    },
    Config {
        name: "fig06_07_lambda4",
        graph: FIG05,
        set: &[],
    },
    Config {
        name: "fig08_09_lambda8",
        graph: FIG05,
        set: &LAMBDA8,
    },
    Config {
        name: "fig10_11_noise",
        graph: FIG05,
        set: &["noise.sigma=1e-5"],
    },
    Config {
        name: "fig14_a7_nonadaptive",
        graph: FIG13,
        set: &[OFF],
    },
    Config {
        name: "fig15_17_a7",
        graph: FIG13,
        set: &[],
    },
    Config {
        name: "fig18_20_a5",
        graph: FIG13,
        set: &["desired.a=5.0"],
    },
    Config {
        name: "fig18_20_a5_nonadaptive",
        graph: FIG13,
        set: &["desired.a=5.0", OFF],
    },
    Config {
        name: "fig21_23_a04",
        graph: FIG13,
        set: &["desired.a=0.4"],
    },
    Config {
        name: "fig21_23_a04_nonadaptive",
        graph: FIG13,
        set: &["desired.a=0.4", OFF],
    },
    Config {
        name: "fig24_noise_nonadaptive",
        graph: FIG13,
        set: &["noise.sigma=1e-6", OFF],
    },
    Config {
        name: "fig25_noise",
        graph: FIG13,
        set: &["noise.sigma=1e-6"],
    },
    Config {
        name: "fig27_29_complex",
        graph: FIG26,
        set: &[],
    },
    Config {
        name: "fig27_29_complex_nonadaptive",
        graph: FIG26,
        set: &[OFF],
    },
    Config {
        name: "fig30_complex_noise",
        graph: FIG26,
        set: &["noise.sigma=1e-6"],
    },
    // The open claims (docs/REPRODUCTION.md, "The open claims, settled"):
    // Fig. 5 with qd1_N = 3 rad/s, where only the adaptive controller holds
    // (the non-adaptive run is a run-time fault, asserted in claims.rs) ...
    Config {
        name: "fig05_fast_qd1_3",
        graph: FIG05_FAST,
        set: &[],
    },
    // ... Fig. 5 with a sinusoidal q3_N = -0.3 + 0.3 sin(1.5 t) rad ...
    Config {
        name: "fig05_general_q3_sine",
        graph: FIG05_GENERAL,
        set: &["sine.amplitude=[0.0,0.3]", "sine.omega=[1.0,1.5]"],
    },
    // ... and Fig. 26 with the response jerk from the filter (Figs. 27-30).
    Config {
        name: "fig27_29_complex_measured_jerk",
        graph: FIG26_MEASURED_JERK,
        set: &[],
    },
    Config {
        name: "fig30_complex_measured_jerk_noise",
        graph: FIG26_MEASURED_JERK,
        set: &["noise.sigma=1e-6"],
    },
    // ... or from the backward difference of the filtered acceleration.
    Config {
        name: "fig27_29_complex_jerk_difference",
        graph: FIG26_JERK_DIFFERENCE,
        set: &[],
    },
    Config {
        name: "fig30_complex_jerk_difference_noise",
        graph: FIG26_JERK_DIFFERENCE,
        set: &["noise.sigma=1e-6"],
    },
];
