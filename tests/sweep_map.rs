//! `--scale` of a stability map: a closed choice, refused with clap's list
//! for a bad value; `log` refused (exit 2) when a value is not positive;
//! each scale draws a different map of the same table.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn out(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fpiac-sweep-map-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A finished 3 x 2 sweep whose rms_error has one large (unstable) value
/// and, when `zero`, a 0.
fn table(dir: &Path, zero: bool) -> PathBuf {
    let mut csv = String::from(
        "index,a,b,status,cycle,time,reason,rms_error,max_error,max_force,max_force_settled,final_angle\n",
    );
    let rms = [if zero { 0.0 } else { 1e-3 }, 2e-3, 3e-3, 4e-3, 5e-3, 1.0];
    for (i, r) in rms.iter().enumerate() {
        let (a, b) = (i % 3, i / 3);
        csv.push_str(&format!("{i},{a}.0,{b}.0,ok,,,,{r},{r},1.0,1.0,0.1\n"));
    }
    let path = dir.join("in.csv");
    std::fs::write(&path, csv).unwrap();
    path
}

fn merge(input: &Path, dir: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fpiac"))
        .args(["sweep", "merge"])
        .arg(input)
        .arg("--out")
        .arg(dir.join("sweep.csv"))
        .args(["--map", "a,b"])
        .args(extra)
        .output()
        .unwrap()
}

/// The texts of an SVG file.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let (_, rest) = t.split_once('>')?;
            Some(rest.split("</text>").next()?.trim().to_string())
        })
        .collect()
}

#[test]
fn a_bad_scale_is_refused_with_the_choices() {
    let dir = out("bad");
    let o = merge(&table(&dir, false), &dir, &["--scale", "cubic"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "error: invalid value 'cubic' for '--scale <SCALE>'\n  [possible values: linear, log, percentile]\n\nFor more information, try '--help'.\n"
    );
}

#[test]
fn a_log_scale_of_a_zero_is_refused() {
    let dir = out("log0");
    let o = merge(&table(&dir, true), &dir, &["--scale", "log"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&o.stderr),
        "error: --scale log: rms_error has a value <= 0 (0); use --scale linear or --scale percentile\n"
    );
    assert!(!dir.join("map_rms_error.png").exists());
}

#[test]
fn each_scale_draws_its_own_map_and_percentile_is_the_default() {
    let dir = out("scales");
    let input = table(&dir, false);
    let mut pngs = Vec::new();
    for scale in [None, Some("percentile"), Some("linear"), Some("log")] {
        let extra: Vec<&str> = scale.map(|s| vec!["--scale", s]).unwrap_or_default();
        let o = merge(&input, &dir, &extra);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        pngs.push(std::fs::read(dir.join("map_rms_error.png")).unwrap());
        let svg = std::fs::read_to_string(dir.join("map_rms_error.svg")).unwrap();
        assert!(svg.contains("sweep: RMS tracking error, rms_error (m or rad)"));
        assert!(svg.contains(&format!(
            "rms_error (m or rad), {} scale",
            scale.unwrap_or("percentile")
        )));
    }
    // the colour bar's six ticks: the values at the 0th, 20th, ... 100th
    // percentiles, or evenly spaced from min to max
    let texts = |extra: &[&str]| {
        merge(&input, &dir, extra);
        texts(&std::fs::read_to_string(dir.join("map_rms_error.svg")).unwrap())
    };
    let p = texts(&[]);
    for t in ["0.001", "0.002", "0.003", "0.004", "0.005", "1"] {
        assert!(p.iter().any(|x| x == t), "percentile: no tick {t} in {p:?}");
    }
    let l = texts(&["--scale", "linear"]);
    for t in ["0.001", "0.201", "0.401", "0.6", "0.8", "1"] {
        assert!(l.iter().any(|x| x == t), "linear: no tick {t} in {l:?}");
    }
    // the axes: a tick at each grid value
    for t in ["0.0", "1.0", "2.0"] {
        assert!(l.iter().any(|x| x == t), "no axis tick {t} in {l:?}");
    }
    assert_eq!(pngs[0], pngs[1], "the default is percentile");
    assert_ne!(pngs[1], pngs[2]);
    assert_ne!(pngs[2], pngs[3]);
    assert_ne!(pngs[1], pngs[3]);
}
