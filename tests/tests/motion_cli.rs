//! `--motion` and `mannequin convert`: captures, clips and the seed's table through the program.

use e2e::{assert_clean_failure, fixture, legacy_fixture, mannequin, stderr_of, stdout_of};
use serde_json::Value;
use std::path::Path;

fn frames(args: &[&str]) -> Vec<Value> {
    let output = mannequin(args);
    assert!(output.status.success(), "{}", stderr_of(&output));
    stdout_of(&output)
        .lines()
        .map(|line| serde_json::from_str(line).expect("a JSON line"))
        .collect()
}

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

/// The largest difference between the joint positions of two runs, frame by frame.
fn largest_joint_difference(a: &[Value], b: &[Value]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut worst = 0.0f64;
    for (fa, fb) in a.iter().zip(b) {
        for (name, pa) in fa["joints"].as_object().expect("joints") {
            let pb = &fb["joints"][name];
            for axis in 0..3 {
                let d = pa[axis].as_f64().expect("a number") - pb[axis].as_f64().expect("a number");
                worst = worst.max(d.abs());
            }
        }
    }
    worst
}

#[test]
fn a_capture_animates_once_at_its_own_rate_with_every_joint() {
    let Some(walk) = fixture("mocap/cmu-07_01-walk.bvh") else {
        return;
    };
    let lines = frames(&["animate", "--motion", path(&walk), "--limits", "off"]);
    assert_eq!(lines.len(), 316, "317 frames less CMU's reference pose");
    let last = lines.last().unwrap();
    assert!((last["time"].as_f64().unwrap() - 315.0 / 120.0).abs() < 1e-4);
    for joint in ["chest", "l_toe", "r_toe", "l_knee", "neck"] {
        assert_eq!(
            last["joints"][joint].as_array().unwrap().len(),
            3,
            "{joint}"
        );
        assert_eq!(
            last["rotations"][joint].as_array().unwrap().len(),
            3,
            "{joint}"
        );
    }
    assert_eq!(last["angles"].as_object().unwrap().len(), 15);
    // It walks: the base travels more than a metre over the capture.
    let start = &lines[0]["joints"]["base"];
    let end = &last["joints"]["base"];
    let travel = (0..3)
        .map(|i| (end[i].as_f64().unwrap() - start[i].as_f64().unwrap()).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(travel > 1.0, "{travel}");
}

#[test]
fn what_is_not_a_motion_is_refused_by_name() {
    let folder = tempfile::tempdir().unwrap();
    let file = folder.path().join("notes.txt");
    std::fs::write(&file, "hello, this is not a motion\n").unwrap();
    let stderr = assert_clean_failure(&mannequin(&["animate", "--motion", path(&file)]));
    assert!(
        stderr.contains("notes.txt: not a motion file") && stderr.contains("BVH"),
        "{stderr}"
    );
    let broken = folder.path().join("broken.bvh");
    std::fs::write(&broken, "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n").unwrap();
    let stderr = assert_clean_failure(&mannequin(&["animate", "--motion", path(&broken)]));
    assert!(
        stderr.contains("broken.bvh:5:1: expected the OFFSET's z"),
        "{stderr}"
    );
}

#[test]
fn the_seed_table_converts_to_bvh_and_plays_back_the_same() {
    let folder = tempfile::tempdir().unwrap();
    let walk = legacy_fixture("walk.txt");
    let bvh = folder.path().join("walk.bvh");
    let output = mannequin(&["convert", path(&walk), path(&bvh)]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let text = std::fs::read_to_string(&bvh).unwrap();
    assert!(text.starts_with("HIERARCHY\nROOT base"), "{}", &text[..40]);
    let direct = frames(&["animate", "--data", path(&walk), "--limits", "off"]);
    let again = frames(&[
        "animate",
        "--motion",
        path(&bvh),
        "--limits",
        "off",
        "--ground",
        "contact",
    ]);
    assert!(largest_joint_difference(&direct, &again) < 1e-4);
    // Never over an existing file.
    let stderr = assert_clean_failure(&mannequin(&["convert", path(&walk), path(&bvh)]));
    assert!(stderr.contains("already exists"), "{stderr}");
    let stderr = assert_clean_failure(&mannequin(&["convert", path(&walk), "out.fbx"]));
    assert!(
        stderr.contains("expected an output ending in .bvh or .toml"),
        "{stderr}"
    );
}

#[test]
fn a_capture_converted_to_a_clip_plays_the_same() {
    let Some(swing) = fixture("mocap/cmu-64_04-golf-swing.bvh") else {
        return;
    };
    let folder = tempfile::tempdir().unwrap();
    let clip = folder.path().join("swing.toml");
    let output = mannequin(&["convert", path(&swing), path(&clip)]);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let text = std::fs::read_to_string(&clip).unwrap();
    assert!(text.contains("frame_rate = 120") && text.contains("ground = \"capture\""));
    let direct = frames(&["animate", "--motion", path(&swing), "--limits", "off"]);
    let again = frames(&["animate", "--motion", path(&clip), "--limits", "off"]);
    assert!(largest_joint_difference(&direct, &again) < 1e-4);
}
