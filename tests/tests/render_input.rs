//! Bad input to `mannequin render`: clear errors, no panic, and no file left behind.

use e2e::{assert_clean_failure, mannequin};

fn render_fails(args: &[&str]) -> String {
    let mut all = vec!["render", "--limits", "off"];
    all.extend_from_slice(args);
    assert_clean_failure(&mannequin(&all))
}

fn entries(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("the test folder lists")
        .map(|e| {
            e.expect("a folder entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect()
}

#[test]
fn impossible_sizes_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let out = out.to_str().unwrap();
    for (size, expected) in [
        ("0x100", "at least 1 pixel"),
        ("100x0", "at least 1 pixel"),
        ("100000x100000", "at most 16384"),
        ("16384x16384", "megapixels"),
        ("wide", "expected WIDTHxHEIGHT"),
        ("12x-3", "expected WIDTHxHEIGHT"),
    ] {
        let stderr = render_fails(&["--size", size, "--out", out]);
        assert!(
            stderr.contains(size) && stderr.contains(expected),
            "{size}: {stderr}"
        );
    }
    let folder = dir.path().join("frames");
    let folder = folder.to_str().unwrap();
    let odd = render_fails(&[
        "--size", "101x50", "--stereo", "sbs", "--frames", "0..2", "--out", folder,
    ]);
    assert!(odd.contains("even width"), "{odd}");
    let odd = render_fails(&["--size", "101x50", "--stereo", "sbs", "--out", out]);
    assert!(
        odd.contains("101x50") && odd.contains("even width"),
        "{odd}"
    );
    assert!(
        entries(dir.path()).is_empty(),
        "nothing written: {:?}",
        entries(dir.path())
    );
}

#[test]
fn an_unwritable_output_is_named_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no/such/folder/x.png");
    let stderr = render_fails(&["--size", "32x32", "--out", missing.to_str().unwrap()]);
    assert!(
        stderr.contains("does not exist") && stderr.contains("no/such/folder"),
        "{stderr}"
    );

    let stderr = render_fails(&["--size", "32x32", "--out", dir.path().to_str().unwrap()]);
    assert!(stderr.contains("is a folder"), "{stderr}");

    // /proc refuses new files even to root.
    let stderr = render_fails(&["--size", "32x32", "--out", "/proc/mannequin.png"]);
    assert!(
        stderr.contains("/proc/mannequin.png") && stderr.contains("cannot write"),
        "{stderr}"
    );

    // --frames into something that is a file.
    let file = dir.path().join("plain.txt");
    std::fs::write(&file, "keep me").unwrap();
    let stderr = render_fails(&[
        "--frames",
        "0..3",
        "--size",
        "32x32",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(
        stderr.contains("folder") && stderr.contains("plain.txt"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    assert_eq!(
        entries(dir.path()),
        vec!["plain.txt".to_string()],
        "nothing else written"
    );
}

#[test]
fn bad_frames_and_cameras_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let out = out.to_str().unwrap();
    let stderr = render_fails(&["--frames", "9..3", "--out", out]);
    assert!(
        stderr.contains("9..3") && stderr.contains("no frame"),
        "{stderr}"
    );
    let stderr = render_fails(&["--frame", "1", "--frames", "0..2", "--out", out]);
    assert!(
        stderr.contains("--frame") && stderr.contains("--frames"),
        "{stderr}"
    );
    let stderr = render_fails(&["--camera-distance", "0", "--out", out]);
    assert!(stderr.contains("in front of the camera"), "{stderr}");
    let stderr = render_fails(&["--eye-separation", "-1", "--out", out]);
    assert!(stderr.contains("must not be negative"), "{stderr}");
    let stderr = render_fails(&["--stereo", "hologram", "--out", out]);
    assert!(stderr.contains("hologram"), "{stderr}");
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn an_existing_file_is_kept_unless_overwrite_replaces_it_whole() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    std::fs::write(&out, "old").unwrap();
    let args = [
        "render",
        "--limits",
        "off",
        "--size",
        "40x30",
        "--out",
        out.to_str().unwrap(),
    ];
    let stderr = render_fails(&args[3..]);
    assert!(stderr.contains("already exists"), "{stderr}");
    assert_eq!(std::fs::read(&out).unwrap(), b"old");
    let output = mannequin(&[&args[..], &["--overwrite"]].concat());
    assert!(output.status.success());
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    assert_eq!(
        entries(dir.path()),
        vec!["x.png".to_string()],
        "no temporary file left"
    );
}

#[test]
fn a_machine_without_a_vulkan_driver_is_told_what_to_install() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("x.png");
    let output = std::process::Command::new(e2e::mannequin_bin())
        .args(["render", "--limits", "off", "--size", "32x32", "--out"])
        .arg(&out)
        .env("VK_DRIVER_FILES", dir.path().join("no-such-driver.json"))
        .output()
        .expect("mannequin runs");
    let stderr = assert_clean_failure(&output);
    assert!(
        stderr.contains("no Vulkan device") && stderr.contains("mesa-vulkan-drivers"),
        "{stderr}"
    );
    assert!(entries(dir.path()).is_empty());
}

#[test]
fn a_forced_device_that_is_missing_is_named() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("x.png");
    let stderr = render_fails(&[
        "--device",
        "no-such-gpu",
        "--size",
        "32x32",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        stderr.contains("no-such-gpu") && stderr.contains("matches none of"),
        "{stderr}"
    );
    assert!(entries(dir.path()).is_empty());
}
