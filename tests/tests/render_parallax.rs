//! The geometry of the stereo pair, measured on rendered images of the walking body: with the
//! zero-parallax plane through the body its two images coincide; with the plane in front of
//! the body (Z > 0) the right-eye image lies to the right of the left-eye image; behind it
//! (Z < 0), to the left. (The marker-at-a-known-depth check against the formula, to 0.5 px, is
//! in crates/render/tests/gpu.rs.)

mod render_support;

use render_support::{body_centroid_x, read_png, render};

const WIDTH: u32 = 480;

/// Disparity of the body (right image minus left image), pixels.
fn body_disparity(zero_parallax_z: f32, frame: u32, turn: f32) -> f64 {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("pair.png");
    let z = zero_parallax_z.to_string();
    let frame = frame.to_string();
    let turn = turn.to_string();
    let size = format!("{WIDTH}x270");
    render(
        &[
            "--stereo",
            "pair",
            "--size",
            &size,
            "--frame",
            &frame,
            "--turn",
            &turn,
            "--zero-parallax-z",
            &z,
        ],
        &out,
    );
    let (left, left_count) = body_centroid_x(&read_png(&dir.path().join("pair-left.png")));
    let (right, right_count) = body_centroid_x(&read_png(&dir.path().join("pair-right.png")));
    let counts = (left_count as f64, right_count as f64);
    assert!(
        (counts.0 - counts.1).abs() / counts.0 < 0.05,
        "both eyes see the whole body"
    );
    right - left
}

#[test]
fn the_body_images_coincide_on_the_zero_parallax_plane() {
    for (frame, turn) in [(0, 0.0), (45, 0.0), (90, 40.0)] {
        let disparity = body_disparity(0.0, frame, turn);
        assert!(
            disparity.abs() <= 1.0,
            "frame {frame} turn {turn}: {disparity:.2} px"
        );
    }
}

#[test]
fn a_plane_in_front_puts_the_body_behind_the_screen() {
    let disparity = body_disparity(1.5, 30, 0.0);
    assert!(
        disparity > 3.0,
        "right image to the right: {disparity:.2} px"
    );
}

#[test]
fn a_plane_behind_brings_the_body_in_front_of_the_screen() {
    let disparity = body_disparity(-1.5, 30, 0.0);
    assert!(
        disparity < -3.0,
        "right image to the left: {disparity:.2} px"
    );
}

#[test]
fn the_disparity_grows_with_the_distance_to_the_plane() {
    let near = body_disparity(0.75, 30, 0.0);
    let far = body_disparity(1.5, 30, 0.0);
    assert!(far > near && near > 0.0, "{near:.2} px then {far:.2} px");
}
