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
    assert!(stderr.contains("is a directory"), "{stderr}");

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

/// Issue 13: every target is checked before the first frame is drawn; an existing one (without
/// --overwrite) means nothing at all is written.
#[test]
fn one_existing_target_means_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let seq = dir.path().join("seqp");
    std::fs::create_dir(&seq).unwrap();
    std::fs::write(seq.join("frame-0002.png"), "old").unwrap();
    let stderr = render_fails(&[
        "--size",
        "32x32",
        "--frames",
        "0..4",
        "--out",
        seq.to_str().unwrap(),
    ]);
    assert!(
        stderr.contains("frame-0002.png") && stderr.contains("already exists"),
        "{stderr}"
    );
    assert_eq!(
        entries(&seq),
        vec!["frame-0002.png".to_string()],
        "no frame written"
    );
    std::fs::write(dir.path().join("pp-right.png"), "old").unwrap();
    let pair = dir.path().join("pp.png");
    let stderr = render_fails(&[
        "--size",
        "32x32",
        "--stereo",
        "pair",
        "--out",
        pair.to_str().unwrap(),
    ]);
    assert!(stderr.contains("pp-right.png"), "{stderr}");
    assert!(
        !dir.path().join("pp-left.png").exists(),
        "the left eye is not written"
    );
    assert_eq!(
        std::fs::read(dir.path().join("pp-right.png")).unwrap(),
        b"old"
    );
}

/// Issue 13: a sequence beyond the per-run limit is refused at once, naming the limit, before
/// any folder is made (it used to allocate every frame's job up front and abort).
#[test]
fn a_huge_frame_range_is_refused_with_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let started = std::time::Instant::now();
    let stderr = render_fails(&["--frames", "0..1000000000", "--out", out.to_str().unwrap()]);
    assert!(stderr.contains("at most 100000"), "{stderr}");
    assert!(started.elapsed() < std::time::Duration::from_secs(10));
    assert!(!out.exists(), "no folder made");
}

/// Issue 13: PNG is what render writes: another extension is refused, none gets `.png`.
#[test]
fn outputs_are_png_names() {
    let dir = tempfile::tempdir().unwrap();
    let jpg = dir.path().join("x.jpg");
    let stderr = render_fails(&["--size", "32x32", "--out", jpg.to_str().unwrap()]);
    assert!(
        stderr.contains("x.jpg") && stderr.contains(".png"),
        "{stderr}"
    );
    assert!(entries(dir.path()).is_empty());
    let bare = dir.path().join("pp");
    let output = mannequin(&[
        "render",
        "--limits",
        "off",
        "--size",
        "32x32",
        "--stereo",
        "pair",
        "--out",
        bare.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", e2e::stderr_of(&output));
    let mut written = entries(dir.path());
    written.sort();
    assert_eq!(
        written,
        vec!["pp-left.png".to_string(), "pp-right.png".to_string()]
    );
}

/// Issue 13: `--device N` selects by index only: a digit that occurs in the only device's name
/// (llvmpipe's "LLVM 15.0.6") is not that device.
#[test]
fn a_device_number_is_an_index_not_part_of_a_name() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("x.png");
    let output = std::process::Command::new(e2e::mannequin_bin())
        .args(["render", "--limits", "off", "--size", "8x8", "--out"])
        .arg(&out)
        .env("MANNEQUIN_LOG", "info")
        .output()
        .expect("mannequin runs");
    let log = e2e::stderr_of(&output);
    assert!(output.status.success(), "{log}");
    let name = log
        .lines()
        .find(|l| l.contains("Vulkan device ready"))
        .and_then(|l| l.split("device=").nth(1))
        .unwrap_or_else(|| panic!("the device is logged: {log}"))
        .to_string();
    let digit = name
        .chars()
        .find(|c| c.is_ascii_digit() && *c > '1')
        .unwrap_or_else(|| panic!("the test needs a digit above 1 in the device name {name}"));
    let second = dir.path().join("y.png");
    let stderr = render_fails(&[
        "--device",
        &digit.to_string(),
        "--size",
        "8x8",
        "--out",
        second.to_str().unwrap(),
    ]);
    assert!(
        stderr.contains("matches none of") && stderr.contains("0: "),
        "{stderr}"
    );
    assert!(!second.exists());
}
