//! The robots' golden configurations: a graph and its overrides (also run
//! compiled by `tests/compiled.rs`).

// `tests/compiled.rs` reads the graphs and overrides only
#![allow(dead_code)]

/// A robot configuration: a graph file plus `--set` overrides.
pub struct Config {
    /// Name of the golden file (`tests/golden/<name>.csv`).
    pub name: &'static str,
    /// The graph under `graphs/`.
    pub graph: &'static str,
    /// `BLOCK.PARAM=VALUE` overrides, as on the command line.
    pub set: &'static [&'static str],
    /// What the table of `docs/ROBOTS.md` calls it.
    pub label: &'static str,
}

/// The deformation switched off.
const OFF: &str = "deformation.adaptive=false";

/// Every robot configuration with a golden file.
pub const CONFIGS: &[Config] = &[
    Config {
        name: "robots_ur5_fpiac",
        graph: "ur5_fpiac",
        set: &[],
        label: "UR5, fully actuated, FPIAC (adaptive)",
    },
    Config {
        name: "robots_ur5_fpiac_nonadaptive",
        graph: "ur5_fpiac",
        set: &[OFF],
        label: "UR5, fully actuated, wrong model alone (adaptive=false)",
    },
    Config {
        name: "robots_ur5_fpiac_exact_model",
        graph: "ur5_fpiac",
        set: &["model.model.mass_scale=1.0", "model.model.links={}", OFF],
        label: "UR5, fully actuated, exact model (adaptive=false)",
    },
    Config {
        name: "robots_ur5_passive_wrist",
        graph: "ur5_passive_wrist",
        set: &[],
        label: "UR5, wrist_1 passive, FPI (adaptive)",
    },
    Config {
        name: "robots_ur5_passive_wrist_nonadaptive",
        graph: "ur5_passive_wrist",
        set: &[OFF],
        label: "UR5, wrist_1 passive, wrong model alone (adaptive=false)",
    },
];
