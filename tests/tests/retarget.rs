//! Retargeting the real captures onto bodies of several sizes, and our own BVH export read back.

use animation::Clip;
use body::{Body, Ground, Part, PosedBody, Profile};
use e2e::fixture;
use glam::Vec3;
use mocap::{clip_to_bvh, read, read_file, retarget, Bvh, JointMap, Retargeted};

/// Our segments that end at another of our joints, with the part at their far end.
const SEGMENTS: [(Part, Part); 12] = [
    (Part::Torso, Part::Chest),
    (Part::Chest, Part::Head),
    (Part::LUpperArm, Part::LLowerArm),
    (Part::LLowerArm, Part::LHand),
    (Part::RUpperArm, Part::RLowerArm),
    (Part::RLowerArm, Part::RHand),
    (Part::LUpperLeg, Part::LLowerLeg),
    (Part::LLowerLeg, Part::LFoot),
    (Part::LFoot, Part::LToes),
    (Part::RUpperLeg, Part::RLowerLeg),
    (Part::RLowerLeg, Part::RFoot),
    (Part::RFoot, Part::RToes),
];

fn person(stature: f32) -> Body {
    Body::new(
        Profile::from_stature(stature, "test")
            .expect("a plausible stature")
            .size,
    )
}

fn load(relative: &str) -> Option<Bvh> {
    let path = fixture(relative)?;
    Some(read_file(&path).unwrap_or_else(|e| panic!("{e}")))
}

fn retargeted(bvh: &Bvh, body: &Body) -> Retargeted {
    let map = JointMap::detect(bvh.skeleton()).expect("a known skeleton");
    retarget(bvh, map, body, "test").expect("the capture retargets")
}

/// Our body posed at every key of a retargeted clip.
fn poses(result: &Retargeted, body: &Body) -> Vec<PosedBody> {
    result
        .clip
        .keys
        .iter()
        .map(|key| {
            let mut posed = PosedBody::default();
            body.pose_into_grounded(&key.pose, Ground::Capture, &mut posed);
            posed
        })
        .collect()
}

fn degrees_between(a: Vec3, b: Vec3) -> f32 {
    a.angle_between(b).to_degrees()
}

/// The worst angle, over every frame and mapped segment, between our segment and the source's
/// (turned into our world by the retarget's one fixed rotation).
fn worst_direction_error(bvh: &Bvh, result: &Retargeted, body: &Body) -> (f32, String) {
    let first = usize::from(result.skipped_reference_frame());
    let mut worst = (0.0f32, String::new());
    for (index, posed) in poses(result, body).iter().enumerate() {
        let source = bvh.world_pose(index + first).expect("a frame of the file");
        for (part, child) in SEGMENTS {
            let (Some(a), Some(b)) = (result.map.source(part), result.segment_tips[part.index()])
            else {
                continue;
            };
            let theirs = result.placement.rotation
                * (source.position(b).expect("a joint") - source.position(a).expect("a joint"));
            let ours = posed.joint_position(child) - posed.joint_position(part);
            let error = degrees_between(ours, theirs);
            assert!(error.is_finite(), "{part:?} at frame {index}: no direction");
            if error > worst.0 {
                worst = (error, format!("{part:?} at frame {index}"));
            }
        }
    }
    worst
}

#[test]
fn cmu_walk_and_golf_segments_follow_the_source_within_3_degrees() {
    for file in [
        "mocap/cmu-07_01-walk.bvh",
        "mocap/cmu-64_04-golf-swing.bvh",
        "mocap/cmu-64_01-golf-swing-daz-skeleton.bvh",
        "mocap/mixamo-test_freebvh.bvh",
    ] {
        let Some(bvh) = load(file) else { continue };
        let body = person(1.75);
        let result = retargeted(&bvh, &body);
        let (error, at) = worst_direction_error(&bvh, &result, &body);
        assert!(
            error < 3.0,
            "{file}: {error}° at {at} ({} map)",
            result.map.kind
        );
        // Left stays left: the source's left hip lands on our +x side.
        let rest = bvh.skeleton().rest_pose();
        let left = result.map.source(Part::LUpperLeg).unwrap();
        let right = result.map.source(Part::RUpperLeg).unwrap();
        let hips = result.placement.rotation
            * (rest.position(left).unwrap() - rest.position(right).unwrap());
        assert!(hips.x > 0.0, "{file}: {hips}");
    }
}

#[test]
fn the_cmu_chest_points_up_its_spine_not_sideways() {
    // CMU's Neck sits on Spine1 (a zero offset): the chest must aim at the joint above it,
    // or it rolls 80° to one side.
    for file in ["mocap/cmu-07_01-walk.bvh", "mocap/cmu-64_04-golf-swing.bvh"] {
        let Some(bvh) = load(file) else { continue };
        let result = retargeted(&bvh, &person(1.75));
        for key in &result.clip.keys {
            let chest = key.pose.rotations[Part::Chest.index()];
            assert!(
                chest.z.abs() < 30.0 && chest.x.abs() < 45.0,
                "{file}: chest {chest}"
            );
        }
    }
}

/// Where retargeting moved the source's world (turned, scaled, its start over our origin, its
/// floor followed): the source's root at each frame lands exactly on our base at that key, so
/// markers recorded with a capture can be drawn beside the body.
#[test]
fn the_placement_carries_the_source_root_onto_our_base_at_every_key() {
    let Some(bvh) = load("mocap/cmu-07_01-walk.bvh") else {
        return;
    };
    let body = person(1.75);
    let result = retargeted(&bvh, &body);
    let placement = &result.placement;
    assert_eq!(placement.first_frame, 1, "the T-pose is left out");
    assert_eq!(placement.shifts.len(), result.clip.keys.len());
    let root = result.map.source(Part::Base).expect("a mapped root");
    let mut worst = 0.0f32;
    for (key, posed) in poses(&result, &body).iter().enumerate() {
        let source = bvh
            .world_pose(key + placement.first_frame)
            .expect("a frame");
        let at = placement.point(key, source.position(root).expect("the root"));
        worst = worst.max(at.distance(posed.joint_position(Part::Base)));
    }
    assert!(worst < 1e-4, "{worst} m from our base");
    // The walk travels and its floor is followed: the shifts are not one constant.
    let (first, last) = (
        placement.shifts[0],
        placement.shifts[placement.shifts.len() - 1],
    );
    assert!(
        first.length() > 0.1 && first.distance(last) > 1e-3,
        "{first} {last}"
    );
}

#[test]
fn cmu_files_drop_their_reference_frame_and_keep_the_rate() {
    let Some(bvh) = load("mocap/cmu-07_01-walk.bvh") else {
        return;
    };
    let result = retargeted(&bvh, &person(1.75));
    assert!(result.skipped_reference_frame());
    assert_eq!(result.clip.keys.len(), bvh.frame_count() - 1);
    assert_eq!(result.clip.frame_rate, Some(120));
    assert_eq!(result.map.kind, "cmu");
}

#[test]
fn size_is_not_a_difference() {
    let Some(bvh) = load("mocap/cmu-64_04-golf-swing.bvh") else {
        return;
    };
    let (small, tall) = (person(1.5), person(2.0));
    let (a, b) = (retargeted(&bvh, &small), retargeted(&bvh, &tall));
    let mut worst = 0.0f32;
    for (pa, pb) in poses(&a, &small).iter().zip(&poses(&b, &tall)) {
        for (part, child) in SEGMENTS {
            let da = pa.joint_position(child) - pa.joint_position(part);
            let db = pb.joint_position(child) - pb.joint_position(part);
            worst = worst.max(degrees_between(da, db));
        }
    }
    assert!(worst < 0.5, "{worst}°");
}

#[test]
fn the_walk_neither_sinks_nor_floats() {
    let Some(bvh) = load("mocap/cmu-07_01-walk.bvh") else {
        return;
    };
    let body = person(1.75);
    let result = retargeted(&bvh, &body);
    let lows: Vec<f32> = poses(&result, &body).iter().map(|p| p.min_y).collect();
    let sunk = lows.iter().copied().fold(f32::MAX, f32::min);
    assert!(sunk >= -0.01, "a foot sinks {sunk} m below the floor");
    // Walking has no flight phase: some foot should be on the floor in every frame. Our feet
    // are not the subject's (no foot IK yet), so stance floats a little in some frames: at most
    // 5 cm, and within 2 cm in four frames of five (measured: 82 %, worst 4.5 cm).
    let floating = lows.iter().filter(|&&y| y > 0.02).count();
    let worst = lows.iter().copied().fold(f32::MIN, f32::max);
    assert!(
        floating * 5 <= lows.len() && worst < 0.05,
        "{floating} of {} frames have no foot within 2 cm of the floor; worst {worst} m",
        lows.len()
    );
    // And it walks: the root travels forward by metres.
    let travel = result.clip.keys.last().unwrap().pose.translation;
    assert!(travel.z.abs().max(travel.x.abs()) > 1.0, "{travel}");
}

#[test]
fn our_export_reads_back_to_the_same_joint_positions() {
    let body = person(1.8);
    let clip = Clip::seed_walk();
    let bvh = clip_to_bvh(&clip, &body, Ground::Contact, 20).unwrap();
    let again = read(bvh.to_bytes().as_slice(), "walk.bvh").unwrap();
    let result = retargeted(&again, &body);
    assert_eq!(result.map.kind, "mannequin");
    assert!(!result.skipped_reference_frame());
    assert_eq!(result.clip.keys.len(), 160);
    let (mut in_file, mut played) = ((0.0f32, Part::Base), (0.0f32, Part::Base));
    for (frame, posed) in poses(&result, &body).iter().enumerate() {
        let mut expected = PosedBody::default();
        body.pose_into(&clip.sample_frame(frame as u64, 20), &mut expected);
        let file = again.world_pose(frame).unwrap();
        for (index, part) in Part::TOP_DOWN.iter().enumerate() {
            let want = expected.joint_position(*part);
            let (a, b) = (
                want.distance(file.position(index).unwrap()),
                want.distance(posed.joint_position(*part)),
            );
            if a > in_file.0 {
                in_file = (a, *part);
            }
            if b > played.0 {
                played = (b, *part);
            }
        }
    }
    assert!(in_file.0 < 1e-5, "in the file: {in_file:?}");
    assert!(played.0 < 1e-5, "played back: {played:?}");
}
