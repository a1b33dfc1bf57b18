//! Any bytes: the reader gives an error or a file, and a file it gives writes back to itself.
//! Built without a sanitizer for speed (the crate has no unsafe code), so the allocation cap
//! that `-malloc_limit_mb` would need ASan for is enforced here: any single allocation over
//! 1 GiB aborts, which libFuzzer reports as a crash with the input.
#![no_main]

use libfuzzer_sys::fuzz_target;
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

fuzz_target!(|data: &[u8]| {
    if let Ok(bvh) = mocap::read(data, "fuzz.bvh") {
        let again = mocap::read(bvh.to_bytes().as_slice(), "again.bvh");
        assert_eq!(again.ok().as_ref(), Some(&bvh), "written text reads back the same");
    }
});
