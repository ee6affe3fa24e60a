//! Streaming the log does not allocate in the cycle loop either: a counting
//! global allocator sees no allocation while Fig. 13 runs into a
//! [`StreamLog`] (rows formatted into its preallocated buffer and written to
//! the file whole).

use fpiac::engine::{Graph, StreamLog};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Whether allocations on this thread count: only the test's own thread
    /// does, so the harness's threads (printing while a loaded machine
    /// delays them) cannot make the test fail.
    static COUNTED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn counted() -> bool {
    COUNTED.try_with(|c| c.get()).unwrap_or(false)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if counted() {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if counted() {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_streamed_cycle_loop_does_not_allocate() {
    COUNTED.with(|c| c.set(true));
    let dir = std::env::temp_dir().join(format!("fpiac-alloc-stream-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("signals.csv");
    let mut g = Graph::load("graphs/fig13_springs_affine.ron").unwrap();
    g.duration = 20.0; // 20,000 rows, about 11 MB: several buffer flushes
    let mut sim = g.build().unwrap();
    let columns = sim.recorder().columns().to_vec();
    sim.set_recorder(Box::new(StreamLog::create(&path, columns, 1).unwrap()));
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    sim.run().unwrap();
    let during = ALLOCATIONS.load(Ordering::SeqCst) - before;
    sim.recorder_mut().finish().unwrap();
    assert_eq!(during, 0, "allocations while streaming");
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(size > 2 * fpiac::engine::FLUSH_BYTES as u64, "{size} bytes");
    std::fs::remove_dir_all(&dir).unwrap();
}
