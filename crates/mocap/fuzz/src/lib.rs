//! What every fuzz target shares: the 1 GiB allocation cap. The targets are built without a
//! sanitizer for speed (the readers have no unsafe code), so the cap that `-malloc_limit_mb` would
//! need ASan for is enforced here: any single allocation over 1 GiB aborts, which libFuzzer
//! reports as a crash with the input. Linked into every target, this allocator is the global one.

use std::alloc::{GlobalAlloc, Layout, System};

const ALLOCATION_LIMIT: usize = 1 << 30;

struct Capped;

// SAFETY: forwards to the system allocator unchanged, after refusing oversized requests.
unsafe impl GlobalAlloc for Capped {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.size() > ALLOCATION_LIMIT {
            std::process::abort();
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > ALLOCATION_LIMIT {
            std::process::abort();
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Capped = Capped;

/// A path for error messages; the readers never open it.
pub const INPUT: &str = "fuzz-input";

/// What any marker file the readers accept must hold: a positive rate, one finite time per
/// frame, and every position either a gap or finite within the readers' ±1 km.
pub fn check_markers(read: &markers::Markers) {
    assert!(
        read.rate.is_finite() && read.rate > 0.0,
        "rate {}",
        read.rate
    );
    assert!(read.times.iter().all(|t| t.is_finite()), "finite times");
    for frame in 0..read.frame_count() {
        let positions = read.frame(frame);
        assert_eq!(positions.len(), read.names.len(), "one position per marker");
        for p in positions {
            let known = p
                .to_array()
                .iter()
                .all(|c| f64::from(c.abs()) <= markers::MAX_COORDINATE_M);
            assert!(markers::data::is_gap(*p) || known, "frame {frame}: {p:?}");
        }
    }
}
