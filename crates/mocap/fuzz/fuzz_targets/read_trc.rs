//! Any text as a TRC file: an error or trajectories, never a panic; a file the reader accepts
//! writes back to one it reads again with the same markers and frames.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new(mocap_fuzz::INPUT);
    if let Ok(read) = markers::trc::parse(text, path, None) {
        mocap_fuzz::check_markers(&read);
        let again = markers::trc::parse(&markers::trc::write(&read, "again"), path, None);
        let again = again.expect("written TRC reads back");
        assert_eq!(again.names, read.names, "the same markers");
        assert_eq!(again.times.len(), read.times.len(), "the same frames");
    }
});
