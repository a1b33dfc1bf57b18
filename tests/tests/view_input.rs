//! The viewer used as a person would: keyboard shortcuts, clicks in the menu bar, the size
//! dialog filled in and confirmed, a file prompt, Esc to quit — real X input events from `xdotool` (Debian
//! package `xdotool`, installed by tools/env.sh) on the test display.

mod view_support;

use std::process::{Child, Command};
use std::time::{Duration, Instant};

use view_support::{body_rows, display, read_png, spawn_view, Image};

fn xdotool(args: &[&str]) -> String {
    let output = Command::new("xdotool")
        .args(args)
        .env("DISPLAY", display())
        .output()
        .expect("xdotool is installed (Debian package xdotool)");
    assert!(
        output.status.success(),
        "xdotool {args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).trim().to_string()
}

fn pause() {
    std::thread::sleep(Duration::from_millis(600));
}

/// Waits for the viewer's window and gives it the keyboard.
fn window_of(child: &mut Child) -> String {
    let started = Instant::now();
    loop {
        assert!(
            child.try_wait().expect("the viewer").is_none(),
            "the viewer exited before opening its window"
        );
        let found = Command::new("xdotool")
            .args(["search", "--name", "^Mannequin$"])
            .env("DISPLAY", display())
            .output()
            .expect("xdotool runs");
        let id = String::from_utf8_lossy(&found.stdout)
            .lines()
            .next()
            .unwrap_or_default()
            .to_string();
        if !id.is_empty() {
            // Let it present a few frames first.
            std::thread::sleep(Duration::from_secs(2));
            xdotool(&["windowfocus", "--sync", &id]);
            return id;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no viewer window"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

fn click(window: &str, x: u32, y: u32) {
    xdotool(&[
        "mousemove",
        "--window",
        window,
        &x.to_string(),
        &y.to_string(),
        "click",
        "1",
    ]);
    pause();
}

fn key(keys: &[&str]) {
    xdotool(&[&["key", "--delay", "50"], keys].concat());
    pause();
}

/// Saturated pixels in the left and the right half (the body is saturated, the rest grey).
fn body_pixels_by_half(image: &Image) -> (usize, usize) {
    let width = image.width as usize;
    let mut halves = (0, 0);
    for (index, pixel) in image.pixels.chunks_exact(4).enumerate() {
        let max = pixel[..3].iter().max().copied().unwrap_or(0);
        let min = pixel[..3].iter().min().copied().unwrap_or(0);
        if max - min > 60 {
            if index % width < width / 2 {
                halves.0 += 1;
            } else {
                halves.1 += 1;
            }
        }
    }
    halves
}

#[test]
fn shortcuts_menus_and_the_size_dialog() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("still.txt");
    std::fs::write(&script, "animation off\n").unwrap();
    let stats = dir.path().join("stats.json");
    let mut child = spawn_view(
        &[
            "--width",
            "800",
            "--height",
            "450",
            "--stereo",
            "anaglyph",
            "--script",
            &script.to_string_lossy(),
            "--stats",
            &stats.to_string_lossy(),
        ],
        dir.path(),
    );
    let window = window_of(&mut child);
    let shot = |n: u32| read_png(&dir.path().join(format!("mannequin-{n}.png")));

    key(&["p"]); // File › Screenshot: mannequin-1.png
    key(&["z", "z"]); // File › Zoom In, twice
    key(&["p"]);
    click(&window, 60, 11); // the Stereo menu
    click(&window, 70, 99); // its sbs item
    key(&["p"]);
    key(&["h"]); // Human › Change Size...
    click(&window, 230, 66); // the dialog's Name field
    key(&["ctrl+a"]);
    xdotool(&["type", "--delay", "30", "Ann Lee"]);
    click(&window, 230, 88); // torso_height
    key(&["ctrl+a"]);
    xdotool(&["type", "--delay", "30", "1.2"]);
    click(&window, 36, 396); // OK
    click(&window, 19, 11); // the File menu
    click(&window, 60, 318); // Save body profile... (below Open motion, Compare with, Open markers)
    click(&window, 160, 84); // its File field
    xdotool(&["type", "--delay", "30", "ann.toml"]);
    key(&["Return"]);
    key(&["Escape"]); // File › Quit

    let started = Instant::now();
    while child.try_wait().expect("the viewer").is_none() {
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "Esc did not quit"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    let output = child.wait_with_output().expect("the viewer's output");
    let stderr = e2e::stderr_of(&output);
    assert!(output.status.success(), "{stderr}");
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();

    // Zoom in by keyboard: the body grows.
    let (first, zoomed, sbs) = (shot(1), shot(2), shot(3));
    let (top, bottom) = body_rows(&first);
    let (zoomed_top, zoomed_bottom) = body_rows(&zoomed);
    assert!(zoomed_bottom - zoomed_top > bottom - top, "{stderr}");
    // The menu click chose side by side: a body in each half (the menu had closed).
    assert_eq!(stats["stereo_mode"], "sbs", "{stats}");
    let (left, right) = body_pixels_by_half(&sbs);
    assert!(left > 500 && right > 500, "sbs halves: {left} {right}");
    // The dialog's OK applied the name and the torso height.
    assert_eq!(stats["body_name"], "Ann Lee", "{stats}");
    assert_eq!(stats["body_measures"]["torso_height"], 1.2, "{stats}");
    assert_eq!(stats["validation_errors"], 0, "{stderr}");
    // OK kept the new person in the library.
    let kept = std::fs::read_to_string(dir.path().join("people/ann-lee.toml"))
        .expect("the size dialog's OK keeps Ann Lee in the library");
    assert!(kept.contains("torso_height = 1.2"), "{kept}");
    // File › Save body profile… wrote the person as the dialog left them.
    let saved = std::fs::read_to_string(dir.path().join("ann.toml")).expect("ann.toml saved");
    assert!(
        saved.contains("name = \"Ann Lee\"") && saved.contains("torso_height = 1.2"),
        "{saved}"
    );
}
