//! Streaming the log does not allocate in the cycle loop either: a counting
//! global allocator sees no allocation while Fig. 13 runs into a
//! [`StreamLog`] (rows formatted into its preallocated buffer and written to
//! the file whole).

use fpiac::engine::{Graph, StreamLog};
#[path = "common/counting.rs"]
mod counting;

use counting::{allocations, count_this_thread};

#[test]
fn the_streamed_cycle_loop_does_not_allocate() {
    count_this_thread();
    let dir = std::env::temp_dir().join(format!("fpiac-alloc-stream-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("signals.csv");
    let mut g = Graph::load("graphs/fig13_springs_affine.ron").unwrap();
    g.duration = Some(20.0); // 20,000 rows, about 11 MB: several buffer flushes
    let mut sim = g.build().unwrap();
    let columns = sim.recorder().columns().to_vec();
    sim.set_recorder(Box::new(StreamLog::create(&path, columns, 1).unwrap()));
    let before = allocations();
    sim.run().unwrap();
    let during = allocations() - before;
    sim.recorder_mut().finish().unwrap();
    assert_eq!(during, 0, "allocations while streaming");
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(size > 2 * fpiac::engine::FLUSH_BYTES as u64, "{size} bytes");
    std::fs::remove_dir_all(&dir).unwrap();
}
