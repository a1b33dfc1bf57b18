//! Any bytes as a C3D file (every processor type and number format the header can name): an
//! error or trajectories, never a panic; what it gives is whole and within range.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Ok(read) = markers::c3d::parse(data, Path::new(mocap_fuzz::INPUT), None) {
        mocap_fuzz::check_markers(&read);
    }
});
