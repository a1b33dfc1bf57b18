//! `mannequin view --markers`: a trial's measured markers drawn beside the motion `mannequin ik`
//! fitted to it, frame by frame, moved with the capture's world wherever the viewer puts the
//! body (a BVH's start and floor, grounding by contact); hidden and shown; bad inputs refused.

mod view_support;

use std::path::Path;

use e2e::{assert_clean_failure, mannequin, stderr_of};
use glam::Vec3;
use serde_json::Value;
use view_support::{read_png, view, view_ok, Image};

/// Where the lab of the test trial has its origin, seen from ours: the subject walks 0.7 m
/// along x and 0.4 m back from it, its origin 0.15 m below the floor.
const LAB_SHIFT: Vec3 = Vec3::new(0.7, 0.15, -0.4);
/// The frame the scripts look at (2.5 s at the walk's 20 frames a second), and the markers
/// missing from it.
const FRAME: usize = 50;
const GAPS: [usize; 2] = [0, 5];

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

fn run_ok(args: &[&str]) {
    let run = mannequin(args);
    assert!(run.status.success(), "{args:?}: {}", stderr_of(&run));
}

/// The seed walk's virtual markers (`virtual.trc`), the same markers as recorded in a lab
/// placed elsewhere with two of them unseen at [`FRAME`] (`lab.trc`), and the lab trial
/// solved as BVH and as a clip.
fn fitted_trial(dir: &Path) {
    let virtual_trc = dir.join("virtual.trc");
    run_ok(&["markers", "--set", "seed21", "--out", path(&virtual_trc)]);
    let recorded = markers::read_file(&virtual_trc, None).expect("the virtual markers");
    let count = recorded.names.len();
    let mut positions = Vec::new();
    for frame in 0..recorded.frame_count() {
        for (marker, p) in recorded.frame(frame).iter().enumerate() {
            let gap = frame == FRAME && GAPS.contains(&marker);
            positions.push(if gap { Vec3::NAN } else { *p + LAB_SHIFT });
        }
    }
    assert_eq!(positions.len(), count * recorded.frame_count());
    let lab = markers::Markers::new(
        recorded.names.clone(),
        recorded.rate,
        recorded.times.clone(),
        positions,
    );
    let lab_trc = dir.join("lab.trc");
    std::fs::write(&lab_trc, markers::trc::write(&lab, "lab.trc")).expect("write lab.trc");
    for (out, report) in [("fit.bvh", "bvh-report.json"), ("fit.toml", "report.json")] {
        run_ok(&[
            "ik",
            path(&lab_trc),
            "--set",
            "seed21",
            "--out",
            path(&dir.join(out)),
            "--report",
            path(&dir.join(report)),
        ]);
    }
}

/// The largest marker error `mannequin ik` reports at [`FRAME`].
fn reported_max(dir: &Path) -> f64 {
    let text = std::fs::read_to_string(dir.join("report.json")).expect("the IK report");
    let report: Value = serde_json::from_str(&text).expect("JSON");
    report["frames"][FRAME]["max_m"].as_f64().expect("max_m")
}

fn write_script(dir: &Path, name: &str, lines: &str) -> String {
    let script = dir.join(name);
    std::fs::write(&script, lines).expect("write the script");
    path(&script).to_string()
}

/// Views `motion` with `trial` at [`FRAME`], paused; returns the stats' markers.
fn markers_at_frame(dir: &Path, motion: &str, trial: &str, extra: &[&str]) -> Value {
    let script = write_script(dir, "at-frame.txt", "pause\nseek 2.5\nwait 3\nquit\n");
    let stats_file = dir.join("stats.json");
    let _ = std::fs::remove_file(&stats_file);
    let args = [
        &[
            "--motion",
            motion,
            "--markers",
            trial,
            "--set",
            "seed21",
            "--script",
            &script,
            "--width",
            "640",
            "--height",
            "360",
        ],
        extra,
    ]
    .concat();
    let (stats, stderr) = view_ok(&args, dir);
    assert_eq!(stats["validation_errors"], 0, "{stderr}");
    assert_eq!(stats["script_errors"], Value::Array(Vec::new()), "{stats}");
    // The fit holds every joint inside the person's ranges, read back from BVH too (float
    // noise at a bound is no violation): no part is tinted.
    assert_eq!(stats["limit_violations"], 0, "{motion}: {stats}");
    stats["markers"].clone()
}

fn mean_distance(markers: &Value) -> f64 {
    markers["last_frame"]["mean_distance_m"]
        .as_f64()
        .unwrap_or_else(|| panic!("no distance in {markers}"))
}

/// The fit shown truthfully: at the trial's frame, every seen marker drawn (the two gaps
/// not), the model's markers all drawn, and the largest distance between the two what
/// `mannequin ik` reported for that frame, whether the viewer moved the capture's world (a
/// BVH: its start over the origin, its floor followed; grounding by contact) or not (the clip
/// as captured). The same fit beside the trial as the lab did not record it is far off: the
/// distance measures the alignment.
#[test]
fn the_measured_markers_sit_on_the_fitted_model_wherever_the_viewer_puts_it() {
    let dir = tempfile::tempdir().unwrap();
    fitted_trial(dir.path());
    let lab = path(&dir.path().join("lab.trc")).to_string();
    let bvh = path(&dir.path().join("fit.bvh")).to_string();
    let clip = path(&dir.path().join("fit.toml")).to_string();
    for (motion, extra) in [
        (&bvh, &[][..]),
        (&clip, &[][..]),
        (&clip, &["--ground", "contact"][..]),
        (&bvh, &["--look", "mannequin", "--ground", "contact"][..]),
    ] {
        let markers = markers_at_frame(dir.path(), motion, &lab, extra);
        let drawn = &markers["last_frame"];
        assert_eq!(markers["set"], "seed21", "{markers}");
        assert_eq!(markers["shown"], true);
        assert_eq!(drawn["frame"], FRAME, "{motion} {extra:?}: {markers}");
        assert_eq!(drawn["measured"], 21 - GAPS.len(), "{markers}");
        assert_eq!(drawn["model"], 21, "{markers}");
        let mean = mean_distance(&markers);
        assert!(mean < 0.02, "{motion} {extra:?}: {mean} m apart: {markers}");
        let max = drawn["max_distance_m"].as_f64().expect("max_distance_m");
        let reported = reported_max(dir.path());
        assert!(
            (max - reported).abs() < 2e-4,
            "{motion} {extra:?}: {max} m drawn, {reported} m reported: {markers}"
        );
    }
    // The unshifted markers beside the fit of the shifted ones: about LAB_SHIFT apart.
    let elsewhere = path(&dir.path().join("virtual.trc")).to_string();
    let markers = markers_at_frame(dir.path(), &clip, &elsewhere, &[]);
    let mean = mean_distance(&markers);
    let expected = f64::from(LAB_SHIFT.length());
    assert!(
        (mean - expected).abs() < 0.05,
        "{mean} m, not {expected}: {markers}"
    );
}

/// Pixels of the measured markers' blue (OpenSim's) in a mono screenshot.
fn blue_pixels(image: &Image) -> usize {
    image
        .pixels
        .chunks_exact(4)
        .filter(|p| p[0] < 60 && p[1] > 120 && p[2] > 200)
        .count()
}

/// `markers off` hides them (no blue left, the rest of the picture alike), `markers toggle`
/// shows them again, in both eyes; the stats say what was drawn last.
#[test]
fn markers_hide_and_show_in_both_eyes() {
    let dir = tempfile::tempdir().unwrap();
    fitted_trial(dir.path());
    let script = write_script(
        dir.path(),
        "toggle.txt",
        "pause\nseek 2.5\nwait 3\nscreenshot on.png\nmarkers off\nwait 2\nscreenshot off.png\n\
         markers toggle\nstereo mode sbs\nwait 2\nscreenshot sbs.png\nmarkers off\nwait 2\nquit\n",
    );
    let (stats, stderr) = view_ok(
        &[
            "--motion",
            path(&dir.path().join("fit.bvh")),
            "--markers",
            path(&dir.path().join("lab.trc")),
            "--set",
            "seed21",
            "--stereo",
            "mono",
            "--look",
            "mannequin",
            "--script",
            &script,
        ],
        dir.path(),
    );
    assert_eq!(stats["validation_errors"], 0, "{stderr}");
    assert_eq!(stats["script_errors"], Value::Array(Vec::new()), "{stats}");
    // Hidden at exit: nothing drawn last.
    assert_eq!(stats["markers"]["shown"], false, "{stats}");
    assert_eq!(stats["markers"]["last_frame"], Value::Null, "{stats}");
    let shot = |name: &str| read_png(&dir.path().join(name));
    let (on, off, sbs) = (shot("on.png"), shot("off.png"), shot("sbs.png"));
    let blue_on = blue_pixels(&on);
    assert!(
        blue_on > 100,
        "{blue_on} blue pixels with the markers shown"
    );
    assert_eq!(blue_pixels(&off), 0, "blue left with the markers hidden");
    let changed = view_support::difference(&on, &off);
    // Small spheres: a few hundred pixels of 1280 × 720, nothing else changed.
    assert!(changed > 2e-4 && changed < 0.005, "on vs off: {changed}");
    // Side by side: markers in each eye's half.
    let half = |image: &Image, left: bool| {
        let width = image.width as usize;
        let pixels = image
            .pixels
            .chunks_exact(4 * width)
            .flat_map(|row| {
                let (l, r) = row.split_at(2 * width);
                if left {
                    l.to_vec()
                } else {
                    r.to_vec()
                }
            })
            .collect();
        Image {
            width: image.width / 2,
            height: image.height,
            pixels,
        }
    };
    for left in [true, false] {
        let blue = blue_pixels(&half(&sbs, left));
        assert!(
            blue > 30,
            "{blue} blue pixels in the {} half",
            if left { "left" } else { "right" }
        );
    }
}

/// A trial that is no marker file, or one recorded with another set, and an unknown set are
/// refused at start with the file or the set named; `markers on` without a trial is a script
/// error that says how to open one.
#[test]
fn bad_markers_and_sets_are_refused_with_their_names() {
    let dir = tempfile::tempdir().unwrap();
    let not_markers = dir.path().join("notes.trc");
    std::fs::write(&not_markers, "PathFileType\t4\n\u{1}\u{2} not a header\n").unwrap();
    let stderr = assert_clean_failure(&view(
        &["--markers", path(&not_markers), "--set", "seed21"],
        dir.path(),
    ));
    assert!(
        stderr.contains("--markers") && stderr.contains("notes.trc"),
        "{stderr}"
    );
    let unknown = assert_clean_failure(&view(
        &["--markers", path(&not_markers), "--set", "no-such-set"],
        dir.path(),
    ));
    assert!(
        unknown.contains("no marker set \"no-such-set\""),
        "{unknown}"
    );
    let gait = dir.path().join("gait.trc");
    run_ok(&["markers", "--set", "gait2354", "--out", path(&gait)]);
    let other_set = assert_clean_failure(&view(
        &["--markers", path(&gait), "--set", "seed21"],
        dir.path(),
    ));
    assert!(
        other_set.contains("gait.trc") && other_set.contains("set seed21"),
        "{other_set}"
    );
    let needs_set = assert_clean_failure(&view(&["--markers", path(&gait)], dir.path()));
    assert!(needs_set.contains("--set"), "{needs_set}");
    let script = write_script(
        dir.path(),
        "none.txt",
        "markers on\nmarkers load x.trc\nquit\n",
    );
    let (stats, _) = view_ok(&["--script", &script], dir.path());
    let errors = stats["script_errors"].as_array().expect("errors");
    assert_eq!(errors.len(), 2, "{stats}");
    assert!(
        errors[0]["message"]
            .as_str()
            .unwrap_or_default()
            .contains("markers load FILE"),
        "{stats}"
    );
    assert!(
        errors[1]["message"]
            .as_str()
            .unwrap_or_default()
            .contains("--set SET"),
        "{stats}"
    );
}
