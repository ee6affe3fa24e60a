//! The cycle loop does not allocate: a counting global allocator sees no
//! allocation while a built graph runs (recording into the preallocated log
//! included).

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

/// Allocations made while running `path` (built beforehand), with and
/// without recording.
fn allocations_while_running(path: &str) -> (usize, usize) {
    let mut sim = fpiac::engine::Graph::load(path).unwrap().build().unwrap();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    sim.run().unwrap();
    let recorded = ALLOCATIONS.load(Ordering::SeqCst) - before;
    sim.reset();
    sim.set_recording(false);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    sim.run().unwrap();
    let silent = ALLOCATIONS.load(Ordering::SeqCst) - before;
    (recorded, silent)
}

/// One test only: the counter is global, and tests run on parallel threads.
#[test]
fn cycle_loop_does_not_allocate() {
    COUNTED.with(|c| c.set(true));
    // the counter counts
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let v = std::hint::black_box(vec![1u8; 10]);
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > before);
    drop(v);
    // Every graph under graphs/ runs without a single allocation.
    let mut graphs: Vec<_> = std::fs::read_dir("graphs")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    graphs.sort();
    assert!(!graphs.is_empty());
    for g in graphs {
        let (recorded, silent) = allocations_while_running(g.to_str().unwrap());
        assert_eq!(recorded, 0, "{}: allocations while recording", g.display());
        assert_eq!(silent, 0, "{}: allocations without recording", g.display());
    }
}
