//! Any bytes as a marker file (TRC or C3D, told by content as the program does): an error or
//! trajectories, never a panic; a TRC the reader accepts writes back to a file it reads again.
//! The same 1 GiB allocation cap as read_bvh.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;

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
    let path = Path::new("fuzz");
    if markers::c3d::looks_like_c3d(data) {
        let _ = markers::c3d::parse(data, path, None);
    } else if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(read) = markers::trc::parse(text, path, None) {
            let again = markers::trc::parse(&markers::trc::write(&read, "again"), path, None);
            assert!(again.is_ok(), "written TRC reads back");
        }
    }
});
