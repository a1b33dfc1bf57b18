//! `mannequin markers` (virtual markers of a motion on a body, as a TRC file) and `mannequin ik`.

use e2e::{assert_clean_failure, mannequin, stderr_of};
use std::path::Path;

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

#[test]
fn the_seed_walk_gives_the_sets_markers_every_frame() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (set, count) in [("seed21", 21), ("gait2354", 49)] {
        let out = dir.path().join(format!("{set}.trc"));
        let run = mannequin(&["markers", "--set", set, "--out", path(&out)]);
        assert!(run.status.success(), "{}", stderr_of(&run));
        let written = markers::read_file(&out, None).expect("reads back");
        assert_eq!(written.names.len(), count, "{set}");
        // The seed's walk at its default 20 frames a second, every marker seen.
        assert_eq!(written.rate, 20.0);
        assert!(written.frame_count() > 20);
        assert_eq!(written.gap_count(), 0);
    }
}

#[test]
fn a_taller_body_carries_its_markers_higher() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut heights = Vec::new();
    for stature in ["1.55", "1.95"] {
        let profile = dir.path().join(format!("{stature}.toml"));
        let made = mannequin(&["body", "from-stature", stature, "--name", "p"]);
        assert!(made.status.success(), "{}", stderr_of(&made));
        std::fs::write(&profile, &made.stdout).expect("write the profile");
        let out = dir.path().join(format!("{stature}.trc"));
        let run = mannequin(&[
            "markers",
            "--set",
            "seed21",
            "--body",
            path(&profile),
            "--out",
            path(&out),
        ]);
        assert!(run.status.success(), "{}", stderr_of(&run));
        let written = markers::read_file(&out, None).expect("reads back");
        let head = written.index_of("head_front").expect("head_front");
        heights.push(written.frame(0)[head].y);
    }
    let ratio = heights[1] / heights[0];
    assert!((ratio - 1.95 / 1.55).abs() < 0.03, "{heights:?}");
}

#[test]
fn bad_arguments_are_refused_and_existing_files_kept() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("kept.trc");
    std::fs::write(&out, "mine").expect("write");
    let refused = assert_clean_failure(&mannequin(&[
        "markers",
        "--set",
        "seed21",
        "--out",
        path(&out),
    ]));
    assert!(refused.contains("already exists"), "{refused}");
    assert_eq!(std::fs::read_to_string(&out).expect("read"), "mine");
    let unknown = assert_clean_failure(&mannequin(&[
        "markers",
        "--set",
        "nonesuch",
        "--out",
        path(&dir.path().join("a.trc")),
    ]));
    assert!(unknown.contains("no marker set \"nonesuch\""), "{unknown}");
    let wrong = assert_clean_failure(&mannequin(&[
        "markers",
        "--set",
        "seed21",
        "--out",
        path(&dir.path().join("a.csv")),
    ]));
    assert!(
        wrong.contains("expected an output ending in .trc"),
        "{wrong}"
    );
    assert!(!dir.path().join("a.trc").exists());
}

/// `mannequin ik`: virtual markers of the seed's walk solved back into a motion that plays.
#[test]
fn ik_solves_virtual_markers_into_a_motion_that_plays() {
    let dir = tempfile::tempdir().expect("tempdir");
    let trc = dir.path().join("walk.trc");
    let made = mannequin(&["markers", "--set", "seed21", "--out", path(&trc)]);
    assert!(made.status.success(), "{}", stderr_of(&made));
    for name in ["walk.toml", "walk.bvh"] {
        let out = dir.path().join(name);
        let report = dir.path().join(format!("{name}.json"));
        let run = mannequin(&[
            "ik",
            path(&trc),
            "--set",
            "seed21",
            "--out",
            path(&out),
            "--report",
            path(&report),
        ]);
        assert!(run.status.success(), "{}", stderr_of(&run));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&report).expect("report")).expect("JSON");
        let frames = json["frames"].as_array().expect("frames");
        assert_eq!(frames.len(), 160);
        for key in [
            "frame",
            "time",
            "rms_m",
            "max_m",
            "worst_marker",
            "at_limit",
            "markers_used",
        ] {
            assert!(frames[7].get(key).is_some(), "{key} in {}", frames[7]);
        }
        assert_eq!(frames[7]["markers_used"], 21);
        // Exact markers of our own body, but the walk swings each hip to 35° where the range
        // stops at 30°: the bounded fit stays inside and misses by about a millimetre there.
        let rms = json["summary"]["rms_m"].as_f64().expect("rms_m");
        assert!(rms < 3e-3, "{rms}");
        let at_limit = frames[20]["at_limit"].as_array().expect("at_limit");
        assert!(at_limit.iter().any(|j| j == "r_hip x"), "{at_limit:?}");
        assert_eq!(json["summary"]["frames_failed"], 0);
        let played = mannequin(&["animate", "--motion", path(&out)]);
        assert!(played.status.success(), "{}", stderr_of(&played));
        assert_eq!(String::from_utf8_lossy(&played.stdout).lines().count(), 160);
    }
}

/// The seed walk's seed21 markers, written to `dir/walk.trc`.
fn seed21_walk(dir: &Path) -> std::path::PathBuf {
    let trc = dir.join("walk.trc");
    let made = mannequin(&["markers", "--set", "seed21", "--out", path(&trc)]);
    assert!(made.status.success(), "{}", stderr_of(&made));
    trc
}

/// `ik --filter HZ` solves the low-passed markers: at 1 Hz the walk's quick knee bend is
/// rounded off.
#[test]
fn ik_low_passes_the_markers_when_asked() {
    let dir = tempfile::tempdir().expect("tempdir");
    let trc = seed21_walk(dir.path());
    let deepest_knee = |filter: &[&str]| {
        let out = dir.path().join("walk.toml");
        let mut args = vec!["ik", path(&trc), "--set", "seed21", "--out", path(&out)];
        args.extend(filter);
        args.push("--overwrite");
        let run = mannequin(&args);
        assert!(run.status.success(), "{}", stderr_of(&run));
        let played = mannequin(&["animate", "--motion", path(&out)]);
        assert!(played.status.success(), "{}", stderr_of(&played));
        String::from_utf8_lossy(&played.stdout)
            .lines()
            .map(|line| {
                let frame: serde_json::Value = serde_json::from_str(line).expect("JSON");
                frame["angles"]["l_loleg"].as_f64().expect("l_loleg")
            })
            .fold(f64::MIN, f64::max)
    };
    let (plain, filtered) = (deepest_knee(&[]), deepest_knee(&["--filter", "1"]));
    assert!(filtered < plain - 2.0, "{filtered} vs {plain}");
}

#[test]
fn ik_refuses_bad_input_by_name() {
    let dir = tempfile::tempdir().expect("tempdir");
    let trc = seed21_walk(dir.path());
    let out = dir.path().join("out.toml");
    let missing = assert_clean_failure(&mannequin(&[
        "ik",
        "nonesuch.trc",
        "--set",
        "seed21",
        "--out",
        path(&out),
    ]));
    assert!(missing.contains("nonesuch.trc"), "{missing}");
    let shared = assert_clean_failure(&mannequin(&[
        "ik",
        path(&trc),
        "--set",
        "gait2354",
        "--out",
        path(&out),
    ]));
    assert!(shared.contains("share 0 names"), "{shared}");
    let extension = assert_clean_failure(&mannequin(&[
        "ik",
        path(&trc),
        "--set",
        "seed21",
        "--out",
        path(&dir.path().join("o.csv")),
    ]));
    assert!(
        extension.contains("expected an output ending in .bvh or .toml"),
        "{extension}"
    );
    let cutoff = assert_clean_failure(&mannequin(&[
        "ik",
        path(&trc),
        "--set",
        "seed21",
        "--filter",
        "50",
        "--out",
        path(&out),
    ]));
    assert!(
        cutoff.contains("--filter") && cutoff.contains("50 Hz"),
        "{cutoff}"
    );
    std::fs::write(dir.path().join("bad.trc"), "PathFileType\t4\n").expect("write");
    let cut = assert_clean_failure(&mannequin(&[
        "ik",
        path(&dir.path().join("bad.trc")),
        "--set",
        "seed21",
        "--out",
        path(&out),
    ]));
    assert!(cut.contains("bad.trc"), "{cut}");
    assert!(!out.exists(), "nothing written");
}

/// The segment lengths of a profile's body, joint centre to joint centre (metres).
fn segments(profile: &body::Profile) -> Vec<(&'static str, f32)> {
    use body::Part;
    let body = body::Body::new(profile.size.clone());
    let length = |part| body.rest_offset(part).length();
    let shoulder = body.rest_offset(Part::LUpperArm);
    let hip = body.rest_offset(Part::LUpperLeg);
    // The chest's and the torso's offsets lead from the base to the shoulders' level.
    let trunk =
        body.rest_offset(Part::Torso).y + body.rest_offset(Part::Chest).y + shoulder.y - hip.y;
    vec![
        ("thigh", length(Part::LLowerLeg)),
        ("shank", length(Part::LFoot)),
        ("upper arm", length(Part::LLowerArm)),
        ("forearm", length(Part::LHand)),
        ("shoulder width", 2.0 * shoulder.x),
        ("hip to shoulder height", trunk),
        (
            "shoulder to crown",
            body.rest_offset(Part::Head).y - shoulder.y
                + body.end_site(Part::Head).map_or(0.0, |e| e.y),
        ),
    ]
}

/// A standing trial of `known` (the virtual markers of `set`) through `body from-markers`: the
/// fitted profile, and the marker RMS of the trial solved again with the fitted set.
fn fit_from_markers(
    dir: &Path,
    known: &body::Profile,
    set: &str,
    tag: &str,
) -> (body::Profile, f64) {
    let still = dir.join("still.toml");
    std::fs::write(
        &still,
        "name = \"still\"\nrepeat = \"once\"\nframe_rate = 30\n\n[[key]]\ntime = 0.0\n\n[[key]]\ntime = 1.0\n",
    )
    .expect("write");
    let profile = dir.join(format!("{tag}.toml"));
    std::fs::write(&profile, known.to_toml()).expect("write");
    let trc = dir.join(format!("{tag}.trc"));
    let made = mannequin(&[
        "markers",
        "--motion",
        path(&still),
        "--body",
        path(&profile),
        "--set",
        set,
        "--out",
        path(&trc),
    ]);
    assert!(made.status.success(), "{}", stderr_of(&made));
    let set_out = dir.join(format!("{tag}-set.toml"));
    let fitted = mannequin(&[
        "body",
        "from-markers",
        path(&trc),
        "--set",
        set,
        "--name",
        "fitted",
        "--set-out",
        path(&set_out),
    ]);
    assert!(fitted.status.success(), "{}", stderr_of(&fitted));
    let fitted_path = dir.join(format!("{tag}-fitted.toml"));
    std::fs::write(&fitted_path, &fitted.stdout).expect("write");
    let out = dir.join(format!("{tag}.bvh"));
    let report = dir.join(format!("{tag}.json"));
    let solved = mannequin(&[
        "ik",
        path(&trc),
        "--set",
        path(&set_out),
        "--body",
        path(&fitted_path),
        "--out",
        path(&out),
        "--report",
        path(&report),
    ]);
    assert!(solved.status.success(), "{}", stderr_of(&solved));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).expect("report")).expect("JSON");
    let rms = json["summary"]["rms_m"].as_f64().expect("rms_m");
    (body::Profile::load(&fitted_path).expect("fitted"), rms)
}

fn assert_same_segments(known: &body::Profile, fitted: &body::Profile, tag: &str) {
    for ((name, x), (_, y)) in segments(known).into_iter().zip(segments(fitted)) {
        assert!((x - y).abs() < 0.01, "{tag}: {name} {x} vs {y}");
    }
}

/// `mannequin body from-markers`: a standing trial of a known person gives back their segments.
#[test]
fn from_markers_gives_back_a_known_persons_segments() {
    let dir = tempfile::tempdir().expect("tempdir");
    for stature in [1.55, 1.95] {
        let known = body::Profile::from_stature(stature, "known").expect("profile");
        let tag = format!("{stature}");
        let (fitted, rms) = fit_from_markers(dir.path(), &known, "gait2354", &tag);
        for measure in [
            body::Measure::UpLegHeight,
            body::Measure::LoLegHeight,
            body::Measure::UpArmHeight,
            body::Measure::LoArmHeight,
            body::Measure::TorsoHeight,
            body::Measure::TorsoWidth,
            body::Measure::HeadHeight,
        ] {
            let (x, y) = (known.size.get(measure), fitted.size.get(measure));
            assert!((x - y).abs() < 0.01, "{stature} m: {measure:?} {x} vs {y}");
        }
        assert_same_segments(&known, &fitted, &tag);
        // The fitted set carries the trial: solving it again fits to a millimetre.
        assert!(rms < 1e-3, "{stature}: {rms}");
    }
}

/// A person whose proportions are not the table's (legs 8 % longer, arms 6 % shorter, shoulders
/// 4 cm wider than a 1.75 m table person): the standing trial sizes each segment, so the
/// fitted body has their segments, not the table's for their stature; with a lab's set
/// (gait2354) and with the seed's 21 markers.
#[test]
fn from_markers_sizes_each_segment_of_a_person_off_the_table() {
    use body::{Measure as M, Part};
    let dir = tempfile::tempdir().expect("tempdir");
    let mut known = body::Profile::from_stature(1.75, "known").expect("profile");
    let table = segments(&known);
    let body = body::Body::new(known.size.clone());
    let size = &mut known.size;
    // Each box lengthened or shortened by the share of its whole segment, joint to joint.
    for (measure, segment, factor) in [
        (M::UpLegHeight, Part::LLowerLeg, 1.08),
        (M::LoLegHeight, Part::LFoot, 1.08),
        (M::UpArmHeight, Part::LLowerArm, 0.94),
        (M::LoArmHeight, Part::LHand, 0.94),
    ] {
        let length = body.rest_offset(segment).length();
        size.set(measure, size.get(measure) + (factor - 1.0) * length)
            .expect("set");
    }
    size.set(M::TorsoWidth, size.get(M::TorsoWidth) + 0.04)
        .expect("set");
    for set in ["gait2354", "seed21"] {
        let (fitted, rms) = fit_from_markers(dir.path(), &known, set, set);
        assert_same_segments(&known, &fitted, set);
        assert!(rms < 1e-3, "{set}: {rms}");
    }
    // And they differ from the table's by more than the tolerance: the test could fail.
    for ((name, x), (_, y)) in table.iter().zip(segments(&known)) {
        if ["thigh", "shank", "upper arm", "shoulder width"].contains(name) {
            assert!((x - y).abs() > 0.019, "{name}: {x} vs {y}");
        }
    }
}
