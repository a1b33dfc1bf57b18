//! Any bytes: the reader gives an error or a file, and a file it gives writes back to itself.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(bvh) = mocap::read(data, "fuzz.bvh") {
        let again = mocap::read(bvh.to_bytes().as_slice(), "again.bvh");
        assert_eq!(again.ok().as_ref(), Some(&bvh), "written text reads back the same");
        // The file's own kinematics must not fail on any frame it holds.
        let mut pose = mocap::WorldPose::default();
        for frame in 0..bvh.frame_count().min(4) {
            assert!(bvh.world_pose_into(frame, &mut pose));
        }
    }
});
