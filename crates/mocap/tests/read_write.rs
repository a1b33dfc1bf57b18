//! The BVH reader, writer and forward kinematics on small files written here.

use glam::{Quat, Vec3};
use mocap::{read, Axis, Bvh, Channel, Problem, ReadError, Skeleton};

fn parse(text: &str) -> Result<Bvh, ReadError> {
    read(text.as_bytes(), "test.bvh")
}

/// An arm with odd channel orders, a 6-channel non-root joint, End Sites and two roots.
const ODD: &str = "HIERARCHY\r\nROOT Hips\r\n{\n\tOFFSET 1 2 3\r\n\tCHANNELS 6 Yrotation Xposition Zrotation Zposition Xrotation Yposition\n\tJOINT left arm:upper\r\n\t{\r\n\t\tOFFSET\t0\t10\t0\n\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n\t\tJOINT Fore\n    {\n      OFFSET 0 5 0\n      CHANNELS 6 Zposition Yposition Xposition Yrotation Zrotation Xrotation\n      End Site\n      {\n        OFFSET 0 2.5 0\n      }\n    }\n\t}\n\tJOINT Static\n\t{\n\t\tOFFSET -1 0 0\n\t\tCHANNELS 0\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET -1 0 0\n\t\t}\n\t}\n}\nROOT Prop\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Zrotation\n}\nMOTION\r\nFrames:\t3\r\nFrame Time: 0.04\n0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n10 1.5e1 -20.25 2 30 -1 45 -5 12.5 0.5 -0.25 1 20 -30 40 90\n-170 .5 3E-1 -4 \r\n 80 7 -95 10 \t 0 1e-3 1 -1 0 -60 120 -90\n";

#[test]
fn reads_odd_orders_six_channel_joints_end_sites_and_line_end_mixes() {
    let bvh = parse(ODD).unwrap();
    let names: Vec<_> = bvh.joints().iter().map(|j| j.name()).collect();
    assert_eq!(names, ["Hips", "left arm:upper", "Fore", "Static", "Prop"]);
    let parents: Vec<_> = bvh.joints().iter().map(|j| j.parent()).collect();
    assert_eq!(parents, [None, Some(0), Some(1), Some(0), None]);
    let starts: Vec<_> = bvh.joints().iter().map(|j| j.channel_start()).collect();
    assert_eq!(starts, [0, 6, 9, 15, 15]);
    use Axis::*;
    use Channel::*;
    assert_eq!(
        bvh.joints()[0].channels(),
        [
            Rotation(Y),
            Position(X),
            Rotation(Z),
            Position(Z),
            Rotation(X),
            Position(Y)
        ]
    );
    assert_eq!(bvh.joints()[2].end_site(), Some(Vec3::new(0.0, 2.5, 0.0)));
    assert_eq!(bvh.joints()[1].end_site(), None);
    assert_eq!(bvh.channel_count(), 16);
    assert_eq!(bvh.frame_count(), 3);
    assert_eq!(bvh.frame_time(), 0.04);
    let frame = bvh.frame(1).unwrap();
    assert_eq!(frame[1], 15.0);
    assert_eq!(frame[2], -20.25);
    // A frame may run across lines: the motion is a stream of numbers.
    let last = bvh.frame(2).unwrap();
    assert_eq!(&last[..6], &[-170.0, 0.5, 0.3, -4.0, 80.0, 7.0]);
    assert_eq!(last[9], 1e-3);
    assert!(bvh.frame(3).is_none());
}

#[test]
fn local_transform_is_offset_plus_positions_then_rotations_in_listed_order() {
    let bvh = parse(ODD).unwrap();
    let frame = bvh.frame(1).unwrap();
    // Hips: Yrot 10, Xpos 15, Zrot -20.25, Zpos 2, Xrot 30, Ypos -1.
    let local = bvh.local_transform(0, 1).unwrap();
    assert!(local
        .translation
        .abs_diff_eq(Vec3::new(1.0 + 15.0, 2.0 - 1.0, 3.0 + 2.0), 1e-6));
    let expected = Quat::from_rotation_y(frame[0].to_radians())
        * Quat::from_rotation_z(frame[2].to_radians())
        * Quat::from_rotation_x(frame[4].to_radians());
    assert!(local.rotation.abs_diff_eq(expected, 1e-6));
    // The order matters: the same angles composed otherwise give another rotation.
    let other = Quat::from_rotation_x(frame[4].to_radians())
        * Quat::from_rotation_z(frame[2].to_radians())
        * Quat::from_rotation_y(frame[0].to_radians());
    assert!(!local.rotation.abs_diff_eq(other, 1e-3));
}

#[test]
fn world_pose_chains_parents_and_places_end_sites() {
    let text = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\nJOINT b\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\nEnd Site\n{\nOFFSET 0 2 0\n}\n}\n}\nMOTION\nFrames: 2\nFrame Time: 0.5\n0 0 0 0\n5 0 0 90\n";
    let bvh = parse(text).unwrap();
    let rest = bvh.skeleton().rest_pose();
    assert_eq!(rest.position(1), Some(Vec3::new(0.0, 1.0, 0.0)));
    assert_eq!(rest.end_sites[1], Some(Vec3::new(0.0, 3.0, 0.0)));
    let pose = bvh.world_pose(1).unwrap();
    assert!(pose
        .position(1)
        .unwrap()
        .abs_diff_eq(Vec3::new(5.0, 1.0, 0.0), 1e-6));
    // 90° about z turns the bone's +y into −x.
    let tip = pose.end_sites[1].unwrap();
    assert!(tip.abs_diff_eq(Vec3::new(3.0, 1.0, 0.0), 1e-5), "{tip}");
    assert!(bvh.world_pose(2).is_none());
}

fn positions(bvh: &Bvh, frame: usize) -> Vec<Vec3> {
    let pose = bvh.world_pose(frame).expect("a frame of the file");
    let sites = pose.end_sites.iter().flatten().copied();
    pose.joints
        .iter()
        .map(|t| t.translation)
        .chain(sites)
        .collect()
}

#[test]
fn write_then_read_gives_the_same_file() {
    let bvh = parse(ODD).unwrap();
    let text = bvh.to_bytes();
    let again = read(text.as_slice(), "written.bvh").unwrap();
    assert_eq!(again, bvh);
    for frame in 0..bvh.frame_count() {
        for (a, b) in positions(&bvh, frame).iter().zip(positions(&again, frame)) {
            assert!(a.abs_diff_eq(b, 1e-5));
        }
    }
    let text = String::from_utf8(text).unwrap();
    assert!(text.starts_with("HIERARCHY\nROOT Hips\n{\n\tOFFSET 1 2 3\n\tCHANNELS 6 Yrotation"));
    assert!(text.contains("\n\tJOINT left arm:upper\n\t{\n"));
    assert!(text.contains("\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 2.5 0\n\t\t\t}\n"));
    assert!(text.contains("\nROOT Prop\n"));
    assert!(text.contains("MOTION\nFrames: 3\nFrame Time: 0.04\n"));
    // One frame per line.
    assert_eq!(
        text.lines()
            .skip_while(|l| !l.starts_with("Frame Time"))
            .count(),
        4
    );
}

#[test]
fn written_values_keep_every_bit() {
    let mut skeleton = Skeleton::new();
    let channels = [Channel::Rotation(Axis::Z), Channel::Position(Axis::Y)];
    skeleton
        .add_joint("j", None, Vec3::new(1e-7, 3.0e38, -0.1), &channels)
        .unwrap();
    let motion = vec![
        1.0 / 3.0,
        -1e-30,
        f32::MIN_POSITIVE,
        f32::MAX,
        123456.79,
        -0.0,
        1e-45,
        0.1,
    ];
    let bvh = Bvh::new(skeleton, 1.0 / 120.0, motion.clone()).unwrap();
    let again = read(bvh.to_bytes().as_slice(), "bits.bvh").unwrap();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(again.motion()), bits(&motion));
    assert_eq!(again.joints()[0].offset(), Vec3::new(1e-7, 3.0e38, -0.1));
    assert_eq!(again.frame_time(), 1.0 / 120.0);
}

fn error(text: &str) -> (u64, u64, String) {
    match parse(text) {
        Ok(_) => panic!("read without error: {text:?}"),
        Err(ReadError::Syntax { at, problem, .. }) => (at.line, at.column, problem.to_string()),
        Err(e) => panic!("not a syntax error: {e}"),
    }
}

const HEAD: &str =
    "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\n";

#[test]
fn a_frame_count_that_disagrees_names_both_counts_and_the_line() {
    let (line, column, message) = error(&format!("{HEAD}Frames: 2\nFrame Time: 1\n1 2 3\n4 5\n"));
    assert_eq!((line, column), (12, 1), "{message}");
    assert!(message.contains("`Frames: 2` (line 8)"), "{message}");
    assert!(
        message.contains("5 values are 1 frames of 3 channels and 2 values more"),
        "{message}"
    );
    let (line, column, message) = error(&format!("{HEAD}Frames: 1\nFrame Time: 1\n1 2 3\n4 5 6\n"));
    assert_eq!(
        (line, column),
        (11, 1),
        "the first value past the count: {message}"
    );
    assert!(
        message.contains("6 values are 2 frames of 3 channels"),
        "{message}"
    );
}

#[test]
fn every_error_says_where_and_what_was_expected() {
    let cases: &[(&str, u64, u64, &str)] = &[
        ("", 1, 1, "expected HIERARCHY (the first word of a BVH file), found the end of the file"),
        ("HIERARCHY\nJOINT x", 2, 1, "expected ROOT, found \"JOINT\""),
        ("HIERARCHY\nROOT\n{", 2, 5, "expected a joint name"),
        ("HIERARCHY\nROOT a\nOFFSET", 3, 1, "expected `{` opening the joint's block"),
        ("HIERARCHY\nROOT a\n{\n  OFFSET 1 x 3", 4, 12, "expected the OFFSET's y, found \"x\""),
        ("HIERARCHY\nROOT a\n{\n  OFFSET 1 2 nan", 4, 14, "not a finite number"),
        ("HIERARCHY\nROOT a\n{\n  OFFSET 1 2 1e39", 4, 14, "not a finite number"),
        ("HIERARCHY\nROOT a\n{\n  JOINT b", 4, 3, "expected OFFSET, found \"JOINT\""),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 7", 5, 10, "channel count from 0 to 6"),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 2 Xrotation Wrotation", 5, 22, "expected a channel"),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 2 Xrotation xROTATION\n}", 2, 1, "lists channel Xrotation twice"),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nEnd Sight", 6, 5, "expected Site (after End)"),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nFrames: 1", 7, 1, "expected ROOT or MOTION, found \"Frames:\""),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: -1", 8, 9, "expected a frame count"),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0\n1", 9, 13, "frame time 0 s is not a positive"),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n", 8, 9, "no joint has channels"),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n1.#INF", 10, 1, "expected a motion value (a number), found \"1.#INF\""),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 2\nFrame Time: 1\n1\r\n  -inf", 11, 3, "not a finite number"),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n", 6, 1, "expected OFFSET, CHANNELS, JOINT, End Site or `}`, found the end of the file"),
        ("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\n", 7, 1, "expected ROOT or MOTION, found the end of the file"),
    ];
    for (text, line, column, wanted) in cases {
        let (l, c, message) = error(text);
        assert!(message.contains(wanted), "{text:?}: {message}");
        assert_eq!((l, c), (*line, *column), "{text:?}: {message}");
    }
}

#[test]
fn error_text_names_file_line_and_column() {
    let error = parse("HIERARCHY\n  ROOT").unwrap_err().to_string();
    assert!(
        error.starts_with("test.bvh:2:7: expected a joint name"),
        "{error}"
    );
}

#[test]
fn hostile_headers_cost_no_memory() {
    // 10^12 frames declared, two given: refused at once, not after allocating terabytes.
    let (_, _, message) = error(&format!(
        "{HEAD}Frames: 1000000000000\nFrame Time: 1\n1 2 3\n4 5 6\n"
    ));
    assert!(message.contains("`Frames: 1000000000000`"), "{message}");
    assert!(message.contains("6 values are 2 frames"), "{message}");
    let (_, _, message) = error(&format!(
        "{HEAD}Frames: 99999999999999999999999\nFrame Time: 1\n"
    ));
    assert!(message.contains("expected a frame count"), "{message}");
    let (_, _, message) = error(&format!(
        "{HEAD}Frames: 18446744073709551615\nFrame Time: 1\n1 2 3"
    ));
    assert!(message.contains("3 values are 1 frames"), "{message}");
}

#[test]
fn deep_nesting_is_refused_without_recursion() {
    let mut text = String::from("HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n");
    for _ in 0..100_000 {
        text.push_str("JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 1 Xrotation\n");
    }
    let (line, _, message) = error(&text);
    assert!(
        message.contains("nested 257 deep; at most 256"),
        "{message}"
    );
    assert_eq!(line, 2 + 4 + 255 * 4, "{message}");
    // 256 levels are fine.
    let mut text = String::from("HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n");
    for _ in 1..256 {
        text.push_str("JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 1 Xrotation\n");
    }
    text.push_str(&"}\n".repeat(256));
    text.push_str("MOTION\nFrames: 1\nFrame Time: 1\n");
    text.push_str(&"1 ".repeat(256));
    let bvh = parse(&text).unwrap();
    let pose = bvh.world_pose(0).unwrap();
    assert_eq!(pose.joints.len(), 256);
    assert_eq!(read(bvh.to_bytes().as_slice(), "again").unwrap(), bvh);
}

#[test]
fn thousands_of_joints_read_and_write() {
    let mut text = String::from("HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n");
    for i in 0..5000 {
        text.push_str(&format!("JOINT bone {i}\n{{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{{\nOFFSET 0 1 0\n}}\n}}\n"));
    }
    text.push_str("}\nMOTION\nFrames: 2\nFrame Time: 0.01\n");
    for f in 0..2 {
        let values: Vec<String> = (0..6 + 5000 * 3)
            .map(|v| ((v + f) % 90).to_string())
            .collect();
        text.push_str(&values.join(" "));
        text.push('\n');
    }
    let bvh = parse(&text).unwrap();
    assert_eq!(bvh.joints().len(), 5001);
    assert_eq!(bvh.skeleton().children(0).count(), 5000);
    assert_eq!(read(bvh.to_bytes().as_slice(), "again").unwrap(), bvh);
}

#[test]
fn binary_garbage_and_missing_motion_are_errors() {
    let garbage: Vec<u8> = (0..5000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    assert!(matches!(
        read(garbage.as_slice(), "g"),
        Err(ReadError::Syntax { .. })
    ));
    let mut text = b"HIERARCHY\nROOT \xff\xfe\n{".to_vec();
    text.extend_from_slice(&garbage);
    let refused = read(text.as_slice(), "g").unwrap_err();
    assert!(
        matches!(
            refused,
            ReadError::Syntax {
                problem: Problem::NameNotUtf8,
                ..
            }
        ),
        "{refused}"
    );
    let (_, _, message) = error("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\n");
    assert!(message.contains("ROOT or MOTION"));
    let long = format!("HIERARCHY\nROOT a\n{{\nOFFSET 0 0 {}", "1".repeat(200_000));
    let (line, column, message) = error(&long);
    assert_eq!((line, column), (4, 12));
    assert!(message.contains("longer than 65536 bytes"), "{message}");
}

#[test]
fn byte_order_mark_braces_on_name_lines_and_labels_without_spaces() {
    let text = "\u{feff}HIERARCHY\nROOT mixamorig:Hips {\n OFFSET 0 0 0\n CHANNELS 3 Zrotation Xrotation Yrotation\n}\nMOTION\nFrames:1\nFrame Time:.5\n1 2 3";
    let bvh = parse(text).unwrap();
    assert_eq!(bvh.joints()[0].name(), "mixamorig:Hips");
    assert_eq!(bvh.frame_time(), 0.5);
    assert_eq!(bvh.motion(), [1.0, 2.0, 3.0]);
}

#[test]
fn the_model_refuses_what_a_file_cannot_say() {
    let mut skeleton = Skeleton::new();
    let x = [Channel::Rotation(Axis::X)];
    let root = skeleton.add_joint("root", None, Vec3::ZERO, &x).unwrap();
    let a = skeleton.add_joint("a", Some(root), Vec3::Y, &x).unwrap();
    skeleton.add_joint("b", Some(root), Vec3::Y, &x).unwrap();
    // `a`'s subtree is closed once `b` follows it.
    assert!(skeleton.add_joint("c", Some(a), Vec3::Y, &x).is_err());
    assert!(skeleton.add_joint("d", Some(99), Vec3::Y, &x).is_err());
    for name in ["", " a", "a\nb", "a {"] {
        assert!(
            skeleton.add_joint(name, None, Vec3::ZERO, &x).is_err(),
            "{name:?}"
        );
    }
    assert!(skeleton.add_joint("n", None, Vec3::NAN, &x).is_err());
    assert!(skeleton.set_end_site(7, Vec3::ZERO).is_err());
    skeleton.set_end_site(a, Vec3::ONE).unwrap();
    assert!(skeleton.set_end_site(a, Vec3::ONE).is_err());
    assert!(
        Bvh::new(skeleton.clone(), 0.01, vec![1.0; 4]).is_err(),
        "part of a frame"
    );
    assert!(Bvh::new(skeleton.clone(), 0.01, vec![f32::NAN; 3]).is_err());
    assert!(Bvh::new(skeleton.clone(), -1.0, vec![0.0; 3]).is_err());
    assert_eq!(
        Bvh::new(skeleton, 0.01, vec![0.0; 6])
            .unwrap()
            .frame_count(),
        2
    );
}
