//! Any byte string as the command line's values for one of the
//! repository's graphs: the first byte picks the graph, each further line
//! is `set PATH=VALUE` (a `--set`), `grid SPEC` (a `--grid`) or
//! `dt VALUE` / `duration VALUE`. The graph is loaded with the sets and
//! options as `fpiac run` loads it, then the grid made and checked as
//! `fpiac sweep` does, and its first, middle and last points applied,
//! built and run for 20 cycles.

use fpiac::engine::Graph;
use fpiac::sweep::{Axis, Grid};

/// The graphs an input can pick, relative to the repository.
pub const GRAPHS: [&str; 6] = [
    "graphs/fig13_springs_affine.ron",
    "graphs/fig01_fpiac_arm.ron",
    "graphs/continuous_fig13.ron",
    "graphs/demo_pid.ron",
    "graphs/ur5_fpiac.ron",
    "graphs/control/gain_schedule.ron",
];

/// Runs one input; whether a grid point was built and ran.
pub fn run(data: &[u8]) -> bool {
    let Some((&pick, rest)) = data.split_first() else {
        return false;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return false;
    };
    let path = super::scratch::repository().join(GRAPHS[usize::from(pick) % GRAPHS.len()]);
    let (mut sets, mut grids, mut dt, mut duration) = (Vec::new(), Vec::new(), None, None);
    for line in text.lines() {
        if let Some(s) = line.strip_prefix("set ") {
            sets.push(s.to_string());
        } else if let Some(g) = line.strip_prefix("grid ") {
            grids.push(g);
        } else if let Some(v) = line.strip_prefix("dt ") {
            dt = v.trim().parse::<f64>().ok();
        } else if let Some(v) = line.strip_prefix("duration ") {
            duration = v.trim().parse::<f64>().ok();
        }
    }
    let mut axes = Vec::new();
    for g in grids {
        match Axis::parse(g) {
            Ok(a) => axes.push(a),
            Err(e) => {
                let _ = e.to_string();
                return false;
            }
        }
    }
    let (grid, plain) = match Grid::new(axes, &sets) {
        Ok(g) => g,
        Err(e) => {
            let _ = e.to_string();
            return false;
        }
    };
    let graph = match Graph::load_with(&path, &plain, duration, dt) {
        Ok(g) => g,
        Err(e) => {
            let _ = e.to_string();
            return false;
        }
    };
    if let Err(e) = grid.check(&graph) {
        let _ = e.to_string();
        return false;
    }
    let n = grid.len();
    if n == 0 {
        return false;
    }
    let mut ran = false;
    for index in [0, n / 2, n - 1] {
        let _ = grid.settings(index);
        match grid.apply(&graph, index) {
            Ok(g) => ran |= super::load_run::build_and_run(g, 20),
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
    ran
}
