//! Any bytes: the BVH reader gives an error or a file, and a file it gives writes back to itself.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(bvh) = mocap::read(data, mocap_fuzz::INPUT) {
        let again = mocap::read(bvh.to_bytes().as_slice(), "again.bvh");
        assert_eq!(
            again.ok().as_ref(),
            Some(&bvh),
            "written text reads back the same"
        );
    }
});
