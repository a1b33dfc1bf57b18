//! `mannequin compare`: a swing against itself, a stretched copy, an offset copy and the same
//! swing on two bodies, through the program and its comparison.json.

use animation::clip_file::articulation_name;
use animation::Clip;
use body::{Part, Profile};
use e2e::{assert_clean_failure, fixture, mannequin, stderr_of};
use serde_json::Value;
use std::path::Path;

const SWING: &str = "mocap/cmu-64_01-golf-swing-daz-skeleton.bvh";

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

/// Runs a comparison into a fresh folder of `dir` and reads its JSON.
fn compare(dir: &Path, trainee: &Path, expert: &Path, extra: &[&str]) -> Value {
    let out = dir.join(format!(
        "out-{}",
        std::fs::read_dir(dir).expect("the folder").count()
    ));
    compare_into(&out, trainee, expert, extra)
}

/// Runs a comparison into `out` and reads its JSON.
fn compare_into(out: &Path, trainee: &Path, expert: &Path, extra: &[&str]) -> Value {
    let mut args = vec!["compare", path(trainee), path(expert), "--out", path(out)];
    args.extend_from_slice(extra);
    let output = mannequin(&args);
    assert!(output.status.success(), "{}", stderr_of(&output));
    let text = std::fs::read_to_string(out.join("comparison.json")).expect("comparison.json");
    serde_json::from_str(&text).expect("JSON")
}

/// The swing as a clip TOML on a body (the default one without a profile).
fn swing_clip(dir: &Path, bvh: &Path, profile: Option<&Path>, name: &str) -> std::path::PathBuf {
    let out = dir.join(name);
    let mut args = vec!["convert", path(bvh), path(&out)];
    if let Some(profile) = profile {
        args.extend(["--body", path(profile)]);
    }
    let output = mannequin(&args);
    assert!(output.status.success(), "{}", stderr_of(&output));
    out
}

/// Every joint/axis deviation: (joint, axis, rms, max).
fn deviations(report: &Value) -> Vec<(String, String, f64, f64)> {
    let mut out = Vec::new();
    for (joint, axes) in report["joints"].as_object().expect("joints") {
        for (axis, d) in axes.as_object().expect("axes") {
            out.push((
                joint.clone(),
                axis.clone(),
                d["rms_deg"].as_f64().expect("rms"),
                d["max_deg"].as_f64().expect("max"),
            ));
        }
    }
    assert_eq!(out.len(), 18 * 3, "every joint and axis");
    out
}

fn assert_all_below(report: &Value, limit: f64, except: Option<(&str, &str)>) {
    for (joint, axis, rms, max) in deviations(report) {
        if except == Some((joint.as_str(), axis.as_str())) {
            continue;
        }
        assert!(max < limit, "{joint} {axis}: max {max}° (rms {rms}°)");
    }
}

#[test]
fn a_swing_against_itself_deviates_nowhere_and_measures_the_same() {
    let Some(swing) = fixture(SWING) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let report = compare(dir.path(), &swing, &swing, &[]);
    assert_all_below(&report, 1e-9, None);
    assert_eq!(report["events"]["trainee"], report["events"]["expert"]);
    assert_eq!(report["tempo"]["trainee"], report["tempo"]["expert"]);
    for (name, m) in report["metrics"].as_object().expect("metrics") {
        assert_eq!(m["trainee"], m["expert"], "{name}");
        assert!(m["unit"].is_string(), "{name}");
    }
    for event in ["address", "takeaway", "top", "impact", "finish"] {
        assert!(report["events"]["trainee"][event].is_u64(), "{event}");
    }
    // Derivative DTW, banded, lines a swing up with itself as well.
    let report = compare(
        dir.path(),
        &swing,
        &swing,
        &["--derivative", "--window", "20"],
    );
    assert_all_below(&report, 1e-9, None);
    assert_eq!(report["alignment"]["derivative"], true);
    assert_eq!(report["alignment"]["window"], 20);
}

#[test]
fn a_backswing_stretched_by_1_3_aligns_and_shows_in_the_tempo() {
    let Some(swing) = fixture(SWING) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let original = swing_clip(dir.path(), &swing, None, "swing.toml");
    let itself = compare(dir.path(), &original, &original, &[]);
    let frame_s = |name: &str| itself["events"]["trainee"][name].as_f64().unwrap() / 120.0;
    // The stretch spans a multiple of 10 frames ending within 5 frames of the top, so that the
    // frames after it move by whole frames and stay the captured poses (a fractional shift would
    // interpolate the downswing and make a real difference in the copy).
    let address = frame_s("address");
    let top = address + ((frame_s("top") - address) * 12.0).round() / 12.0;
    let mut clip = Clip::load(&original).unwrap();
    for key in &mut clip.keys {
        let t = f64::from(key.time);
        key.time = if t <= address {
            t
        } else if t <= top {
            address + 1.3 * (t - address)
        } else {
            t + 0.3 * (top - address)
        } as f32;
    }
    let stretched = dir.path().join("stretched.toml");
    std::fs::write(&stretched, clip.to_toml()).unwrap();
    // The events are given where the stretch put them (the detector on a flat top may pick
    // another frame of the pause): the tempo is then checked exactly.
    let mut trainee_events = String::new();
    let mut expert_events = String::new();
    for (name, frame) in itself["events"]["trainee"].as_object().unwrap() {
        let t = frame.as_f64().unwrap() / 120.0;
        let moved = if t <= address {
            t
        } else if t <= top {
            address + 1.3 * (t - address)
        } else {
            t + 0.3 * (top - address)
        };
        trainee_events += &format!("{name} = {}\n", (moved * 120.0).round());
        expert_events += &format!("{name} = {frame}\n");
    }
    let events_trainee = dir.path().join("trainee-events.toml");
    let events_expert = dir.path().join("expert-events.toml");
    std::fs::write(&events_trainee, trainee_events).unwrap();
    std::fs::write(&events_expert, expert_events).unwrap();
    let report = compare(
        dir.path(),
        &stretched,
        &original,
        &[
            "--events-trainee",
            path(&events_trainee),
            "--events-expert",
            path(&events_expert),
        ],
    );
    assert_all_below(&report, 0.5, None);
    let backswing = |side: &str| report["tempo"][side]["backswing_s"].as_f64().unwrap();
    let ratio = |side: &str| report["tempo"][side]["ratio"].as_f64().unwrap();
    let stretch = backswing("trainee") / backswing("expert");
    assert!(
        (stretch - 1.3).abs() < 0.03,
        "backswing stretched {stretch}×"
    );
    let downswing = |side: &str| report["tempo"][side]["downswing_s"].as_f64().unwrap();
    assert!((downswing("trainee") - downswing("expert")).abs() < 1.5 / 120.0);
    let ratios = ratio("trainee") / ratio("expert");
    assert!((ratios - 1.3).abs() < 0.05, "tempo ratio changed {ratios}×");
}

#[test]
fn one_joint_offset_by_10_degrees_shows_there_only() {
    let Some(swing) = fixture(SWING) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let original = swing_clip(dir.path(), &swing, None, "swing.toml");
    let mut clip = Clip::load(&original).unwrap();
    for key in &mut clip.keys {
        key.pose.rotations[Part::RLowerLeg.index()].x += 10.0;
    }
    let offset = dir.path().join("offset.toml");
    std::fs::write(&offset, clip.to_toml()).unwrap();
    let out = dir.path().join("out");
    let report = compare_into(&out, &offset, &original, &[]);
    let knee = articulation_name(Part::RLowerLeg);
    let d = &report["joints"][knee]["x"];
    for stat in ["rms_deg", "max_deg"] {
        let value = d[stat].as_f64().unwrap();
        assert!((value - 10.0).abs() < 0.5, "{knee} x {stat}: {value}°");
    }
    assert_all_below(&report, 0.5, Some((knee, "x")));
    // The heat map's part list leads with the offset part, which the JSON gives alone.
    let parts = report["parts_rms_deg"].as_object().unwrap();
    let lower_leg = Part::RLowerLeg.name();
    let worst = parts
        .iter()
        .max_by(|a, b| a.1.as_f64().unwrap().total_cmp(&b.1.as_f64().unwrap()))
        .unwrap();
    assert_eq!(worst.0, lower_leg);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let table = html
        .split("<th>part</th>")
        .nth(1)
        .expect("the heat map's table");
    let first_row = table.split("</tr>").nth(1).expect("a first part");
    assert!(
        first_row.contains(&lower_leg.replace('_', " ")),
        "{first_row}"
    );
}

#[test]
fn the_same_swing_facing_another_way_matches() {
    let Some(swing) = fixture(SWING) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let original = swing_clip(dir.path(), &swing, None, "swing.toml");
    let mut clip = Clip::load(&original).unwrap();
    clip.turn_about_vertical(90.0);
    let turned = dir.path().join("turned.toml");
    std::fs::write(&turned, clip.to_toml()).unwrap();
    let report = compare(dir.path(), &original, &turned, &[]);
    assert_all_below(&report, 0.5, None);
}

#[test]
fn the_same_swing_on_a_short_and_a_tall_body_matches() {
    let Some(swing) = fixture(SWING) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let short = dir.path().join("short.toml");
    let tall = dir.path().join("tall.toml");
    let profile = |stature: f32| Profile::from_stature(stature, "golfer").unwrap().to_toml();
    std::fs::write(&short, profile(1.5)).unwrap();
    std::fs::write(&tall, profile(2.0)).unwrap();
    let on_short = swing_clip(dir.path(), &swing, Some(&short), "on-short.toml");
    let on_tall = swing_clip(dir.path(), &swing, Some(&tall), "on-tall.toml");
    let report = compare(
        dir.path(),
        &on_short,
        &on_tall,
        &["--trainee-body", path(&short), "--expert-body", path(&tall)],
    );
    assert_all_below(&report, 0.5, None);
}

#[test]
fn a_walk_is_refused_and_an_earlier_comparison_is_kept() {
    let (Some(swing), Some(walk)) = (fixture(SWING), fixture("mocap/cmu-07_01-walk.bvh")) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let refused = mannequin(&["compare", path(&walk), path(&swing), "--out", path(&out)]);
    let message = assert_clean_failure(&refused);
    assert!(message.contains("not a golf swing"), "{message}");
    assert!(message.contains("cmu-07_01-walk.bvh"), "{message}");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("comparison.json"), "mine").unwrap();
    let kept = mannequin(&["compare", path(&swing), path(&swing), "--out", path(&out)]);
    let message = assert_clean_failure(&kept);
    assert!(message.contains("comparison.json"), "{message}");
    assert_eq!(
        std::fs::read_to_string(out.join("comparison.json")).unwrap(),
        "mine"
    );
}
