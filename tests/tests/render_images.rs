//! `mannequin render` against reference images (tests/reference/), with a tolerance: mono, a
//! stereo pair and an anaglyph of the mannequin look, mono and a pair of the skin, at two poses
//! of the seed's walk. Also: the same inputs give the
//! same pixels, and --frames writes a numbered sequence.

mod render_support;

use std::path::{Path, PathBuf};

use render_support::{compare_with_reference, read_png, render};

const SIZE: &str = "240x160";
/// A pose's name, its frame of the walk and the view's turn (degrees), as given on the command line.
type Pose = (&'static str, &'static str, &'static str);
/// Two poses: the initial pose and mid-stride with a turn, so the stride shows in depth.
const POSES: [Pose; 2] = [("f0", "0", "0"), ("f50", "50", "30")];
/// Each look and the prefix of its reference images.
const LOOKS: [(&str, &str); 2] = [("mannequin", "render-"), ("skin", "render-skin-")];

/// Renders `pose` in `stereo` mode and `look` into `dir`; returns the `--out` path.
fn render_pose(dir: &Path, stereo: &str, look: &str, (name, frame, turn): Pose) -> PathBuf {
    let out = dir.join(format!("{look}-{stereo}-{name}.png"));
    render(
        &[
            "--stereo", stereo, "--size", SIZE, "--frame", frame, "--turn", turn, "--look", look,
        ],
        &out,
    );
    out
}

#[test]
fn mono_matches_the_references() {
    let dir = tempfile::tempdir().unwrap();
    for (look, prefix) in LOOKS {
        for pose in POSES {
            let out = render_pose(dir.path(), "mono", look, pose);
            compare_with_reference(&out, &format!("{prefix}mono-{}.png", pose.0));
        }
    }
}

#[test]
fn a_pair_matches_the_references() {
    let dir = tempfile::tempdir().unwrap();
    for (look, prefix) in LOOKS {
        for pose in POSES {
            let name = pose.0;
            let out = render_pose(dir.path(), "pair", look, pose);
            assert!(!out.exists(), "a pair writes two files, not PATH itself");
            for eye in ["left", "right"] {
                let path = dir.path().join(format!("{look}-pair-{name}-{eye}.png"));
                compare_with_reference(&path, &format!("{prefix}pair-{name}-{eye}.png"));
            }
        }
    }
}

#[test]
fn the_anaglyph_matches_the_references() {
    let dir = tempfile::tempdir().unwrap();
    for pose in POSES {
        let out = render_pose(dir.path(), "anaglyph", "mannequin", pose);
        compare_with_reference(&out, &format!("render-anaglyph-{}.png", pose.0));
    }
}

#[test]
fn the_same_inputs_give_the_same_pixels() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
    for out in [&a, &b] {
        render(
            &["--size", "200x120", "--frame", "17", "--turn", "-20"],
            out,
        );
    }
    assert_eq!(read_png(&a).pixels, read_png(&b).pixels);
}

#[test]
fn two_passes_give_the_same_pair_as_multiview() {
    let dir = tempfile::tempdir().unwrap();
    // The mannequin look: the skin is always drawn one pass an eye.
    render(
        &[
            "--stereo",
            "pair",
            "--size",
            "200x120",
            "--frame",
            "33",
            "--look",
            "mannequin",
        ],
        &dir.path().join("mv.png"),
    );
    render(
        &[
            "--stereo",
            "pair",
            "--size",
            "200x120",
            "--frame",
            "33",
            "--two-passes",
            "--look",
            "mannequin",
        ],
        &dir.path().join("tp.png"),
    );
    for eye in ["left", "right"] {
        let one = read_png(&dir.path().join(format!("mv-{eye}.png")));
        let two = read_png(&dir.path().join(format!("tp-{eye}.png")));
        let worst = one
            .pixels
            .iter()
            .zip(&two.pixels)
            .map(|(a, b)| a.abs_diff(*b))
            .max();
        assert!(
            worst <= Some(1),
            "{eye}: multiview and two passes differ by {worst:?}"
        );
    }
}

#[test]
fn frames_write_a_numbered_sequence() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("walk");
    render(
        &["--frames", "8..12", "--size", "64x48", "--stereo", "pair"],
        &folder,
    );
    let mut names: Vec<String> = std::fs::read_dir(&folder)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let expected: Vec<String> = (8..12)
        .flat_map(|f| ["left", "right"].map(|eye| format!("frame-{f:04}-{eye}.png")))
        .collect();
    assert_eq!(names, expected);
    // Consecutive frames of the walk differ.
    let first = read_png(&folder.join("frame-0008-left.png"));
    let last = read_png(&folder.join("frame-0011-left.png"));
    assert_eq!((first.width, first.height), (64, 48));
    assert_ne!(first.pixels, last.pixels);
}
