//! The CSV form of the log (docs/SPECIFICATION.md §8) and its atomic write.

use fpiac::engine::Graph;

#[test]
fn csv_header_and_rows() {
    let mut sim = Graph::load("tests/engine/graphs/feedback_delay.ron")
        .unwrap()
        .build()
        .unwrap();
    sim.run().unwrap();
    let csv = sim.log().to_csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,one.q[0],one.qd[0],one.qdd[0],one.qddd[0],sum.y[0],half.y[0],delay.y[0]"
    );
    assert_eq!(lines.next().unwrap(), "0,1,0,0,0,1,0,0");
    assert_eq!(lines.next().unwrap(), "0.001,1,0,0,0,1.5,0.5,1");
    assert_eq!(csv.lines().count(), 21);
}

#[test]
fn numbers_read_back_exactly() {
    let mut s = String::new();
    for v in [0.1, 1e-7, 123456.789, -2.5e300, 0.0, 1.0 / 3.0] {
        s.clear();
        fpiac::engine::write_number(&mut s, v);
        assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
    }
}

#[test]
fn atomic_write_leaves_no_temporary_file() {
    let dir = std::env::temp_dir().join(format!("fpiac-log-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("signals.csv");
    fpiac::engine::write_atomically(&path, b"t\n0\n").unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "t\n0\n");
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names, ["signals.csv"]);
    // a folder that does not exist: an error, and no file appears
    let missing = dir.join("missing").join("signals.csv");
    assert!(fpiac::engine::write_atomically(&missing, b"x").is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}
