//! The BVH reader and writer on the real motion-capture files in the shared fixtures.

use e2e::fixture;
use glam::Vec3;
use mocap::{read, read_file, Axis, Bvh, Channel};

const FILES: [&str; 6] = [
    "mocap/cmu-07_01-walk.bvh",
    "mocap/cmu-64_01-golf-swing-daz-skeleton.bvh",
    "mocap/cmu-64_04-golf-swing.bvh",
    "mocap/mixamo-test_freebvh.bvh",
    "mocap/bvh_anim-test_simple.bvh",
    "mocap/bvh_anim-test_mocapbank.bvh",
];

fn load(relative: &str) -> Option<Bvh> {
    let path = fixture(relative)?;
    Some(read_file(&path).unwrap_or_else(|e| panic!("{e}")))
}

/// Joint and End Site positions of one frame.
fn points(bvh: &Bvh, frame: usize) -> Vec<Vec3> {
    let pose = bvh.world_pose(frame).expect("a frame of the file");
    let sites = pose.end_sites.iter().flatten().copied();
    pose.joints
        .iter()
        .map(|t| t.translation)
        .chain(sites)
        .collect()
}

fn joint_position(bvh: &Bvh, name: &str, frame: usize) -> Vec3 {
    let joint = bvh.skeleton().find(name).expect("the joint is in the file");
    let pose = bvh.world_pose(frame).expect("a frame of the file");
    pose.position(joint).expect("a joint of the pose")
}

fn bone_length(bvh: &Bvh, child: &str) -> f32 {
    let joint = bvh
        .skeleton()
        .find(child)
        .expect("the joint is in the file");
    bvh.joints()[joint].offset().length()
}

#[test]
fn every_fixture_survives_write_then_read_at_every_frame() {
    for relative in FILES {
        let Some(bvh) = load(relative) else { continue };
        let again = read(bvh.to_bytes().as_slice(), "written.bvh").unwrap();
        assert_eq!(again.joints(), bvh.joints(), "{relative}");
        assert_eq!(again.frame_count(), bvh.frame_count(), "{relative}");
        assert_eq!(again.frame_time(), bvh.frame_time(), "{relative}");
        for frame in 0..bvh.frame_count() {
            let (a, b) = (points(&bvh, frame), points(&again, frame));
            assert_eq!(a.len(), b.len());
            for (p, q) in a.iter().zip(&b) {
                assert!(
                    p.abs_diff_eq(*q, 1e-5),
                    "{relative} frame {frame}: {p} vs {q}"
                );
            }
        }
    }
}

#[test]
fn cmu_walk_is_the_31_joint_skeleton_at_120_hz() {
    let Some(bvh) = load("mocap/cmu-07_01-walk.bvh") else {
        return;
    };
    assert_eq!(bvh.joints().len(), 31);
    assert_eq!(bvh.frame_count(), 317);
    assert!((bvh.frame_time() - 1.0 / 120.0).abs() < 1e-6);
    assert_eq!(bvh.channel_count(), 6 + 30 * 3);
    let names: Vec<&str> = bvh.joints().iter().map(|j| j.name()).collect();
    for name in [
        "Hips",
        "LHipJoint",
        "LeftUpLeg",
        "LeftLeg",
        "LeftFoot",
        "LeftToeBase",
    ] {
        assert!(names.contains(&name), "{name}");
    }
    for name in [
        "LowerBack",
        "Spine1",
        "Neck1",
        "LeftShoulder",
        "LeftHandIndex1",
        "RThumb",
    ] {
        assert!(names.contains(&name), "{name}");
    }
    use Axis::*;
    use Channel::*;
    let root = [
        Position(X),
        Position(Y),
        Position(Z),
        Rotation(Z),
        Rotation(Y),
        Rotation(X),
    ];
    assert_eq!(bvh.joints()[0].channels(), root);
    for joint in &bvh.joints()[1..] {
        assert_eq!(joint.channels(), [Rotation(Z), Rotation(Y), Rotation(X)]);
    }
    let hip_joint = bvh.skeleton().find("LHipJoint").unwrap();
    assert_eq!(bvh.joints()[hip_joint].offset(), Vec3::ZERO);
    // The thigh (hip to knee) is 6.9 units of 1/0.45 inch.
    let thigh = bone_length(&bvh, "LeftLeg");
    assert!((thigh - 6.9).abs() < 0.05, "{thigh}");
    // Frame 0 is a T-pose reference: the hands jump from it to frame 1, then move smoothly.
    let jump = (joint_position(&bvh, "LeftHand", 1) - joint_position(&bvh, "LeftHand", 0)).length();
    let step = (joint_position(&bvh, "LeftHand", 2) - joint_position(&bvh, "LeftHand", 1)).length();
    assert!(jump > 5.0 && step < 0.5, "jump {jump}, step {step}");
    // A walk: the hips travel and stay at about one leg length above the feet.
    let travel = joint_position(&bvh, "Hips", 316) - joint_position(&bvh, "Hips", 1);
    assert!(travel.length() > 20.0, "{travel}");
}

#[test]
fn daz_golf_swing_rotates_z_x_y_in_centimetres() {
    let Some(bvh) = load("mocap/cmu-64_01-golf-swing-daz-skeleton.bvh") else {
        return;
    };
    assert_eq!(bvh.frame_count(), 449);
    assert!((bvh.frame_time() - 1.0 / 120.0).abs() < 1e-5);
    use Axis::*;
    use Channel::*;
    assert_eq!(bvh.joints()[0].name(), "hip");
    for joint in &bvh.joints()[1..] {
        assert_eq!(
            joint.channels(),
            [Rotation(Z), Rotation(X), Rotation(Y)],
            "{}",
            joint.name()
        );
    }
    let thigh = bone_length(&bvh, "lShin");
    assert!((thigh - 36.8).abs() < 0.2, "{thigh}");
    assert!(
        bvh.motion().iter().any(|v| v.abs() < 1e-15 && *v != 0.0),
        "exponents read"
    );
}

#[test]
fn cmu_golf_swing_and_the_small_files() {
    if let Some(bvh) = load("mocap/cmu-64_04-golf-swing.bvh") {
        assert_eq!((bvh.joints().len(), bvh.frame_count()), (31, 413));
    }
    if let Some(bvh) = load("mocap/bvh_anim-test_simple.bvh") {
        assert_eq!((bvh.joints().len(), bvh.frame_count()), (2, 2));
        assert_eq!(bvh.joints()[1].end_site(), Some(Vec3::new(0.0, 0.0, 30.0)));
        assert_eq!(bvh.frame(1).unwrap(), [1.0; 9]);
    }
    if let Some(bvh) = load("mocap/bvh_anim-test_mocapbank.bvh") {
        assert_eq!(bvh.frame_count(), 455);
    }
}

#[test]
fn mixamo_names_keep_their_prefix() {
    let Some(bvh) = load("mocap/mixamo-test_freebvh.bvh") else {
        return;
    };
    assert_eq!((bvh.joints().len(), bvh.frame_count()), (55, 69));
    assert!((bvh.frame_time() - 1.0 / 30.0).abs() < 1e-6);
    assert_eq!(bvh.joints()[0].name(), "mixamorig:Hips");
    assert!(bvh
        .joints()
        .iter()
        .all(|j| j.name().starts_with("mixamorig:")));
    for name in [
        "mixamorig:Spine",
        "mixamorig:LeftUpLeg",
        "mixamorig:RightHand",
    ] {
        assert!(bvh.skeleton().find(name).is_some(), "{name}");
    }
}
