//! `mannequin view` under Xvfb with lavapipe, driven by scripts: frame-sequential
//! presentation, the seed's controls, screenshots, resize, and the stats.

mod view_support;

use serde_json::Value;
use view_support::{assert_only_refused, body_rows, difference, read_png, view, view_ok};

fn write_script(dir: &std::path::Path, lines: &str) -> String {
    let path = dir.join("script.txt");
    std::fs::write(&path, lines).expect("write the script");
    path.to_string_lossy().into_owned()
}

/// The scripted run: ≥240 frames frame-sequential, a size change, zoom in stereo,
/// screenshots that change exactly where the script says, a bad line, and a resize.
#[test]
fn scripted_frame_sequential_run() {
    let dir = tempfile::tempdir().unwrap();
    let script = write_script(
        dir.path(),
        "# frame-sequential, still body: only the script changes the picture
stereo mode frame-sequential
animation off
wait 4
screenshot left.png
screenshot right.png
wait 2
screenshot left_again.png
fly to the moon
size torso_height 1.2
wait 1
screenshot taller.png
wait 1
zoom in
zoom in
wait 1
screenshot zoomed.png
swap-eyes
wait 1
screenshot swapped.png
swap-eyes
resize 640 360
wait 6
screenshot small.png
wait 200
",
    );
    let (stats, stderr) = view_ok(
        &["--script", &script, "--exit-after-frames", "260"],
        dir.path(),
    );
    assert_eq!(stats["frames_presented"], 260, "{stats}");
    assert_eq!(stats["present_mode"], "fifo");
    assert_eq!(stats["stereo_mode"], "frame-sequential");
    // Lavapipe has no presentation feedback: the eye order is counted, and says so.
    assert_eq!(stats["timing_source"], "none");
    assert_eq!(stats["eye_order"], "assumed");
    assert!(
        stderr.contains("assumed from counting presents"),
        "{stderr}"
    );
    assert_eq!(stats["eye_sequence"], "LR".repeat(32));
    assert_eq!(stats["repeated_refreshes"], 0);
    assert_eq!(stats["validation_enabled"], true);
    assert_eq!(stats["validation_errors"], 0, "{stderr}");
    // Nothing from the validation layer at all, teardown included (leaks are reported there,
    // after the stats were counted).
    // (The messenger's log lines carry the message kind: `kind=VALIDATION`.)
    assert!(!stderr.contains("kind="), "{stderr}");
    // The bad line is reported with its number and the run went on.
    let errors = stats["script_errors"].as_array().unwrap();
    assert_eq!(errors.len(), 1, "{stats}");
    assert_eq!(errors[0]["line"], 9);
    assert!(
        stderr.contains("script.txt:9: unknown command `fly to the moon`"),
        "{stderr}"
    );
    // The resize reached the swapchain.
    assert_eq!(
        (stats["width"].clone(), stats["height"].clone()),
        (Value::from(640), Value::from(360))
    );
    assert!(stats["swapchain_recreations"].as_u64().unwrap() >= 1);
    assert_eq!(stats["screenshots"].as_array().unwrap().len(), 7);

    let shot = |name: &str| read_png(&dir.path().join(name));
    let (left, right, left_again) = (shot("left.png"), shot("right.png"), shot("left_again.png"));
    assert_eq!((left.width, left.height), (1280, 720));
    // Consecutive presents show the two eyes: they differ (parallax) but only a little.
    let eyes = difference(&left, &right);
    assert!(eyes > 0.002 && eyes < 0.2, "left vs right: {eyes}");
    // Nothing changed in between: the same eye two presents later is the same picture.
    assert!(
        difference(&left, &left_again) < 0.0005,
        "left vs left again"
    );
    // The size change shows; so does the zoom, in stereo, and the body grows on screen.
    let taller = shot("taller.png");
    assert!(
        difference(&left_again, &taller) > 0.01,
        "size change not visible"
    );
    let zoomed = shot("zoomed.png");
    assert!(difference(&taller, &zoomed) > 0.05, "zoom not visible");
    let (top, bottom) = body_rows(&taller);
    let (zoomed_top, zoomed_bottom) = body_rows(&zoomed);
    assert!(
        zoomed_bottom - zoomed_top > bottom - top,
        "zoom in: body rows {top}..{bottom} -> {zoomed_top}..{zoomed_bottom}"
    );
    // Swap eyes: the left slot (same parity as `zoomed`) shows the right camera now.
    let swapped = shot("swapped.png");
    let swap = difference(&zoomed, &swapped);
    assert!(swap > 0.002, "swap-eyes changed nothing: {swap}");
    let small = shot("small.png");
    assert_eq!((small.width, small.height), (640, 360));
}

/// Each stereo mode presents, composes differently, and keeps validation quiet; the refresh
/// log written by a listener thread has one line per refresh, eyes alternating.
#[test]
fn every_mode_presents_and_the_refresh_log_alternates() {
    let dir = tempfile::tempdir().unwrap();
    let script = write_script(
        dir.path(),
        "animation off
wait 2
stereo mode anaglyph
wait 2
screenshot anaglyph.png
stereo mode sbs
wait 2
screenshot sbs.png
stereo mode mono
wait 2
screenshot mono.png
stereo on
wait 2
screenshot back.png
",
    );
    let log = dir.path().join("refreshes.jsonl");
    let (stats, stderr) = view_ok(
        &[
            "--script",
            &script,
            "--exit-after-frames",
            "40",
            "--width",
            "640",
            "--height",
            "360",
            "--refresh-log",
            &log.to_string_lossy(),
        ],
        dir.path(),
    );
    assert_eq!(stats["validation_errors"], 0, "{stderr}");
    // `stereo on` after mono returns to the last stereo mode.
    assert_eq!(stats["stereo_mode"], "sbs");
    let shot = |name: &str| read_png(&dir.path().join(name));
    let (anaglyph, sbs, mono, back) = (
        shot("anaglyph.png"),
        shot("sbs.png"),
        shot("mono.png"),
        shot("back.png"),
    );
    for (a, b, what) in [
        (&anaglyph, &sbs, "anaglyph vs sbs"),
        (&sbs, &mono, "sbs vs mono"),
        (&anaglyph, &mono, "anaglyph vs mono"),
    ] {
        assert!(difference(a, b) > 0.01, "{what}");
    }
    assert!(
        difference(&sbs, &back) < 0.0005,
        "stereo on brings sbs back"
    );
    // Side by side: the body appears twice, once in each half.
    let half = |image: &view_support::Image, right: bool| {
        let w = image.width as usize;
        image
            .pixels
            .chunks_exact(4)
            .enumerate()
            .filter(|(i, p)| {
                let x = i % w;
                (x >= w / 2) == right
                    && p[..3].iter().max().unwrap() - p[..3].iter().min().unwrap() > 60
            })
            .count()
    };
    assert!(half(&sbs, false) > 200 && half(&sbs, true) > 200);

    let text = std::fs::read_to_string(&log).expect("the refresh log");
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len() as u64, stats["refreshes"].as_u64().unwrap());
    assert_eq!(lines.len(), 40);
    for (index, line) in lines.iter().enumerate() {
        assert_eq!(line["refresh"], index as u64);
        assert_eq!(line["eye"], if index % 2 == 0 { "L" } else { "R" });
        assert_eq!(line["observed"], false);
    }
}

#[test]
fn bad_arguments_fail_cleanly_without_a_window() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.txt");
    let output = view(&["--script", &missing.to_string_lossy()], dir.path());
    let stderr = e2e::assert_clean_failure(&output);
    assert!(stderr.contains("missing.txt"), "{stderr}");
    let output = view(&["--stereo", "quad-buffer"], dir.path());
    let stderr = e2e::assert_clean_failure(&output);
    assert!(stderr.contains("quad-buffer"), "{stderr}");
    let output = view(&["--frames", "7"], dir.path());
    let stderr = e2e::assert_clean_failure(&output);
    assert!(stderr.contains("even"), "{stderr}");
}

#[test]
fn probe_reports_what_the_driver_offers() {
    let dir = tempfile::tempdir().unwrap();
    let output = view(&["--probe"], dir.path());
    let stdout = e2e::stdout_of(&output);
    assert!(output.status.success(), "{}", e2e::stderr_of(&output));
    assert!(stdout.contains("VK_KHR_present_wait"), "{stdout}");
    assert!(stdout.contains("VK_NV_display_stereo"), "{stdout}");
    assert!(stdout.contains("timing source:"), "{stdout}");
}

/// Fullscreen covers the chosen monitor (Xvfb has one, and no window manager: the viewer
/// sizes the window itself); an unknown monitor is a clean error naming the ones there are.
#[test]
fn fullscreen_on_a_chosen_monitor() {
    let dir = tempfile::tempdir().unwrap();
    let (stats, stderr) = view_ok(
        &[
            "--fullscreen",
            "--monitor",
            "0",
            "--width",
            "320",
            "--height",
            "240",
            "--exit-after-frames",
            "10",
        ],
        dir.path(),
    );
    let (width, height) = (
        stats["width"].as_u64().unwrap(),
        stats["height"].as_u64().unwrap(),
    );
    assert!(width >= 640 && height >= 480, "{width}x{height}: {stderr}");
    let output = view(&["--fullscreen", "--monitor", "7"], dir.path());
    let stderr = e2e::assert_clean_failure(&output);
    assert!(
        stderr.contains("--monitor `7` matches none of: 0:"),
        "{stderr}"
    );
}

/// The File and Human menus' file commands: a profile saved with a new name and size loads
/// back; the seed's tables load as data (the 16-column one is refused with its line); a
/// missing file is a script error, not the end of the run.
#[test]
fn file_commands_load_save_and_report_bad_files() {
    let dir = tempfile::tempdir().unwrap();
    let walk = e2e::legacy_fixture("walk.txt");
    let bad_walk = e2e::legacy_fixture("walk-small-amplitude-as-printed.txt");
    let script = write_script(
        dir.path(),
        &format!(
            "name Ann Lee
size up_leg_height 0.6
body save ann.toml
size restore
body load ann.toml
data load {}
data load {}
clip load missing-clip.toml
wait 3
body save ann-again.toml
",
            walk.display(),
            bad_walk.display()
        ),
    );
    let (stats, stderr) = view_ok(
        &[
            "--script",
            &script,
            "--exit-after-frames",
            "8",
            "--width",
            "320",
            "--height",
            "240",
        ],
        dir.path(),
    );
    let saved = std::fs::read_to_string(dir.path().join("ann.toml")).expect("ann.toml");
    assert!(saved.contains("name = \"Ann Lee\""), "{saved}");
    assert!(saved.contains("up_leg_height = 0.6"), "{saved}");
    // Loaded back after `size restore`: the second save has the loaded size.
    let again = std::fs::read_to_string(dir.path().join("ann-again.toml")).unwrap();
    assert!(again.contains("up_leg_height = 0.6"), "{again}");
    let errors = stats["script_errors"].as_array().unwrap();
    let lines: Vec<u64> = errors.iter().map(|e| e["line"].as_u64().unwrap()).collect();
    assert_eq!(lines, vec![7, 8], "{errors:?}\n{stderr}");
    assert!(
        errors[1]["message"]
            .as_str()
            .unwrap()
            .contains("missing-clip.toml"),
        "{errors:?}"
    );
}

/// A capture in the viewer: opened from a script, paused, moved by the time slider and stepped
/// one frame at a time; the picture changes with the frame and comes back with it.
#[test]
fn a_capture_steps_frame_by_frame() {
    let Some(walk) = e2e::fixture("mocap/cmu-07_01-walk.bvh") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let script = write_script(
        dir.path(),
        &format!(
            "stereo mode mono
motion load {}
pause
seek 1.0
wait 2
screenshot at_1s.png
step 12
wait 2
screenshot later.png
step -12
wait 2
screenshot at_1s_again.png
speed 0.25
speed 3
play
wait 2
",
            walk.display()
        ),
    );
    let (stats, stderr) = view_ok(
        &["--script", &script, "--exit-after-frames", "40"],
        dir.path(),
    );
    assert_only_refused(
        &stats,
        &stderr,
        "speed 3",
        "`speed` expects a speed from 0.25 to 2",
    );
    let at = read_png(&dir.path().join("at_1s.png"));
    let later = read_png(&dir.path().join("later.png"));
    let again = read_png(&dir.path().join("at_1s_again.png"));
    assert!(
        difference(&at, &later) > 0.001,
        "a tenth of a second of walking shows"
    );
    assert_eq!(
        difference(&at, &again),
        0.0,
        "stepping back returns to the frame"
    );
}

#[test]
fn person_commands_keep_load_rename_and_trash_people() {
    let dir = tempfile::tempdir().unwrap();
    let script = write_script(
        dir.path(),
        "name Ann Lee
size up_leg_height 0.6
person save
size up_leg_height 0.7
person save
person replace
person rename Ann Lee -> Ann Smith
size restore
name Bob
person save
person load ann smith
wait 2
person delete Bob
person load Bob
",
    );
    let (stats, stderr) = view_ok(
        &[
            "--script",
            &script,
            "--exit-after-frames",
            "8",
            "--width",
            "320",
            "--height",
            "240",
        ],
        dir.path(),
    );
    let library = dir.path().join("people");
    let ann = std::fs::read_to_string(library.join("ann-smith.toml")).expect("Ann's file");
    assert!(ann.contains("name = \"Ann Smith\""), "{ann}");
    assert!(ann.contains("up_leg_height = 0.7"), "replaced: {ann}");
    assert!(!library.join("ann-lee.toml").exists(), "renamed away");
    let bob = std::fs::read_to_string(library.join("trash/bob.toml")).expect("Bob in the trash");
    assert!(bob.contains("name = \"Bob\""), "{bob}");
    assert!(!library.join("bob.toml").exists());
    // The person at exit is the one loaded by name, under their new name.
    assert_eq!(stats["body_name"], "Ann Smith", "{stats}");
    assert_eq!(stats["body_measures"]["up_leg_height"], 0.7, "{stats}");
    let errors = stats["script_errors"].as_array().unwrap();
    let lines: Vec<u64> = errors.iter().map(|e| e["line"].as_u64().unwrap()).collect();
    // Line 5: another "Ann Lee" without a confirmation; line 14: Bob is in the trash.
    assert_eq!(lines, vec![5, 14], "{errors:?}\n{stderr}");
    assert!(
        errors[0]["message"]
            .as_str()
            .unwrap()
            .contains("confirmation"),
        "{errors:?}"
    );
}

/// Pixels below the menu bar that `is_colour` accepts.
fn count_pixels(image: &view_support::Image, is_colour: impl Fn(f32, f32, f32) -> bool) -> usize {
    let skip = 24 * image.width as usize * 4;
    image.pixels[skip..]
        .chunks_exact(4)
        .filter(|p| is_colour(f32::from(p[0]), f32::from(p[1]), f32::from(p[2])))
        .count()
}

/// The range beads and spokes: yellow to orange without blue, which no part of the body is.
fn range_colour(r: f32, g: f32, b: f32) -> bool {
    r > 120.0 && g > 0.4 * r && b < 0.12 * r
}

/// The violation tint: magenta.
fn violation_colour(r: f32, g: f32, b: f32) -> bool {
    r > 120.0 && g < 0.3 * r && b > 0.6 * r
}

#[test]
fn limit_commands_edit_show_tint_count_and_save() {
    let dir = tempfile::tempdir().unwrap();
    let script = write_script(
        dir.path(),
        "animation off
stereo mode mono
wait 2
screenshot plain.png
limit show l_shoulder z
wait 2
screenshot range.png
limit show off
limit l_knee x 200 300
wait 2
screenshot tinted.png
limit l_knee clamped on
body save limits.toml
limit restore
limit r_knee x 200 300
limit r_knee w 0 1
wait 2
quit
",
    );
    let (stats, stderr) = view_ok(
        &["--script", &script, "--width", "480", "--height", "360"],
        dir.path(),
    );
    let shot = |name: &str| view_support::read_png(&dir.path().join(name));
    let (plain, range, tinted) = (shot("plain.png"), shot("range.png"), shot("tinted.png"));
    assert_eq!(
        count_pixels(&plain, range_colour),
        0,
        "no range drawn at first"
    );
    let beads = count_pixels(&range, range_colour);
    // Abduction sweeps the arm in the frontal plane, the camera's view.
    assert!(beads > 100, "the shoulder's range is drawn: {beads} pixels");
    assert_eq!(count_pixels(&range, violation_colour), 0);
    assert_eq!(
        count_pixels(&plain, violation_colour),
        0,
        "the still pose is in range"
    );
    let tint = count_pixels(&tinted, violation_colour);
    assert!(
        tint > 100,
        "the shank outside 200…300° is tinted: {tint} pixels"
    );
    assert_eq!(count_pixels(&tinted, range_colour), 0, "`limit show off`");

    let saved = std::fs::read_to_string(dir.path().join("limits.toml")).unwrap();
    assert!(
        saved.contains(
            "[limits.l_knee]\nx = [200.0, 300.0]\ny = [0.0, 0.0]\nz = [0.0, 0.0]\nclamped = true"
        ),
        "{saved}"
    );
    // The count at exit is the list `animate --limits warn` gives for the same limits, which
    // is longer than the default limits' (the right knee is below 200° at every key).
    let warnings = |profile: Option<&std::path::Path>| {
        let mut args = vec!["animate", "--frames", "2", "--limits", "warn"];
        let path;
        if let Some(profile) = profile {
            path = profile.to_string_lossy().into_owned();
            args.extend(["--body", &path]);
        }
        let animate = e2e::mannequin(&args);
        assert!(animate.status.success(), "{}", e2e::stderr_of(&animate));
        e2e::stderr_of(&animate)
            .lines()
            .filter(|l| l.contains("above its maximum") || l.contains("below its minimum"))
            .count()
    };
    let right_knee = dir.path().join("right-knee.toml");
    std::fs::write(&right_knee, "[limits.r_knee]\nx = [200.0, 300.0]\n").unwrap();
    let expected = warnings(Some(&right_knee));
    assert!(expected > warnings(None), "{expected}");
    assert_eq!(
        stats["limit_violations"].as_u64().unwrap() as usize,
        expected,
        "{stats}"
    );
    let errors = stats["script_errors"].as_array().unwrap();
    assert_eq!(errors.len(), 1, "{errors:?}\n{stderr}");
    assert_eq!(errors[0]["line"], 16, "{errors:?}");
}

/// Issue 13: a script line the window cannot follow (a size beyond the surface, a screenshot that
/// cannot be written, a change of a setting that is off, an implausible size) is refused by its
/// line number and the run goes on to the end.
#[test]
fn lines_that_cannot_run_are_refused_by_number_and_the_run_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("taken.png"), b"keep").unwrap();
    std::fs::create_dir(dir.path().join("folder")).unwrap();
    let script = write_script(
        dir.path(),
        "resize 20000 100
resize 100000 100000
screenshot /proc/nope.png
screenshot no/such/folder/a.png
screenshot taken.png
screenshot folder
animation off
frames more
size torso_height 50
body save folder
wait 2
screenshot fine.png
wait 2
",
    );
    let (stats, stderr) = view_ok(
        &[
            "--script",
            &script,
            "--exit-after-frames",
            "12",
            "--width",
            "320",
            "--height",
            "240",
        ],
        dir.path(),
    );
    assert_eq!(stats["frames_presented"], 12, "{stderr}");
    let errors = stats["script_errors"].as_array().unwrap();
    let message = |line: u64| {
        errors
            .iter()
            .find(|e| e["line"] == line)
            .and_then(|e| e["message"].as_str())
            .unwrap_or_else(|| panic!("no error for line {line}: {errors:?}\n{stderr}"))
            .to_string()
    };
    let lines: Vec<u64> = errors.iter().map(|e| e["line"].as_u64().unwrap()).collect();
    assert_eq!(
        lines,
        vec![1, 2, 3, 4, 5, 6, 8, 9, 10],
        "{errors:?}\n{stderr}"
    );
    assert!(message(1).contains("resize 20000 100"), "{}", message(1));
    assert!(message(2).contains("at most 16384"), "{}", message(2));
    assert!(message(3).contains("/proc/nope.png"), "{}", message(3));
    assert!(message(4).contains("does not exist"), "{}", message(4));
    assert!(message(5).contains("already exists"), "{}", message(5));
    assert!(message(6).contains("is a directory"), "{}", message(6));
    assert!(message(8).contains("animation is off"), "{}", message(8));
    assert!(
        message(9).starts_with("torso_height = 50 is out of range") && message(9).contains("from"),
        "{}",
        message(9)
    );
    assert!(message(10).contains("is a directory"), "{}", message(10));
    assert_eq!(
        std::fs::read(dir.path().join("taken.png")).unwrap(),
        b"keep"
    );
    assert!(
        dir.path().join("fine.png").exists(),
        "the run went on: {stderr}"
    );
    assert_eq!(stats["width"], 320, "the window kept its size");
}

/// Issue 13: window sizes follow the one rule of `render --size`, refused before any window;
/// `--exit-after-frames 0`, and emitter options without `--emitter`, are refused too.
#[test]
fn impossible_windows_and_options_without_effect_are_refused_at_start() {
    let dir = tempfile::tempdir().unwrap();
    for (args, expected) in [
        (
            &["--width", "100000", "--height", "100000"][..],
            "at most 16384",
        ),
        (&["--width", "20000"][..], "at most 16384"),
        (&["--width", "0"][..], "at least 1"),
        (&["--exit-after-frames", "0"][..], "--exit-after-frames"),
        (&["--emitter-protocol", "bytes"][..], "--emitter"),
        (&["--emitter-swap"][..], "--emitter"),
    ] {
        let output = view(args, dir.path());
        let stderr = e2e::assert_clean_failure(&output);
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
}

/// Issue 13: the stats and refresh log are checked when the viewer starts, not lost at exit;
/// an existing one is kept unless --overwrite.
#[test]
fn outputs_are_checked_before_the_window_opens() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("old.json"), b"keep").unwrap();
    for (option, path, expected) in [
        ("--stats", "/nonexist/s.json", "does not exist"),
        ("--refresh-log", "/proc/log.jsonl", "cannot write"),
        ("--stats", ".", "is a directory"),
        ("--stats", "old.json", "already exists"),
    ] {
        let started = std::time::Instant::now();
        let output = view(&[option, path, "--exit-after-frames", "1"], dir.path());
        let stderr = e2e::assert_clean_failure(&output);
        assert!(
            stderr.contains(path) && stderr.contains(expected),
            "{stderr}"
        );
        assert!(
            !stderr.contains("Vulkan device ready"),
            "refused before the window: {stderr}"
        );
        assert!(started.elapsed() < std::time::Duration::from_secs(20));
    }
    assert_eq!(std::fs::read(dir.path().join("old.json")).unwrap(), b"keep");
    let output = view(
        &[
            "--stats",
            "old.json",
            "--overwrite",
            "--exit-after-frames",
            "2",
            "--width",
            "64",
            "--height",
            "64",
        ],
        dir.path(),
    );
    assert!(output.status.success(), "{}", e2e::stderr_of(&output));
    let text = std::fs::read_to_string(dir.path().join("old.json")).unwrap();
    assert!(text.contains("frames_presented"), "{text}");
}

/// The expert as a ghost (`--ghost`): drawn over the trainee and beside it, hidden and shown,
/// the trainee coloured by deviation, the swing's events jumped to; bad commands refused.
#[test]
fn an_experts_swing_plays_as_a_ghost_through_the_events() {
    let (Some(trainee), Some(expert)) = (
        e2e::fixture("mocap/cmu-64_04-golf-swing.bvh"),
        e2e::fixture("mocap/cmu-64_01-golf-swing-daz-skeleton.bvh"),
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let script = write_script(
        dir.path(),
        "stereo mode mono
event top
wait 2
screenshot over.png
ghost off
wait 2
screenshot alone.png
ghost on
ghost beside on
wait 2
screenshot beside.png
ghost beside off
deviation on
wait 2
screenshot heat.png
event impact
wait 2
screenshot impact.png
event nowhere
",
    );
    let (stats, stderr) = view_ok(
        &[
            "--motion",
            trainee.to_str().unwrap(),
            "--ghost",
            expert.to_str().unwrap(),
            "--script",
            &script,
            "--exit-after-frames",
            "30",
        ],
        dir.path(),
    );
    assert_only_refused(&stats, &stderr, "event nowhere", "`event` expects an event");
    let shot = |name: &str| read_png(&dir.path().join(name));
    let (over, alone, beside, heat, impact) = (
        shot("over.png"),
        shot("alone.png"),
        shot("beside.png"),
        shot("heat.png"),
        shot("impact.png"),
    );
    assert!(difference(&over, &alone) > 0.005, "the ghost is drawn");
    assert!(difference(&over, &beside) > 0.005, "beside is elsewhere");
    assert!(difference(&over, &heat) > 0.002, "the deviation colours");
    assert!(difference(&heat, &impact) > 0.005, "impact is another pose");
    // Beside, the ghost takes the space to the trainee's right that is empty without it.
    let right_half = |image: &view_support::Image| {
        let mut copy = image.pixels.clone();
        for row in copy.chunks_exact_mut(image.width as usize * 4) {
            row[..image.width as usize * 2].fill(0);
        }
        view_support::Image {
            pixels: copy,
            ..*image
        }
    };
    assert!(difference(&right_half(&alone), &right_half(&beside)) > 0.005);
}

/// A swing as its own ghost lines up with itself at every frame: the ghost (drawn a little
/// thinner) stays hidden inside the trainee, at an event and between two.
#[test]
fn a_swing_as_its_own_ghost_is_hidden_inside_it() {
    let Some(swing) = e2e::fixture("mocap/cmu-64_04-golf-swing.bvh") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let script = write_script(
        dir.path(),
        "stereo mode mono
event mid_downswing
step 3
wait 2
screenshot with.png
ghost off
wait 2
screenshot without.png
ghost on
ghost beside on
wait 2
screenshot beside.png
",
    );
    let swing = swing.to_str().unwrap();
    view_ok(
        &[
            "--motion",
            swing,
            "--ghost",
            swing,
            "--script",
            &script,
            "--exit-after-frames",
            "16",
        ],
        dir.path(),
    );
    let with = read_png(&dir.path().join("with.png"));
    let without = read_png(&dir.path().join("without.png"));
    assert!(
        difference(&with, &without) < 0.0005,
        "{}",
        difference(&with, &without)
    );
}

/// A ghost needs the trainee's swing from a file, and its commands need a ghost.
#[test]
fn ghost_commands_without_a_swing_are_refused() {
    let Some(swing) = e2e::fixture("mocap/cmu-64_04-golf-swing.bvh") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let script = write_script(
        dir.path(),
        &format!("event top\ndeviation on\nghost load {}\n", swing.display()),
    );
    let (stats, _) = view_ok(
        &["--script", &script, "--exit-after-frames", "8"],
        dir.path(),
    );
    let messages: Vec<&str> = stats["script_errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["message"].as_str().unwrap())
        .collect();
    assert_eq!(messages.len(), 3, "{messages:?}");
    assert!(messages[0].contains("no ghost"), "{messages:?}");
    assert!(messages[1].contains("no ghost"), "{messages:?}");
    assert!(messages[2].contains("open it first"), "{messages:?}");
}

/// With a ghost in the scene, frame-sequential presentation keeps its eyes in order.
#[test]
fn a_ghost_keeps_the_eyes_alternating() {
    let (Some(trainee), Some(expert)) = (
        e2e::fixture("mocap/cmu-64_04-golf-swing.bvh"),
        e2e::fixture("mocap/cmu-64_01-golf-swing-daz-skeleton.bvh"),
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let script = write_script(dir.path(), "deviation on\nplay\n");
    let (stats, stderr) = view_ok(
        &[
            "--motion",
            trainee.to_str().unwrap(),
            "--ghost",
            expert.to_str().unwrap(),
            "--stereo",
            "frame-sequential",
            "--script",
            &script,
            "--exit-after-frames",
            "40",
        ],
        dir.path(),
    );
    assert_eq!(stats["stereo_mode"], "frame-sequential");
    let sequence = stats["eye_sequence"].as_str().unwrap();
    assert!(
        !sequence.is_empty() && sequence.as_bytes().chunks(2).all(|pair| pair == b"LR"),
        "{sequence}"
    );
    assert_eq!(stats["repeated_refreshes"], 0);
    assert_eq!(stats["validation_errors"], 0, "{stderr}");
    assert_eq!(
        stats["script_errors"].as_array().unwrap().len(),
        0,
        "{stats}"
    );
}

/// The mannequin's torso blue, which the skin does not have.
fn torso_blue(r: f32, g: f32, b: f32) -> bool {
    b > 100.0 && b > 1.6 * r && b > 1.3 * g
}

/// Skin tone: red over green over blue.
fn skin_tone(r: f32, g: f32, b: f32) -> bool {
    r > 100.0 && g > 0.45 * r && g < 0.9 * r && b < 0.85 * g
}

#[test]
fn the_look_command_switches_between_skin_and_mannequin_and_the_skin_follows_the_size() {
    let dir = tempfile::tempdir().unwrap();
    let script = write_script(
        dir.path(),
        "stereo mode mono
pause
wait 2
screenshot skin.png
look mannequin
wait 2
screenshot mannequin.png
look skin
size up_leg_width 0.34
wait 2
screenshot wide.png
look plastic
",
    );
    let (stats, stderr) = view_ok(
        &["--script", &script, "--exit-after-frames", "20"],
        dir.path(),
    );
    assert_only_refused(
        &stats,
        &stderr,
        "look plastic",
        "`look` expects skin or mannequin",
    );
    let skin = read_png(&dir.path().join("skin.png"));
    let mannequin = read_png(&dir.path().join("mannequin.png"));
    let wide = read_png(&dir.path().join("wide.png"));
    assert!(
        count_pixels(&skin, skin_tone) > 2000,
        "the default look is the skin"
    );
    assert_eq!(
        count_pixels(&skin, torso_blue),
        0,
        "the skin has no blue torso"
    );
    assert!(
        count_pixels(&mannequin, torso_blue) > 1000,
        "the mannequin's torso"
    );
    assert!(
        count_pixels(&wide, skin_tone) > count_pixels(&skin, skin_tone) + 300,
        "wider thighs: more skin"
    );
}
