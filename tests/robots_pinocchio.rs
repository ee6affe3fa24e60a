//! `scripts/check_pinocchio.py`: `fpiac dynamics --regressor` against
//! Pinocchio (the reference library) on the robots under `robots/`,
//! hundreds of random states, 1e-9 relative: `M`, `h`, `g`, `C`, the
//! regressor `Y` at `v = qd`, `theta`, and `Y theta` at a random `v`. It runs when `python3` can import `pinocchio`
//! (`.ci/run` installs it, and under `CI=true` its absence is a failure);
//! elsewhere the test says that it did not run.

use std::process::Command;

fn pinocchio_available() -> bool {
    Command::new("python3")
        .args(["-c", "import pinocchio, numpy"])
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn fpiac_dynamics_matches_pinocchio_on_the_shipped_robots() {
    if !pinocchio_available() {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true but python3 cannot import pinocchio: .ci/run must install it (pip install pin)"
        );
        eprintln!("not run: python3 cannot import pinocchio (pip install pin)");
        return;
    }
    let o = Command::new("python3")
        .args([
            "scripts/check_pinocchio.py",
            env!("CARGO_BIN_EXE_fpiac"),
            "--states",
            "100",
        ])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    eprintln!("{out}{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "the Pinocchio check failed:\n{out}");
    let summary = out.lines().last().unwrap_or_default();
    assert!(
        summary.contains("5 robots, 1000 states")
            && ["M ", "h ", "g ", "C ", "Y ", "theta ", "Y theta "]
                .iter()
                .all(|k| summary.contains(k))
            && summary.ends_with(": ok"),
        "{summary}"
    );
}
