//! `mannequin markers`: virtual markers of a motion on a body, as a TRC file.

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
